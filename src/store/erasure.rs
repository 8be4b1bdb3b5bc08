//! Erasure (`?erase=true` on deleting a recording or an operator): the recording rows, their chunk
//! references and idempotency keys, every assessment of them with its job, result and series, and the
//! samples in the blob store, gone. An operator's days and working life are computed from those rows when
//! asked, so nothing derived outlives them. On SQLite, `secure_delete` (set on every connection) zeroes
//! the freed content and the WAL is checkpointed and truncated after an erasure, so the erased bytes do
//! not linger in the files either; on PostgreSQL the dead tuples are gone once (auto)vacuum has run.
//!
//! A done assessment this node remembers (see [`super::read_cache`]) is forgotten when the erasure
//! commits; a node that did not erase answers it from memory for at most `--auth-cache-ttl-s` more.
//!
//! The audit trail keeps that an erasure happened (the erased row's opaque id, the actor, the time): no
//! label and nothing of the data.

use super::blobs::BlobError;
use super::operators::OperatorDeleted;
use super::postgres::PgDb;
use super::recordings::RECORDING_CASCADE;
use super::sqlite::SqliteDb;
use super::{Store, StoreError};
use crate::ids::{OperatorId, RecordingId};
use async_trait::async_trait;

/// The rows of an erasure.
#[async_trait]
pub trait ErasureRows {
    /// Deletes the recording and everything that refers to it; false when the tenant has no such
    /// recording.
    async fn erase_recording_rows(
        &self,
        tenant: &str,
        id: &RecordingId,
    ) -> Result<bool, StoreError>;

    /// Makes the erased rows' bytes unrecoverable from the database files (SQLite: a WAL checkpoint that
    /// truncates it; PostgreSQL: nothing to do before vacuum).
    async fn scrub_after_erasure(&self) -> Result<(), StoreError>;
}

macro_rules! erasure_rows {
    ($backend:ty) => {
        #[async_trait]
        impl ErasureRows for $backend {
            async fn erase_recording_rows(
                &self,
                tenant: &str,
                id: &RecordingId,
            ) -> Result<bool, StoreError> {
                let mut tx = self.begin_write().await?;
                let found: Option<RecordingId> =
                    sqlx::query_scalar("SELECT id FROM recordings WHERE tenant = $1 AND id = $2")
                        .bind(tenant)
                        .bind(id)
                        .fetch_optional(&mut *tx)
                        .await?;
                if found.is_none() {
                    return Ok(false);
                }
                for sql in RECORDING_CASCADE {
                    sqlx::query(sql).bind(id).execute(&mut *tx).await?;
                }
                tx.commit().await?;
                Ok(true)
            }

            async fn scrub_after_erasure(&self) -> Result<(), StoreError> {
                self.scrub().await
            }
        }
    };
}

erasure_rows!(SqliteDb);
erasure_rows!(PgDb);

impl SqliteDb {
    async fn scrub(&self) -> Result<(), StoreError> {
        // Readers holding an older snapshot can keep a checkpoint from finishing: the next erasure or
        // SQLite's own checkpoints get the rest.
        let (busy, _, _): (i64, i64, i64) = sqlx::query_as("PRAGMA wal_checkpoint(TRUNCATE)")
            .fetch_one(&self.pool)
            .await?;
        if busy != 0 {
            tracing::warn!("WAL checkpoint after an erasure could not finish; it completes later");
        }
        Ok(())
    }
}

impl PgDb {
    async fn scrub(&self) -> Result<(), StoreError> {
        Ok(())
    }
}

/// What an erasure found.
#[derive(Debug, PartialEq, Eq)]
pub enum Erased {
    Yes,
    NotFound,
}

impl Store {
    /// Erases one recording (see the module docs).
    pub async fn erase_recording(
        &self,
        tenant: &str,
        id: &RecordingId,
    ) -> Result<Erased, StoreError> {
        if !self.erase_recording_rows(tenant, id).await? {
            return Ok(Erased::NotFound);
        }
        // This node answers none of the erased assessments from memory (other nodes: within the TTL).
        self.forget_done_views();
        self.erase_samples(std::slice::from_ref(id)).await?;
        self.scrub_after_erasure().await?;
        Ok(Erased::Yes)
    }

    /// Erases an operator and every recording labelled with its `external_id` (see the module docs).
    pub async fn erase_operator(
        &self,
        tenant: &str,
        id: &OperatorId,
    ) -> Result<Erased, StoreError> {
        let recordings = match self.delete_operator_rows(tenant, id, true).await? {
            OperatorDeleted::Yes(recordings) => recordings,
            OperatorDeleted::NotFound => return Ok(Erased::NotFound),
            OperatorDeleted::HasRecordings(_) => {
                return Err(StoreError::Corrupt(
                    "a cascading delete refused the operator's recordings".into(),
                ));
            }
        };
        self.forget_done_views();
        self.erase_samples(&recordings).await?;
        self.scrub_after_erasure().await?;
        Ok(Erased::Yes)
    }

    /// Deletes the samples, failing (rather than leaving them to the sweeper) when the blob store refuses.
    async fn erase_samples(&self, ids: &[RecordingId]) -> Result<(), BlobError> {
        for id in ids {
            self.blobs().delete_recording(id).await?;
        }
        Ok(())
    }
}
