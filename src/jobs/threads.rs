//! One dedicated OS thread per worker for the computation itself. tokio's blocking pool is shared with
//! everything else that blocks (the upload decoders, the file blob store), so an assessment queued behind
//! hundreds of stalled uploads there would wait for them; a worker's own thread waits for nothing.

use std::sync::mpsc;
use tokio::sync::oneshot;

type Task = Box<dyn FnOnce() + Send + 'static>;

/// A worker's computation thread; the thread ends when this is dropped.
pub struct ComputeThread {
    tasks: mpsc::Sender<Task>,
}

/// The computation thread is gone (it could not be started, or a task took it down).
#[derive(Debug, thiserror::Error)]
#[error("the worker's computation thread is not running")]
pub struct ThreadGone;

impl ComputeThread {
    /// Starts the thread, named `name`.
    pub fn spawn(name: String) -> std::io::Result<Self> {
        let (tasks, rx) = mpsc::channel::<Task>();
        std::thread::Builder::new().name(name).spawn(move || {
            for task in rx {
                task();
            }
        })?;
        Ok(Self { tasks })
    }

    /// Runs `f` on the thread; the answer arrives when it returns.
    pub fn run<T: Send + 'static>(
        &self,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> oneshot::Receiver<T> {
        let (tx, rx) = oneshot::channel();
        let task: Task = Box::new(move || {
            let _ = tx.send(f());
        });
        // A send to a dead thread drops `tx`, so the receiver reports the loss.
        let _ = self.tasks.send(task);
        rx
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn runs_on_its_own_named_thread() {
        let t = ComputeThread::spawn("spinedose-test-w0".into()).unwrap();
        let name = t
            .run(|| std::thread::current().name().map(str::to_owned))
            .await
            .unwrap();
        assert_eq!(name.as_deref(), Some("spinedose-test-w0"));
        assert_eq!(t.run(|| 6 * 7).await.unwrap(), 42);
    }
}
