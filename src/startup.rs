//! Building the application (data directory, database, first key, worker pool, router, listener) and
//! running it until a shutdown signal: stop accepting, let running jobs finish within the grace period
//! (else release them to the queue), close the database.

use crate::config::ServeConfig;
use crate::http::audit::audit_trail;
use crate::http::error::{panic_response, render_problems};
use crate::http::headers::SecurityHeadersLayer;
use crate::http::openapi::{api_router, ops_router};
use crate::http::ops::track_latency;
use crate::http::query_params::{KnownParams, reject_unknown_params};
use crate::http::rate_limit::{RateLimiter, rate_limit};
use crate::http::request_limits::{RequestLimits, bound_requests};
use crate::http::server::{ConnectionLimits, serve};
use crate::http::tenant_limits::spawn_refresher;
use crate::http::upload_slots::UploadSlots;
use crate::http::{ApiContext, ApiShared, static_files};
use crate::jobs::queue::Queue;
use crate::jobs::worker::{Compute, WorkerContext, core_compute, spawn_pool};
use crate::node::NodeIdentity;
use crate::store::sweep::spawn_sweeper;
use crate::store::{Store, StoreError};
use crate::tenant_limits::LiveLimits;
use axum::Router;
use axum::http::Request;
use axum::middleware;
use std::future::Future;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;
use tokio::net::TcpListener;
use tokio::sync::{Notify, watch};
use tokio::task::JoinHandle;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::trace::TraceLayer;
use utoipa_swagger_ui::SwaggerUi;

/// Why the application could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        addr: SocketAddr,
        source: std::io::Error,
    },
    #[error("--iso2631-5-2018-constants: {0}")]
    Constants(String),
    #[error("cannot write {path}: {source}")]
    KeyFile {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Identity(#[from] crate::node::IdentityError),
    #[error("server: {0}")]
    Serve(std::io::Error),
    #[error("the webhook delivery client: {0}")]
    WebhookClient(String),
}

/// A built application, listening but not yet serving.
pub struct Application {
    listener: TcpListener,
    addr: SocketAddr,
    router: Router,
    store: Store,
    config: Arc<ServeConfig>,
    worker_ctx: WorkerContext,
    shutdown_tx: watch::Sender<bool>,
    initial_key: Option<String>,
    /// Held for the process's life: its lock keeps the identity this process's alone.
    node: NodeIdentity,
    /// What the tenant-limits refresher updates (this node's limits and rate buckets).
    limits_refresher: ApiContext,
    /// The webhook delivery loop's HTTP client (built here, so a TLS set-up failure stops the start).
    webhook_client: reqwest::Client,
}

fn write_key_file(path: &Path, key: &str) -> std::io::Result<()> {
    use std::io::Write;
    #[cfg(unix)]
    use std::os::unix::fs::OpenOptionsExt;
    let mut options = std::fs::OpenOptions::new();
    options.write(true).create(true).truncate(true);
    #[cfg(unix)]
    options.mode(0o600);
    let mut file = options.open(path)?;
    writeln!(file, "{key}")
}

impl Application {
    /// Builds the application with the core pipeline as the workers' computation.
    pub async fn build(config: ServeConfig) -> Result<Self, StartError> {
        let compute = match config.debug_job_delay_ms {
            0 => core_compute(),
            ms => {
                let inner = core_compute();
                let delay = std::time::Duration::from_millis(ms);
                let delayed: Compute = Arc::new(move |recording, warnings, request, progress| {
                    std::thread::sleep(delay);
                    inner(recording, warnings, request, progress)
                });
                delayed
            }
        };
        Self::build_with(config, compute).await
    }

    /// Builds the application with another computation (tests: a panicking one).
    pub async fn build_with(config: ServeConfig, compute: Compute) -> Result<Self, StartError> {
        let constants_2018 = match &config.iso2631_5_2018_constants {
            Some(path) => crate::constants::load_2018(path).map_err(StartError::Constants)?,
            None => Default::default(),
        };
        let constants_2018 = Arc::new(constants_2018);
        let data_dir = &config.store.data_dir;
        std::fs::create_dir_all(data_dir).map_err(|source| StoreError::DataDir {
            path: data_dir.clone(),
            source,
        })?;
        let node = NodeIdentity::resolve(config.node_id.as_ref(), data_dir)?;
        let store = config
            .store
            .open()
            .await?
            .with_read_cache_ttl(config.auth_cache_ttl());
        tracing::info!(
            node = node.id.as_str(),
            database = %config.store.database(),
            blob_store = store.blobs().describe(),
            role = ?config.role,
            "store open"
        );
        let initial_key = store.create_initial_key().await?;
        if let Some(key) = &initial_key {
            let path = data_dir.join("initial-api-key");
            write_key_file(&path, key).map_err(|source| StartError::KeyFile { path, source })?;
        }
        // Read once before the first request; a background task keeps it fresh (`run_until_stopped`).
        let tenant_limits = LiveLimits::new(&config.tenant_defaults);
        tenant_limits.refresh(&store).await?;
        let config = Arc::new(config);
        let (shutdown_tx, shutdown_rx) = watch::channel(false);
        let notify = Arc::new(Notify::new());
        let webhook_client = crate::webhooks::delivery::client(&config.webhook_delivery())
            .map_err(|e| StartError::WebhookClient(e.to_string()))?;
        let ctx = ApiContext::new(ApiShared {
            store: store.clone(),
            config: config.clone(),
            jobs_notify: notify.clone(),
            metrics: crate::telemetry::metrics_handle(),
            constants_2018: constants_2018.clone(),
            uploads: UploadSlots::new(config.max_uploads, config.max_uploads_per_tenant),
            tenant_limits,
            rate_limiter: Arc::new(RateLimiter::new()),
        });
        let limits_refresher = ctx.clone();
        let limits = RequestLimits {
            body_idle: config.body_idle_timeout(),
        };
        let router = if config.role.serves_api() {
            router(ctx, config.max_upload_bytes(), limits)
        } else {
            ops_only_router(ctx, limits)
        };
        let worker_ctx = WorkerContext {
            store: store.clone(),
            queue: Queue::new(
                store.clone(),
                config.lease_timing(),
                config.max_attempts,
                node.id.as_str(),
            ),
            compute,
            notify,
            shutdown: shutdown_rx,
            grace: config.shutdown_grace(),
            constants_2018,
            webhooks: Arc::new(Notify::new()),
        };
        let listener = TcpListener::bind(config.bind)
            .await
            .map_err(|source| StartError::Bind {
                addr: config.bind,
                source,
            })?;
        let addr = listener.local_addr().map_err(|source| StartError::Bind {
            addr: config.bind,
            source,
        })?;
        Ok(Self {
            listener,
            addr,
            router,
            store,
            config,
            worker_ctx,
            shutdown_tx,
            initial_key,
            node,
            limits_refresher,
            webhook_client,
        })
    }

    /// The bound address (the real port when bound to port 0).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The key created for tenant `default` on first start with an empty database.
    pub fn initial_key(&self) -> Option<&str> {
        self.initial_key.as_deref()
    }

    pub fn store(&self) -> &Store {
        &self.store
    }

    /// Serves and runs the workers until `shutdown` resolves.
    pub async fn run_until_stopped(
        self,
        shutdown: impl Future<Output = ()> + Send + 'static,
    ) -> Result<(), StartError> {
        let role = self.config.role;
        let mut background: Vec<JoinHandle<()>> = vec![spawn_sweeper(
            self.store.clone(),
            self.worker_ctx.shutdown.clone(),
        )];
        if role.serves_api() {
            background.push(spawn_refresher(
                self.limits_refresher,
                self.config.tenant_limits_refresh(),
                self.worker_ctx.shutdown.clone(),
            ));
        }
        let listener = if role.runs_jobs() {
            self.store.listen_for_jobs(self.worker_ctx.notify.clone())
        } else {
            None
        };
        if role.runs_jobs() && self.node.reclaims {
            // Jobs this node held when it last stopped (a crash) would otherwise wait out their leases.
            match self.worker_ctx.queue.reclaim_own().await {
                Ok(0) => {}
                Ok(n) => tracing::info!(
                    jobs = n,
                    node = self.node.id.as_str(),
                    "requeued the jobs this node held when it last stopped"
                ),
                Err(e) => {
                    tracing::error!(error = %e, "requeuing this node's jobs failed; they wait for their leases")
                }
            }
        }
        background.extend(crate::segments::idle::spawn_idle_closer(
            self.store.clone(),
            self.config.segment_idle_close(),
            self.worker_ctx.shutdown.clone(),
        ));
        // Every node delivers webhooks, whatever its role: the outbox is in the shared database.
        background.push(crate::webhooks::delivery::spawn(
            self.store.clone(),
            self.webhook_client,
            self.config.webhook_delivery(),
            self.node.id.as_str(),
            self.worker_ctx.webhooks.clone(),
            self.worker_ctx.shutdown.clone(),
        ));
        if role.runs_jobs() {
            background.extend(spawn_pool(self.config.workers, self.worker_ctx));
        }
        let tx = self.shutdown_tx;
        let signal = async move {
            shutdown.await;
            tracing::info!(
                "shutdown requested: no new connections; running jobs finish or are released"
            );
            let _ = tx.send(true);
        };
        let connections = ConnectionLimits {
            header_timeout: self.config.header_timeout(),
            drain: self.config.shutdown_grace() + Duration::from_secs(5),
        };
        let served = serve(self.listener, self.router, connections, signal).await;
        if let Some(l) = listener {
            l.abort();
        }
        for w in background {
            let _ = w.await;
        }
        self.store.close().await;
        tracing::info!("stopped");
        served.map_err(StartError::Serve)
    }
}

/// The whole HTTP application: API routes, OpenAPI document and Swagger UI, the dashboard, middleware.
pub fn router(ctx: ApiContext, max_upload_bytes: usize, limits: RequestLimits) -> Router {
    let (api, openapi) = api_router(max_upload_bytes).split_for_parts();
    let known = Arc::new(KnownParams::from_openapi(&openapi));
    api.route_layer(middleware::from_fn_with_state(known, reject_unknown_params))
        .route_layer(middleware::from_fn_with_state(ctx.clone(), audit_trail))
        .route_layer(middleware::from_fn_with_state(ctx.clone(), rate_limit))
        .route_layer(middleware::from_fn(track_latency))
        .merge(SwaggerUi::new("/docs").url("/api/openapi.json", openapi))
        .fallback(static_files::serve)
        .with_state(ctx)
        .layer(CatchPanicLayer::custom(panic_response))
        .layer(middleware::from_fn_with_state(limits, bound_requests))
        .layer(middleware::from_fn(render_problems))
        .layer(SecurityHeadersLayer)
        .layer(
            TraceLayer::new_for_http().make_span_with(|request: &Request<_>| {
                let request_id = request
                    .headers()
                    .get("x-request-id")
                    .and_then(|v| v.to_str().ok())
                    .unwrap_or("");
                // The path only: query strings carry operator and vehicle labels, which are health data.
                tracing::info_span!("request", method = %request.method(), path = %request.uri().path(), request_id = %request_id)
            })
            .on_failure(crate::http::failure_log::on_failure),
        )
        .layer(PropagateRequestIdLayer::x_request_id())
        .layer(SetRequestIdLayer::x_request_id(MakeRequestUuid))
}

/// A worker node's HTTP side: health, readiness, metrics.
fn ops_only_router(ctx: ApiContext, limits: RequestLimits) -> Router {
    let (ops, _) = ops_router().split_for_parts();
    ops.with_state(ctx)
        .layer(CatchPanicLayer::custom(panic_response))
        .layer(middleware::from_fn_with_state(limits, bound_requests))
        .layer(middleware::from_fn(render_problems))
        .layer(SecurityHeadersLayer)
}

/// Resolves on SIGTERM or ctrl-c.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {}
        _ = term => {}
    }
}
