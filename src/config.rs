use crate::store::blobs::BlobStore;
use crate::store::{DatabaseUrl, Store, StoreError};
use clap::{Args, ValueEnum};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

/// Where the state and the samples live (`serve`, `keys`); every flag has a `SPINEDOSE_*` variable.
#[derive(Args, Clone, Debug)]
pub struct StoreArgs {
    /// Directory holding the embedded database, the default blob directory and the initial API key;
    /// created when missing.
    #[arg(
        long,
        env = "SPINEDOSE_DATA_DIR",
        default_value = "./data",
        global = true
    )]
    pub data_dir: PathBuf,
    /// The database: `sqlite://PATH` or `postgres://USER[:PASSWORD]@HOST[:PORT]/DATABASE` (default: the
    /// SQLite file `spinedose.sqlite3` in --data-dir).
    #[arg(
        long,
        env = "SPINEDOSE_DATABASE_URL",
        value_name = "URL",
        global = true
    )]
    pub database_url: Option<DatabaseUrl>,
    /// Where samples live: `file:///DIR` or `s3://BUCKET/PREFIX` (credentials and endpoint from the
    /// AWS_* variables; default: the directory `blobs` in --data-dir).
    #[arg(long, env = "SPINEDOSE_BLOB_STORE", value_name = "URL", global = true)]
    pub blob_store: Option<String>,
}

impl StoreArgs {
    pub fn for_data_dir(data_dir: PathBuf) -> Self {
        Self {
            data_dir,
            database_url: None,
            blob_store: None,
        }
    }

    pub fn database(&self) -> DatabaseUrl {
        self.database_url
            .clone()
            .unwrap_or_else(|| DatabaseUrl::default_for(&self.data_dir))
    }

    pub fn blob_store_url(&self) -> String {
        self.blob_store
            .clone()
            .unwrap_or_else(|| BlobStore::default_url(&self.data_dir))
    }

    /// Connects, migrates and opens the blob store.
    pub async fn open(&self) -> Result<Store, StoreError> {
        Store::open(&self.database(), &self.blob_store_url()).await
    }
}

/// The limits of a tenant without its own (`spinedose tenants set-limits` overrides them per tenant), set so
/// that a normal tenant never meets them; `serve` enforces them and `tenants show` reports them (give both
/// the same flags or `SPINEDOSE_TENANT_*` variables).
#[derive(Args, Clone, Debug, PartialEq, Eq)]
pub struct TenantDefaults {
    /// A tenant's request rate on one node, in requests per minute (a token bucket holding as many, so a
    /// burst of that size passes at once); beyond, 429 with Retry-After.
    #[arg(
        long,
        env = "SPINEDOSE_TENANT_REQUESTS_PER_MINUTE",
        default_value_t = 6000,
        value_parser = clap::value_parser!(u64).range(1..=crate::tenant_limits::MAX_REQUESTS_PER_MINUTE),
        global = true
    )]
    pub tenant_requests_per_minute: u64,
    /// A tenant's assessments queued or running at once (all nodes); beyond, 429 `too_many_queued_jobs`.
    #[arg(
        long,
        env = "SPINEDOSE_TENANT_MAX_QUEUED",
        default_value_t = 1000,
        global = true
    )]
    pub tenant_max_queued: u64,
    /// A tenant's stored samples, in MiB (12 bytes a sample); beyond, uploads are refused with 507
    /// `tenant_storage_full`. Unlimited when absent.
    #[arg(
        long,
        env = "SPINEDOSE_TENANT_MAX_STORED_MB",
        value_name = "MIB",
        global = true
    )]
    pub tenant_max_stored_mb: Option<u64>,
}

impl Default for TenantDefaults {
    fn default() -> Self {
        Self {
            tenant_requests_per_minute: 6000,
            tenant_max_queued: 1000,
            tenant_max_stored_mb: None,
        }
    }
}

/// What a `serve` process does; any number of each run against one database and one blob store.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Role {
    /// Accept and serve the API and dashboard, and run assessments.
    All,
    /// Accept and serve; run no assessments.
    Api,
    /// Run assessments; serve only /healthz, /readyz and /metrics.
    Worker,
}

impl Role {
    pub fn serves_api(self) -> bool {
        self != Self::Worker
    }

    pub fn runs_jobs(self) -> bool {
        self != Self::Api
    }
}

/// Settings of `spinedose serve`; every flag has a `SPINEDOSE_*` environment variable.
#[derive(Args, Clone, Debug)]
pub struct ServeConfig {
    /// Address to listen on (port 0 picks a free port; the bound address is printed).
    #[arg(long, env = "SPINEDOSE_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    #[command(flatten)]
    pub store: StoreArgs,
    /// What this process does.
    #[arg(
        long,
        env = "SPINEDOSE_ROLE",
        value_enum,
        value_name = "all|api|worker",
        default_value_t = Role::All
    )]
    pub role: Role,
    /// Number of worker threads computing assessments (dedicated OS threads, not shared with uploads).
    #[arg(long, env = "SPINEDOSE_WORKERS", default_value_t = 2)]
    pub workers: usize,
    /// Largest accepted recording upload, in MiB, counted decompressed for a gzip or zstd body. The
    /// default holds a working day at 1 kHz as CSV (8 h of `t,x,y,z` rows is about 1 GB).
    #[arg(long, env = "SPINEDOSE_MAX_UPLOAD_MB", default_value_t = 2048)]
    pub max_upload_mb: u64,
    /// Largest segment of an appendable recording, in MiB (decompressed): a segment is held whole while
    /// it is checked, so it stays small (a minute at 1 kHz as CSV is about 2 MiB). The segments of one
    /// recording together stay within --max-upload-mb.
    #[arg(long, env = "SPINEDOSE_MAX_SEGMENT_MB", default_value_t = 64)]
    pub max_segment_mb: u64,
    /// An open appendable recording that takes no segment for this long, in seconds, is closed as if
    /// its client had closed it (a gateway that lost power never does); 0 never closes one.
    #[arg(long, env = "SPINEDOSE_SEGMENT_IDLE_CLOSE_S", default_value_t = 3600.0)]
    pub segment_idle_close_s: f64,
    /// How long a client may take to send a request's headers, in seconds; past it the connection is
    /// closed (a client that opens connections and stalls holds nothing for long).
    #[arg(long, env = "SPINEDOSE_HEADER_TIMEOUT_S", default_value_t = 10.0)]
    pub header_timeout_s: f64,
    /// Longest wait for the next byte of a request body, in seconds; past it the request is answered 408
    /// and the connection closed.
    #[arg(long, env = "SPINEDOSE_BODY_IDLE_TIMEOUT_S", default_value_t = 30.0)]
    pub body_idle_timeout_s: f64,
    /// Longest time one upload may take from its headers to its answer, in seconds (408 past it).
    #[arg(long, env = "SPINEDOSE_UPLOAD_TIMEOUT_S", default_value_t = 900.0)]
    pub upload_timeout_s: f64,
    /// Uploads in progress at once on this node; beyond, 503 with Retry-After.
    #[arg(long, env = "SPINEDOSE_MAX_UPLOADS", default_value_t = 32)]
    pub max_uploads: u32,
    /// Uploads in progress at once for one tenant on this node; beyond, 429 with Retry-After.
    #[arg(long, env = "SPINEDOSE_MAX_UPLOADS_PER_TENANT", default_value_t = 4)]
    pub max_uploads_per_tenant: u32,
    /// Queued assessments beyond which new ones are refused with 503 and Retry-After.
    #[arg(long, env = "SPINEDOSE_MAX_QUEUED", default_value_t = 1000)]
    pub max_queued: u32,
    #[command(flatten)]
    pub tenant_defaults: TenantDefaults,
    /// How often this node reads the tenants' own limits from the database, in seconds (a change made with
    /// `spinedose tenants set-limits` holds on every node within this plus a request).
    #[arg(
        long,
        env = "SPINEDOSE_TENANT_LIMITS_REFRESH_S",
        default_value_t = 2.0,
        hide = true
    )]
    pub tenant_limits_refresh_s: f64,
    /// How long this node trusts what it read of an API key and of a done assessment, in seconds (0: read
    /// the database on every request). A key revoked, or an assessment deleted or erased, through this
    /// node holds here at once; through another node or `spinedose keys revoke` (another process), here
    /// within this bound.
    #[arg(long, env = "SPINEDOSE_AUTH_CACHE_TTL_S", default_value_t = 5.0)]
    pub auth_cache_ttl_s: f64,
    /// How long a worker's claim on a job lasts without a heartbeat, in seconds.
    #[arg(long, env = "SPINEDOSE_LEASE_S", default_value_t = 10.0)]
    pub lease_s: f64,
    /// How often a running job renews its lease, in seconds (at most a third of --lease-s).
    #[arg(long, env = "SPINEDOSE_HEARTBEAT_S", default_value_t = 2.5)]
    pub heartbeat_s: f64,
    /// This node's stable identity, carried by its leases: on start it requeues at once the jobs its
    /// previous life held. Default: the one kept in `<data-dir>/node-id` (created on first start). Give
    /// each node its own.
    #[arg(long, env = "SPINEDOSE_NODE_ID", value_name = "ID")]
    pub node_id: Option<crate::node::NodeId>,
    /// Attempts (claims) of a job before it is marked failed.
    #[arg(long, env = "SPINEDOSE_MAX_ATTEMPTS", default_value_t = 3)]
    pub max_attempts: u32,
    /// On shutdown, how long running jobs may take to finish before they are released to the queue, in seconds.
    #[arg(long, env = "SPINEDOSE_SHUTDOWN_GRACE_S", default_value_t = 10.0)]
    pub shutdown_grace_s: f64,
    /// A token `/metrics` requires as `Authorization: Bearer <token>` (its job counts span all tenants).
    /// Without one, `/metrics` answers only on a loopback bind address.
    #[arg(
        long,
        env = "SPINEDOSE_METRICS_TOKEN",
        value_name = "TOKEN",
        hide_env_values = true
    )]
    pub metrics_token: Option<String>,
    /// ISO 2631-5:2018 constants as JSON for every assessment (the built-in reference values when absent;
    /// `spinedose constants-2018` prints them).
    #[arg(
        long,
        env = "SPINEDOSE_ISO2631_5_2018_CONSTANTS",
        value_name = "FILE.json"
    )]
    pub iso2631_5_2018_constants: Option<PathBuf>,
    /// Let webhooks target private (RFC 1918, fc00::/7), loopback, link-local and other non-public
    /// addresses, refused by default (server-side request forgery): for a receiver on this host or
    /// network.
    #[arg(long, env = "SPINEDOSE_WEBHOOK_ALLOW_PRIVATE")]
    pub webhook_allow_private: bool,
    /// The delay before a failed webhook delivery's first retry, in ms; each further retry waits twice as
    /// long (± 20 %, at most an hour) until a day after the event.
    #[arg(long, env = "SPINEDOSE_WEBHOOK_RETRY_BASE_MS", default_value_t = 5000)]
    pub webhook_retry_base_ms: u64,
    /// Test hook: how long after its event a webhook delivery is still attempted, in seconds (a day).
    #[arg(
        long,
        env = "SPINEDOSE_WEBHOOK_RETRY_WINDOW_S",
        default_value_t = 86_400.0,
        hide = true
    )]
    pub webhook_retry_window_s: f64,
    /// Test hook: a worker holds each job this long (heartbeating) before computing, so a crash test can
    /// kill the process while a job runs.
    #[arg(
        long,
        env = "SPINEDOSE_DEBUG_JOB_DELAY_MS",
        default_value_t = 0,
        hide = true
    )]
    pub debug_job_delay_ms: u64,
}

impl ServeConfig {
    /// The defaults of `spinedose serve` with another data directory and bind address (tests).
    pub fn for_data_dir(data_dir: PathBuf, bind: SocketAddr) -> Self {
        Self {
            bind,
            store: StoreArgs::for_data_dir(data_dir),
            role: Role::All,
            workers: 2,
            max_upload_mb: 2048,
            max_segment_mb: 64,
            segment_idle_close_s: 3600.0,
            header_timeout_s: 10.0,
            body_idle_timeout_s: 30.0,
            upload_timeout_s: 900.0,
            max_uploads: 32,
            max_uploads_per_tenant: 4,
            max_queued: 1000,
            tenant_defaults: TenantDefaults::default(),
            tenant_limits_refresh_s: 2.0,
            auth_cache_ttl_s: 5.0,
            lease_s: 10.0,
            heartbeat_s: 2.5,
            node_id: None,
            max_attempts: 3,
            shutdown_grace_s: 10.0,
            metrics_token: None,
            iso2631_5_2018_constants: None,
            debug_job_delay_ms: 0,
            webhook_allow_private: false,
            webhook_retry_base_ms: 5000,
            webhook_retry_window_s: 86_400.0,
        }
    }

    pub fn max_upload_bytes(&self) -> usize {
        usize::try_from(self.max_upload_mb.saturating_mul(1024 * 1024)).unwrap_or(usize::MAX)
    }

    pub fn max_segment_bytes(&self) -> usize {
        usize::try_from(self.max_segment_mb.saturating_mul(1024 * 1024))
            .unwrap_or(usize::MAX)
            .min(self.max_upload_bytes())
    }

    /// Zero (or NaN) disables the idle close.
    pub fn segment_idle_close(&self) -> Duration {
        if self.segment_idle_close_s.is_nan() || self.segment_idle_close_s <= 0.0 {
            Duration::ZERO
        } else {
            seconds(self.segment_idle_close_s, 0.05, 30.0 * 86_400.0)
        }
    }

    pub fn lease(&self) -> Duration {
        Duration::from_secs_f64(self.lease_s.clamp(0.2, 86_400.0))
    }

    /// The lease and its heartbeat (the queue clamps the heartbeat to a third of the lease).
    pub fn lease_timing(&self) -> crate::jobs::queue::LeaseTiming {
        crate::jobs::queue::LeaseTiming {
            lease: self.lease(),
            heartbeat: Duration::from_secs_f64(self.heartbeat_s.clamp(0.05, 3_600.0)),
        }
    }

    pub fn header_timeout(&self) -> Duration {
        seconds(self.header_timeout_s, 0.05, 3_600.0)
    }

    pub fn body_idle_timeout(&self) -> Duration {
        seconds(self.body_idle_timeout_s, 0.05, 3_600.0)
    }

    pub fn upload_timeout(&self) -> Duration {
        seconds(self.upload_timeout_s, 0.05, 86_400.0)
    }

    /// The read caches' TTL: 0 (off) to 300 s.
    pub fn auth_cache_ttl(&self) -> Duration {
        seconds(self.auth_cache_ttl_s, 0.0, 300.0)
    }

    pub fn tenant_limits_refresh(&self) -> Duration {
        seconds(self.tenant_limits_refresh_s, 0.05, 60.0)
    }

    /// How the webhook delivery loop delivers.
    pub fn webhook_delivery(&self) -> crate::webhooks::delivery::DeliverySettings {
        crate::webhooks::delivery::DeliverySettings {
            allow_private: self.webhook_allow_private,
            retry_base: Duration::from_millis(self.webhook_retry_base_ms.clamp(10, 3_600_000)),
            retry_window: seconds(self.webhook_retry_window_s, 0.0, 30.0 * 86_400.0),
            timeout: Duration::from_secs(10),
        }
    }

    pub fn shutdown_grace(&self) -> Duration {
        Duration::from_secs_f64(self.shutdown_grace_s.clamp(0.0, 3_600.0))
    }
}

/// A flag's seconds as a duration, kept within `lo..=hi` (NaN is `lo`) so no value can panic.
fn seconds(v: f64, lo: f64, hi: f64) -> Duration {
    Duration::from_secs_f64(if v.is_nan() { lo } else { v.clamp(lo, hi) })
}
