//! Persistence: a relational database for state (SQLite, the embedded default, or PostgreSQL past one
//! machine) and a blob store for samples (`object_store`: a directory or an S3 bucket).
//!
//! One trait, [`Database`], two implementations ([`sqlite::SqliteDb`], [`postgres::PgDb`]). The SQL of
//! each concern is written once, in its own file, and a macro there implements that concern's trait for
//! both backends; what differs (how a write transaction starts, the claim's row locking, wake-ups, the
//! column types of ids and times) lives in the backend files and in the id and time types. `sqlx::Any` is
//! no fit: no UUID or TIMESTAMPTZ, no placeholder rewriting. Queries use `$1` placeholders, which both
//! backends take.

/// Assessments and their results and decimated series.
pub mod assessments;
/// The audit trail of each tenant: keys, deletions, erasures, exports (ids, never labels).
pub mod audit;
/// `spinedose backup` / `restore`: a consistent copy of the embedded database, and putting one back.
pub mod backup;
/// Recording samples in the blob store: one object per recording, CRC-32C per chunk.
pub mod blobs;
/// `spinedose store copy`: a whole installation from one store to another, resumable and verified.
pub mod copy;
/// The tenants' settings a copy carries: webhook subscriptions and tenant limits.
pub mod copy_settings;
/// Erasure: a recording or an operator with everything stored of and derived from it.
pub mod erasure;
/// The idempotency rule of uploads (what makes a retry the same request).
pub mod idempotency;
/// The job life cycle: claim under a lease, heartbeat, complete, fail, release.
pub mod jobs;
/// API keys, stored as SHA-256 hashes.
pub mod keys;
/// Operators (per tenant, keyed by the recordings' `operator_id` label) and the rows their days combine.
pub mod operators;
/// PostgreSQL: pool, migrations under its advisory lock, `FOR UPDATE SKIP LOCKED`, LISTEN/NOTIFY.
pub mod postgres;
/// This node's caches of API keys and done assessments, bounded and expiring (`--auth-cache-ttl-s`).
pub mod read_cache;
/// Recordings as rows plus chunk references; idempotency keys.
pub mod recordings;
/// The bytes of an open recording's segments in the blob store.
mod segment_blobs;
/// Appendable recordings: the open row, its segments, the close.
pub mod segments;
/// SQLite: WAL, `BEGIN IMMEDIATE`, migrations under a file lock, round 1's inline chunks moved out.
pub mod sqlite;
/// Recognising a write that failed for lack of space (507 in the HTTP layer).
pub mod storage_full;
/// Deleting blobs whose recording never committed.
pub mod sweep;
/// Per-tenant limits (`spinedose tenants set-limits`) and the usage they bound (queued jobs, stored bytes).
pub mod tenant_limits;
/// A bounded, expiring LRU map with an invalidation generation (the read caches' one structure).
pub mod ttl_cache;
/// `--database-url`: which backend and where.
pub mod url;
/// Webhooks, the outbox of their deliveries (claimed under a lease), the operator-day bookkeeping.
pub mod webhooks;

use crate::timestamp::Timestamp;
use async_trait::async_trait;
use blobs::{BlobError, BlobStore};
use std::path::PathBuf;
use std::sync::Arc;
use tokio::sync::Notify;
use tokio::task::JoinHandle;
pub use url::DatabaseUrl;

/// What went wrong below the HTTP layer.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("database: {0}")]
    Db(#[from] sqlx::Error),
    #[error("migrations: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    #[error("blob store: {0}")]
    Blob(#[from] BlobError),
    #[error("data directory {path}: {source}")]
    DataDir {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("--database-url {url}: {reason}")]
    InvalidUrl { url: String, reason: String },
    #[error("stored data is corrupt: {0}")]
    Corrupt(String),
    /// The operation cannot run on the store as it is now (the message says what to do first).
    #[error("{0}")]
    NotNow(String),
}

/// Which implementation a [`Database`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    Sqlite,
    Postgres,
}

impl Backend {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Sqlite => "sqlite",
            Self::Postgres => "postgres",
        }
    }
}

/// Every query the service makes, whichever database holds the state.
#[async_trait]
pub trait Database:
    recordings::RecordingRows
    + assessments::AssessmentRows
    + jobs::JobRows
    + keys::KeyRows
    + operators::OperatorRows
    + copy::CopyRows
    + copy_settings::SettingsCopyRows
    + audit::AuditRows
    + erasure::ErasureRows
    + segments::SegmentRows
    + tenant_limits::TenantLimitRows
    + webhooks::WebhookRows
    + Send
    + Sync
    + std::fmt::Debug
{
    fn backend(&self) -> Backend;

    /// The database answers and every migration this binary knows is applied.
    async fn check_ready(&self) -> Result<(), StoreError>;

    /// Wakes `notify` once per job another process queues (PostgreSQL's LISTEN; `None` on SQLite, where
    /// one process queues and works). Notifications are lost across reconnects: workers poll as well.
    fn listen_for_jobs(&self, notify: Arc<Notify>) -> Option<JoinHandle<()>>;

    /// Moves samples that an older version kept in the database into the blob store (SQLite only).
    async fn move_legacy_chunks(&self, _blobs: &BlobStore) -> Result<u64, StoreError> {
        Ok(0)
    }

    async fn close(&self);
}

/// The database and the blob store, shared by handlers and workers (cheap to clone). Dereferences to the
/// [`Database`], so `store.recording(..)` is a query; operations that touch samples are methods here.
#[derive(Clone, Debug)]
pub struct Store {
    db: Arc<dyn Database>,
    /// Behind an `Arc`: the store is cloned with every handler's context, several times a request, and the
    /// blob store's paths and description would be copied each time.
    blobs: Arc<BlobStore>,
    /// What this node remembers of keys and done assessments (disabled until [`Store::with_read_cache_ttl`]).
    caches: Arc<read_cache::ReadCaches>,
}

impl std::ops::Deref for Store {
    type Target = dyn Database;
    fn deref(&self) -> &Self::Target {
        &*self.db
    }
}

/// What `/readyz` reports of each component.
#[derive(Debug)]
pub struct Readiness {
    pub database: Result<(), StoreError>,
    pub blob_store: Result<(), BlobError>,
}

impl Store {
    /// Connects to the database (creating the SQLite file when missing), applies its migrations under a
    /// lock, opens the blob store and moves any samples an older version kept in the database.
    pub async fn open(database: &DatabaseUrl, blob_store: &str) -> Result<Self, StoreError> {
        let db: Arc<dyn Database> = match database {
            DatabaseUrl::Sqlite(path) => Arc::new(sqlite::SqliteDb::open(path).await?),
            DatabaseUrl::Postgres(url) => Arc::new(postgres::PgDb::open(url).await?),
        };
        let blobs = BlobStore::from_url(blob_store)?;
        let moved = db.move_legacy_chunks(&blobs).await?;
        if moved > 0 {
            tracing::info!(
                recordings = moved,
                blob_store = blobs.describe(),
                "moved samples from the database to the blob store"
            );
        }
        Ok(Self {
            db,
            blobs: Arc::new(blobs),
            caches: Arc::new(read_cache::ReadCaches::new(std::time::Duration::ZERO)),
        })
    }

    /// This store with fresh read caches that trust a read for `ttl` (zero: no caching). `serve` sets
    /// it from `--auth-cache-ttl-s`; every other command reads the database each time.
    pub fn with_read_cache_ttl(mut self, ttl: std::time::Duration) -> Self {
        self.caches = Arc::new(read_cache::ReadCaches::new(ttl));
        self
    }

    pub(crate) fn read_caches(&self) -> &read_cache::ReadCaches {
        &self.caches
    }

    pub fn blobs(&self) -> &BlobStore {
        &self.blobs
    }

    pub fn database(&self) -> &dyn Database {
        &*self.db
    }

    /// Each component's state, probed concurrently.
    pub async fn readiness(&self) -> Readiness {
        let (database, blob_store) = tokio::join!(self.db.check_ready(), self.blobs.ready());
        Readiness {
            database,
            blob_store,
        }
    }
}

/// Now (what every `*_at` column is written with).
pub fn now() -> Timestamp {
    Timestamp::now()
}

/// Now as Unix milliseconds (lease deadlines).
pub fn now_ms() -> i64 {
    chrono::Utc::now().timestamp_millis()
}
