//! SQLite through sqlx: WAL, synchronous=NORMAL, a busy timeout and foreign keys; every transaction that
//! may write starts with `BEGIN IMMEDIATE` (a deferred one fails with "database is locked" when it upgrades
//! under concurrent writers).

use super::blobs::BlobStore;
use super::recordings::CHUNK_SAMPLES;
use super::{Backend, Database, StoreError};
use crate::ids::RecordingId;
use async_trait::async_trait;
use futures_util::TryStreamExt;
use spinedose_core::{Recording, SampleRate};
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{Sqlite, SqlitePool, Transaction};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::Notify;
use tokio::task::JoinHandle;

pub(super) static MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("./migrations/sqlite");

/// The embedded database: one file, one process writing at a time.
#[derive(Clone, Debug)]
pub struct SqliteDb {
    pub(super) pool: SqlitePool,
    /// A shared lock on `<database>.open-lock` while this process has the database open: `restore`
    /// takes it exclusively, so it never replaces a file under a running process.
    _open: Arc<std::fs::File>,
}

/// `<database>.open-lock`.
pub(super) fn open_lock_path(db: &Path) -> PathBuf {
    let mut path = db.as_os_str().to_owned();
    path.push(".open-lock");
    PathBuf::from(path)
}

/// Takes the shared lock of [`SqliteDb::_open`] (waits while a restore holds it exclusively).
fn lock_open(db: &Path) -> Result<std::fs::File, StoreError> {
    let path = open_lock_path(db);
    let err = |source| StoreError::DataDir {
        path: path.clone(),
        source,
    };
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(err)?;
    file.lock_shared().map_err(err)?;
    Ok(file)
}

/// Holds an exclusive lock on `<database>.lock` while migrations run: sqlx takes no lock on SQLite, and
/// two processes starting on one file would both try the same migration.
fn lock_for_migrations(db: &Path) -> Result<std::fs::File, StoreError> {
    let mut path = db.as_os_str().to_owned();
    path.push(".lock");
    let path = PathBuf::from(path);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|source| StoreError::DataDir {
            path: path.clone(),
            source,
        })?;
    file.lock()
        .map_err(|source| StoreError::DataDir { path, source })?;
    Ok(file)
}

impl SqliteDb {
    /// Opens (creating when missing) the database file and its directory, then migrates it.
    pub async fn open(path: &Path) -> Result<Self, StoreError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| StoreError::DataDir {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        let open_path = path.to_path_buf();
        let open = tokio::task::spawn_blocking(move || lock_open(&open_path))
            .await
            .map_err(|e| StoreError::Corrupt(format!("open lock: {e}")))??;
        let options = SqliteConnectOptions::new()
            .filename(path)
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(SqliteSynchronous::Normal)
            .busy_timeout(Duration::from_secs(10))
            .foreign_keys(true)
            // Deleted content is overwritten, not left in free pages: erasure means gone.
            .pragma("secure_delete", "on");
        let pool = SqlitePoolOptions::new()
            .max_connections(8)
            .connect_with(options)
            .await?;
        let db_path = path.to_path_buf();
        let lock = tokio::task::spawn_blocking(move || lock_for_migrations(&db_path))
            .await
            .map_err(|e| StoreError::Corrupt(format!("migration lock: {e}")))??;
        MIGRATOR.run(&pool).await?;
        drop(lock);
        Ok(Self {
            pool,
            _open: Arc::new(open),
        })
    }

    /// A write transaction that takes the write lock up front.
    pub(super) async fn begin_write(&self) -> Result<Transaction<'static, Sqlite>, StoreError> {
        Ok(self.pool.begin_with("BEGIN IMMEDIATE").await?)
    }

    /// A queued job or a running one whose lease expired, oldest first (`BEGIN IMMEDIATE` already holds
    /// the database's write lock, so no row lock is needed).
    pub(super) const CLAIM_SQL: &'static str = "SELECT j.assessment_id, a.tenant, a.recording_id, a.request, j.attempts \
         FROM jobs j JOIN assessments a ON a.id = j.assessment_id \
         WHERE j.status = 'queued' OR (j.status = 'running' AND j.lease_until_ms < $1) \
         ORDER BY j.assessment_id LIMIT 1";

    /// One process queues and works: the in-process `Notify` of the API handler wakes the workers.
    pub(super) async fn job_queued(
        _tx: &mut Transaction<'static, Sqlite>,
    ) -> Result<(), StoreError> {
        Ok(())
    }

    /// `BEGIN IMMEDIATE` already excludes every other writer.
    pub(super) async fn lock_key_table(
        _tx: &mut Transaction<'static, Sqlite>,
    ) -> Result<(), StoreError> {
        Ok(())
    }

    /// Round 1's samples (BLOBs in the database) for one recording, reassembled.
    async fn legacy_recording(&self, id: &RecordingId) -> Result<Recording, StoreError> {
        let rate_hz: f64 =
            sqlx::query_scalar("SELECT sample_rate_hz FROM recordings WHERE id = $1")
                .bind(id)
                .fetch_one(&self.pool)
                .await?;
        let (mut x, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
        let mut chunks = sqlx::query_scalar::<_, Vec<u8>>(
            "SELECT data FROM legacy_recording_chunks WHERE recording_id = $1 ORDER BY idx",
        )
        .bind(id)
        .fetch(&self.pool);
        while let Some(blob) = chunks.try_next().await? {
            for triple in blob.chunks_exact(12) {
                let f = |i: usize| {
                    f32::from_le_bytes([triple[i], triple[i + 1], triple[i + 2], triple[i + 3]])
                };
                x.push(f(0));
                y.push(f(4));
                z.push(f(8));
            }
        }
        let corrupt =
            |e: &dyn std::fmt::Display| StoreError::Corrupt(format!("recording {id}: {e}"));
        let rate = SampleRate::new(rate_hz).map_err(|e| corrupt(&e))?;
        Recording::new(rate, x, y, z).map_err(|e| corrupt(&e))
    }
}

#[async_trait]
impl Database for SqliteDb {
    fn backend(&self) -> Backend {
        Backend::Sqlite
    }

    async fn check_ready(&self) -> Result<(), StoreError> {
        let applied: i64 = sqlx::query_scalar(APPLIED_SQL)
            .fetch_one(&self.pool)
            .await?;
        all_applied(applied, &MIGRATOR)
    }

    fn listen_for_jobs(&self, _notify: Arc<Notify>) -> Option<JoinHandle<()>> {
        None
    }

    /// Writes each recording's inline chunks to the blob store, records their checksums and deletes them
    /// from the database, one recording per transaction (an interrupted move resumes at the next start;
    /// a blob written twice is simply overwritten).
    async fn move_legacy_chunks(&self, blobs: &BlobStore) -> Result<u64, StoreError> {
        let ids: Vec<RecordingId> =
            sqlx::query_scalar("SELECT DISTINCT recording_id FROM legacy_recording_chunks")
                .fetch_all(&self.pool)
                .await?;
        for id in &ids {
            let recording = self.legacy_recording(id).await?;
            let chunks = blobs.put_recording(id, &recording, CHUNK_SAMPLES).await?;
            let mut tx = self.begin_write().await?;
            Self::insert_chunk_refs(&mut tx, id, &chunks).await?;
            sqlx::query("DELETE FROM legacy_recording_chunks WHERE recording_id = $1")
                .bind(id)
                .execute(&mut *tx)
                .await?;
            tx.commit().await?;
        }
        Ok(ids.len() as u64)
    }

    async fn close(&self) {
        self.pool.close().await;
    }
}

/// Every migration this binary knows is applied (a node of an older version may still be running).
pub(super) fn all_applied(
    applied: i64,
    migrator: &sqlx::migrate::Migrator,
) -> Result<(), StoreError> {
    let known = migrator.iter().count() as i64;
    if applied < known {
        return Err(StoreError::Corrupt(format!(
            "{applied} of {known} migrations applied"
        )));
    }
    Ok(())
}

/// Applied migrations, as either backend counts them.
pub(super) const APPLIED_SQL: &str = "SELECT COUNT(*) FROM _sqlx_migrations WHERE success = true";
