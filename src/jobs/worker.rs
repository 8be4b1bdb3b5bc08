use super::queue::{ClaimedJob, FinishError, Queue};
use super::threads::ComputeThread;
use super::{FailureKind, JobFailure};
use crate::pipeline::{self, Computed};
use crate::store::blobs::BlobError;
use crate::store::{Store, StoreError};
use spinedose_core::assessment::AssessmentOptions;
use spinedose_core::iso2631_5_2018::Constants2018;
use spinedose_core::report::Report;
use spinedose_core::what_if::{Scenario, compare};
use spinedose_core::{Recording, Warning};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};
use tokio::sync::{Notify, watch};
use tokio::task::JoinHandle;
use tracing::Instrument;

/// The computation a worker runs on a blocking thread (the core pipeline; tests may substitute one).
pub type Compute = Arc<
    dyn Fn(Recording, Vec<Warning>, &AssessmentOptions, &mut dyn FnMut(f64)) -> Computed
        + Send
        + Sync,
>;

/// The production computation: the pipeline with the decimating series sink.
pub fn core_compute() -> Compute {
    Arc::new(pipeline::assess_for_storage)
}

/// What a pool needs.
#[derive(Clone)]
pub struct WorkerContext {
    pub store: Store,
    pub queue: Queue,
    pub compute: Compute,
    /// Woken when a job is queued, so an idle worker does not wait for its poll interval.
    pub notify: Arc<Notify>,
    /// Becomes true on shutdown.
    pub shutdown: watch::Receiver<bool>,
    /// How long a running job may still take after shutdown before it is released.
    pub grace: Duration,
    /// ISO 2631-5:2018's constants for every assessment (`serve --iso2631-5-2018-constants`).
    pub constants_2018: Arc<Constants2018>,
    /// Woken when a finished job wrote webhook deliveries, so they go out without waiting for a poll.
    pub webhooks: Arc<Notify>,
}

/// `n` workers: each an async loop that claims a job and computes it on its own OS thread
/// ([`ComputeThread`]), so at most `n` assessments run at once, none on a tokio thread and none waiting
/// for tokio's blocking pool (which uploads use).
pub fn spawn_pool(n: usize, ctx: WorkerContext) -> Vec<JoinHandle<()>> {
    let run = uuid::Uuid::new_v4().simple().to_string();
    (0..n.max(1))
        .filter_map(|i| {
            let ctx = ctx.clone();
            let id = format!("{}-{}-w{i}", std::process::id(), &run[..8]);
            match ComputeThread::spawn(format!("spinedose-w{i}")) {
                Ok(thread) => Some(tokio::spawn(worker_loop(id, ctx, thread))),
                Err(e) => {
                    tracing::error!(worker = %id, error = %e, "cannot start the worker's thread");
                    None
                }
            }
        })
        .collect()
}

const POLL: Duration = Duration::from_millis(500);

async fn worker_loop(worker: String, mut ctx: WorkerContext, thread: ComputeThread) {
    tracing::info!(worker = %worker, "worker started");
    loop {
        if *ctx.shutdown.borrow() {
            break;
        }
        match ctx.queue.claim(&worker).await {
            Ok(Some(job)) => {
                let span = tracing::info_span!("job", job = %job.id, attempt = job.attempt, worker = %worker);
                run_job(&worker, &mut ctx, &thread, job)
                    .instrument(span)
                    .await
            }
            Ok(None) => {
                let notify = ctx.notify.clone();
                tokio::select! {
                    _ = notify.notified() => {}
                    _ = tokio::time::sleep(POLL) => {}
                    _ = ctx.shutdown.changed() => {}
                }
            }
            Err(e) => {
                tracing::error!(worker = %worker, error = %e, "claiming a job failed");
                tokio::time::sleep(POLL).await;
            }
        }
    }
    tracing::info!(worker = %worker, "worker stopped");
}

fn compute_blocking(
    compute: &Compute,
    recording: Recording,
    warnings: Vec<Warning>,
    options: &AssessmentOptions,
    progress: &AtomicU64,
    what_if: Option<(Scenario, Report)>,
) -> Result<Computed, JobFailure> {
    let mut report_progress =
        |p: f64| progress.store(p.clamp(0.0, 1.0).to_bits(), Ordering::Relaxed);
    let Some((scenario, baseline)) = what_if else {
        return Ok(compute(recording, warnings, options, &mut report_progress));
    };
    // Checked at submission; only a recording changed since could get here.
    let (recording, options) = scenario.apply(recording, options).map_err(|e| {
        JobFailure::new(
            FailureKind::InvalidStoredRequest,
            format!("the scenario does not apply: {e}"),
        )
    })?;
    let mut computed = compute(recording, warnings, &options, &mut report_progress);
    computed.report.comparison = Some(compare(&scenario, &baseline, &computed.report));
    Ok(computed)
}

/// The scenario of a what-if job and its baseline's report; a failure when the baseline is gone.
async fn what_if_baseline(
    store: &Store,
    job: &ClaimedJob,
) -> Result<Option<(Scenario, Report)>, JobFailure> {
    let Some(what_if) = &job.request.what_if else {
        return Ok(None);
    };
    let gone = |why: String| {
        JobFailure::new(
            FailureKind::InvalidStoredRequest,
            format!(
                "the baseline assessment {} {why}",
                what_if.baseline_assessment_id
            ),
        )
    };
    let id = what_if
        .baseline_assessment_id
        .parse()
        .map_err(|_| gone("is not an assessment id".into()))?;
    let row = store
        .assessment(&job.tenant, &id)
        .await
        .map_err(|e| gone(format!("cannot be read: {e}")))?
        .ok_or_else(|| gone("no longer exists".into()))?;
    let report = row.report.ok_or_else(|| gone("has no report".into()))?;
    let report: Report =
        serde_json::from_str(&report).map_err(|e| gone(format!("report does not parse: {e}")))?;
    Ok(Some((what_if.scenario.clone(), report)))
}

async fn run_job(worker: &str, ctx: &mut WorkerContext, thread: &ComputeThread, job: ClaimedJob) {
    let started = Instant::now();
    tracing::info!("job claimed");
    let options = match job.request.parse() {
        Ok(mut o) => {
            o.constants_2018 = (*ctx.constants_2018).clone();
            o
        }
        Err(e) => {
            // Validated at submission; only a changed validation rule gets here.
            let failure = JobFailure::new(
                FailureKind::InvalidStoredRequest,
                format!("the stored request is no longer valid: {e}"),
            );
            log_finish(ctx.queue.fail(&job.id, worker, &failure).await);
            return;
        }
    };
    let (recording, meta) = match ctx.store.load_recording(&job.recording_id).await {
        Ok(r) => r,
        Err(StoreError::Blob(e @ BlobError::Corrupt { .. })) => {
            // Retrying reads the same bytes: a located failure, not another attempt.
            tracing::error!(error = %e, "the recording's samples are corrupt; job failed");
            let failure = JobFailure::new(FailureKind::CorruptSamples, e.to_string());
            log_finish(ctx.queue.fail(&job.id, worker, &failure).await);
            return;
        }
        Err(e) => {
            tracing::error!(error = %e, "loading the recording failed; job released");
            if let Err(e) = ctx.queue.release(&job.id, worker).await {
                tracing::error!(error = %e, "releasing the job failed");
            }
            tokio::time::sleep(POLL).await;
            return;
        }
    };
    let warnings = meta.warnings().to_vec();
    let what_if = match what_if_baseline(&ctx.store, &job).await {
        Ok(w) => w,
        Err(failure) => {
            log_finish(ctx.queue.fail(&job.id, worker, &failure).await);
            return;
        }
    };

    let progress = Arc::new(AtomicU64::new(0f64.to_bits()));
    let compute = ctx.compute.clone();
    let progress_in = progress.clone();
    let job_id = job.id.clone();
    let mut task = thread.run(move || {
        catch_unwind(AssertUnwindSafe(|| {
            compute_blocking(
                &compute,
                recording,
                warnings,
                &options,
                &progress_in,
                what_if,
            )
        }))
        .map_err(|panic| {
            let msg = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_owned());
            tracing::error!(job = %job_id, panic = %msg, "assessment panicked");
            msg
        })
    });

    let mut heartbeat = tokio::time::interval(ctx.queue.heartbeat_every());
    heartbeat.tick().await;
    let mut deadline: Option<tokio::time::Instant> = None;
    let result = loop {
        let shutting_down = deadline.is_some();
        tokio::select! {
            r = &mut task => break r,
            _ = heartbeat.tick() => {
                let p = f64::from_bits(progress.load(Ordering::Relaxed));
                match ctx.queue.heartbeat(&job.id, worker, p).await {
                    Ok(true) => {}
                    Ok(false) => tracing::warn!("lease lost; the result will be discarded"),
                    Err(e) => tracing::error!(error = %e, "heartbeat failed"),
                }
            }
            _ = ctx.shutdown.changed(), if !shutting_down => {
                deadline = Some(tokio::time::Instant::now() + ctx.grace);
            }
            _ = tokio::time::sleep_until(deadline.unwrap_or_else(tokio::time::Instant::now)), if shutting_down => {
                tracing::warn!("shutdown: job released to the queue unfinished");
                if let Err(e) = ctx.queue.release(&job.id, worker).await {
                    tracing::error!(error = %e, "releasing the job failed");
                }
                return;
            }
        }
    };
    let finish = match result {
        Ok(Ok(Err(failure))) => ctx.queue.fail(&job.id, worker, &failure).await,
        Ok(Ok(Ok(computed))) => {
            let done = ctx
                .queue
                .complete(&job.id, worker, &computed.report, &computed.series)
                .await;
            if done.is_ok() {
                // A done measured assessment supersedes its recording's previous one, whose remembered
                // view would still say it is current.
                if job.request.what_if.is_none() {
                    ctx.store.forget_done_views();
                }
                // The completion's transaction wrote the assessment's events and, when the day of an
                // operator may now be above the EU values, a day check: run it now (a crash before it
                // leaves it to the delivery loop's sweep).
                crate::webhooks::operator_days::check_logged(&ctx.store, &job.id).await;
            }
            done
        }
        Ok(Err(panic)) => {
            let failure = JobFailure::new(
                FailureKind::ComputationPanicked,
                format!("the computation panicked: {panic}"),
            );
            ctx.queue.fail(&job.id, worker, &failure).await
        }
        Err(join) => {
            let failure = JobFailure::new(FailureKind::Internal, join.to_string());
            ctx.queue.fail(&job.id, worker, &failure).await
        }
    };
    if finish.is_ok() {
        ctx.webhooks.notify_one();
    }
    let elapsed = started.elapsed().as_secs_f64();
    let outcome = if finish.is_ok() {
        "finished"
    } else {
        "discarded"
    };
    metrics::histogram!("spinedose_job_duration_seconds", "outcome" => outcome).record(elapsed);
    tracing::info!(elapsed_s = elapsed, "job {outcome}");
    log_finish(finish);
}

fn log_finish(r: Result<(), FinishError>) {
    if let Err(e) = r {
        tracing::warn!(error = %e, "job not finished");
    }
}
