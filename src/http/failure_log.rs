//! What the request trace logs of a failed response. A 503 is expected load shedding (the node's upload
//! slots taken, the queue full, a component not ready): logged at most once a second, as a warning with
//! how many were shed since, so a busy minute does not write a thousand ERROR lines. Every other server
//! error is an ERROR, as tower-http logs it by default.

use axum::http::StatusCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;
use tower_http::classify::ServerErrorsFailureClass;
use tracing::Span;

/// Unix second of the last shedding line, and the 503s answered since.
static LAST_LOGGED_S: AtomicU64 = AtomicU64::new(0);
static SHED_SINCE: AtomicU64 = AtomicU64::new(0);

/// `TraceLayer::on_failure`.
pub fn on_failure(class: ServerErrorsFailureClass, latency: Duration, _span: &Span) {
    match class {
        ServerErrorsFailureClass::StatusCode(StatusCode::SERVICE_UNAVAILABLE) => shed(),
        other => tracing::error!(
            classification = %other,
            latency_ms = latency.as_millis() as u64,
            "response failed"
        ),
    }
}

fn shed() {
    let shed = SHED_SINCE.fetch_add(1, Ordering::Relaxed) + 1;
    let now_s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let last = LAST_LOGGED_S.load(Ordering::Relaxed);
    if now_s > last
        && LAST_LOGGED_S
            .compare_exchange(last, now_s, Ordering::Relaxed, Ordering::Relaxed)
            .is_ok()
    {
        SHED_SINCE.fetch_sub(shed, Ordering::Relaxed);
        tracing::warn!(
            answered_503 = shed,
            "shedding load: 503 answered (server busy, queue full or not ready); at most one line a second"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};
    use tracing_subscriber::layer::SubscriberExt;

    /// Counts the events of each level.
    struct Count(Arc<Mutex<[u64; 2]>>);

    impl<S: tracing::Subscriber> tracing_subscriber::Layer<S> for Count {
        fn on_event(&self, e: &tracing::Event<'_>, _: tracing_subscriber::layer::Context<'_, S>) {
            let mut n = self.0.lock().unwrap();
            match *e.metadata().level() {
                tracing::Level::WARN => n[0] += 1,
                tracing::Level::ERROR => n[1] += 1,
                _ => {}
            }
        }
    }

    #[test]
    fn a_burst_of_503s_is_one_warning_a_second_and_a_500_is_an_error() {
        let n = Arc::new(Mutex::new([0; 2]));
        let subscriber = tracing_subscriber::registry().with(Count(n.clone()));
        let started = std::time::Instant::now();
        tracing::subscriber::with_default(subscriber, || {
            for _ in 0..1000 {
                on_failure(
                    ServerErrorsFailureClass::StatusCode(StatusCode::SERVICE_UNAVAILABLE),
                    Duration::ZERO,
                    &Span::none(),
                );
            }
            on_failure(
                ServerErrorsFailureClass::StatusCode(StatusCode::INTERNAL_SERVER_ERROR),
                Duration::ZERO,
                &Span::none(),
            );
        });
        let [warnings, errors] = *n.lock().unwrap();
        // One line per second boundary the burst crossed (it takes milliseconds: one, at most two).
        let seconds = started.elapsed().as_secs() + 2;
        assert!(
            warnings >= 1 && warnings <= seconds,
            "{warnings} lines in {seconds} s"
        );
        assert_eq!(errors, 1);
    }
}
