//! The audit trail: one row per security-relevant act of a tenant (keys created and revoked, deletions,
//! erasures, exports), naming the actor's API key id, the action, the target row's id and the time.
//! Never a label (operator and vehicle labels are health data) nor a query string.

use super::postgres::PgDb;
use super::sqlite::SqliteDb;
use super::{StoreError, now};
use crate::ids::{AuditId, KeyId};
use crate::store::keys::hash_key;
use crate::timestamp::Timestamp;
use async_trait::async_trait;
use serde::Serialize;

/// What was done.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum AuditAction {
    /// An API key was created (the target is the key's id).
    KeyCreated,
    /// An API key was revoked.
    KeyRevoked,
    /// A recording was deleted.
    RecordingDeleted,
    /// A recording was erased with its samples, assessments, results and series (`?erase=true`).
    RecordingErased,
    /// An operator was deleted (with `?cascade=true`, its recordings too).
    OperatorDeleted,
    /// An operator was erased with every recording labelled with it and all derived from them.
    OperatorErased,
    /// An operator's days were exported as CSV.
    DaysExported,
    /// An assessment's PDF report was downloaded.
    ReportExported,
    /// An operator's PDF report was downloaded.
    OperatorReportExported,
    /// An assessment (with its scenarios, results and series) was deleted.
    AssessmentDeleted,
    /// An assessment was erased (`?erase=true`: even while queued or running).
    AssessmentErased,
}

impl AuditAction {
    const ALL: [Self; 11] = [
        Self::KeyCreated,
        Self::KeyRevoked,
        Self::RecordingDeleted,
        Self::RecordingErased,
        Self::OperatorDeleted,
        Self::OperatorErased,
        Self::DaysExported,
        Self::ReportExported,
        Self::OperatorReportExported,
        Self::AssessmentDeleted,
        Self::AssessmentErased,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Self::KeyCreated => "key_created",
            Self::KeyRevoked => "key_revoked",
            Self::RecordingDeleted => "recording_deleted",
            Self::RecordingErased => "recording_erased",
            Self::OperatorDeleted => "operator_deleted",
            Self::OperatorErased => "operator_erased",
            Self::DaysExported => "days_exported",
            Self::ReportExported => "report_exported",
            Self::OperatorReportExported => "operator_report_exported",
            Self::AssessmentDeleted => "assessment_deleted",
            Self::AssessmentErased => "assessment_erased",
        }
    }
}

/// Not an action this version knows.
#[derive(Debug, thiserror::Error)]
#[error("unknown audit action {0:?}")]
pub struct UnknownAction(String);

impl TryFrom<String> for AuditAction {
    type Error = UnknownAction;
    fn try_from(s: String) -> Result<Self, UnknownAction> {
        Self::ALL
            .into_iter()
            .find(|a| a.as_str() == s)
            .ok_or(UnknownAction(s))
    }
}

/// One audit event.
#[derive(Clone, Debug, Serialize, sqlx::FromRow, utoipa::ToSchema)]
pub struct AuditEvent {
    pub id: AuditId,
    pub at: Timestamp,
    /// The API key that acted; absent for the command line (`spinedose keys`).
    pub actor_key_id: Option<KeyId>,
    #[sqlx(try_from = "String")]
    pub action: AuditAction,
    /// The id of the key, recording or operator acted on.
    pub target_id: String,
}

/// The audit rows.
#[async_trait]
pub trait AuditRows {
    /// Appends an event to `tenant`'s trail.
    async fn record_audit(
        &self,
        tenant: &str,
        actor: Option<&KeyId>,
        action: AuditAction,
        target_id: &str,
    ) -> Result<(), StoreError>;

    /// `tenant`'s events, newest first, before the cursor; and whether more follow.
    async fn list_audit(
        &self,
        tenant: &str,
        before: Option<&AuditId>,
        limit: u32,
    ) -> Result<(Vec<AuditEvent>, bool), StoreError>;

    /// The id of an active key (the actor of a request).
    async fn key_id_for(&self, key: &str) -> Result<Option<KeyId>, StoreError>;

    /// `spinedose store copy`: every tenant's events after `after`, in id order, at most `limit`.
    async fn export_audit(
        &self,
        after: Option<&AuditId>,
        limit: i64,
    ) -> Result<Vec<(String, AuditEvent)>, StoreError>;

    /// Inserts the event unless its id is there; true when inserted.
    async fn import_audit(&self, tenant: &str, event: &AuditEvent) -> Result<bool, StoreError>;
}

/// An exported event: its tenant and the event.
#[derive(sqlx::FromRow)]
struct ExportRow {
    tenant: String,
    #[sqlx(flatten)]
    event: AuditEvent,
}

macro_rules! audit_rows {
    ($backend:ty) => {
        #[async_trait]
        impl AuditRows for $backend {
            async fn record_audit(
                &self,
                tenant: &str,
                actor: Option<&KeyId>,
                action: AuditAction,
                target_id: &str,
            ) -> Result<(), StoreError> {
                sqlx::query(
                    "INSERT INTO audit_events (id, tenant, at, actor_key_id, action, target_id) \
                     VALUES ($1, $2, $3, $4, $5, $6)",
                )
                .bind(AuditId::new())
                .bind(tenant)
                .bind(now())
                .bind(actor)
                .bind(action.as_str())
                .bind(target_id)
                .execute(&self.pool)
                .await?;
                Ok(())
            }

            async fn list_audit(
                &self,
                tenant: &str,
                before: Option<&AuditId>,
                limit: u32,
            ) -> Result<(Vec<AuditEvent>, bool), StoreError> {
                let limit = limit.clamp(1, 500);
                let rows: Vec<AuditEvent> = sqlx::query_as(
                    "SELECT id, at, actor_key_id, action, target_id FROM audit_events \
                     WHERE tenant = $1 AND ($2 IS NULL OR id < $2) ORDER BY id DESC LIMIT $3",
                )
                .bind(tenant)
                .bind(before)
                .bind(i64::from(limit) + 1)
                .fetch_all(&self.pool)
                .await?;
                let more = rows.len() > limit as usize;
                Ok((rows.into_iter().take(limit as usize).collect(), more))
            }

            async fn export_audit(
                &self,
                after: Option<&AuditId>,
                limit: i64,
            ) -> Result<Vec<(String, AuditEvent)>, StoreError> {
                let rows: Vec<ExportRow> = sqlx::query_as(
                    "SELECT tenant, id, at, actor_key_id, action, target_id FROM audit_events \
                     WHERE ($1 IS NULL OR id > $1) ORDER BY id LIMIT $2",
                )
                .bind(after)
                .bind(limit)
                .fetch_all(&self.pool)
                .await?;
                Ok(rows.into_iter().map(|r| (r.tenant, r.event)).collect())
            }

            async fn import_audit(&self, tenant: &str, e: &AuditEvent) -> Result<bool, StoreError> {
                let done = sqlx::query(
                    "INSERT INTO audit_events (id, tenant, at, actor_key_id, action, target_id) \
                     VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (id) DO NOTHING",
                )
                .bind(&e.id)
                .bind(tenant)
                .bind(e.at)
                .bind(&e.actor_key_id)
                .bind(e.action.as_str())
                .bind(&e.target_id)
                .execute(&self.pool)
                .await?;
                Ok(done.rows_affected() == 1)
            }

            async fn key_id_for(&self, key: &str) -> Result<Option<KeyId>, StoreError> {
                Ok(sqlx::query_scalar(
                    "SELECT id FROM api_keys WHERE key_sha256 = $1 AND revoked_at IS NULL",
                )
                .bind(hash_key(key))
                .fetch_optional(&self.pool)
                .await?)
            }
        }
    };
}

audit_rows!(SqliteDb);
audit_rows!(PgDb);
