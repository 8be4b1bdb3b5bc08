//! Webhooks as rows (docs/integrator-guide.md "Webhooks"): a tenant's subscriptions, the outbox of their deliveries and the
//! operator-day bookkeeping, shared by both backends.
//!
//! The outbox is written in the transaction that makes an event happen: [`SqliteDb::outbox_assessment`]
//! (and PostgreSQL's) runs inside the job's completion or failure, so a crash loses no event and a
//! rolled-back completion sends none. Each row is one delivery (one event for one webhook) with a
//! `webhook-id` of its own that every attempt repeats. The delivery loop claims due rows under a lease (as
//! workers claim jobs: `FOR UPDATE SKIP LOCKED` on PostgreSQL, `BEGIN IMMEDIATE` on SQLite) and records
//! each attempt while it holds the lease. Nothing here has a foreign key to assessments, recordings or
//! operators, so no delete is ever blocked by a delivery.

use super::assessments::AssessmentKind;
use super::postgres::PgDb;
use super::sqlite::SqliteDb;
use super::{StoreError, now, now_ms};
use crate::ids::{AssessmentId, DeliveryId, OperatorId, RecordingId, WebhookId};
use crate::jobs::JobFailure;
use crate::timestamp::Timestamp;
use crate::webhooks::event::{self, AssessmentData, EventType, decode_events, encode_events};
use crate::webhooks::signing::Secret;
use async_trait::async_trait;
use sqlx::{Postgres, Sqlite, Transaction};

/// A webhook as the API shows it (never its secret, after creation).
#[derive(Clone, Debug, PartialEq)]
pub struct Webhook {
    pub id: WebhookId,
    pub url: String,
    pub events: Vec<EventType>,
    pub created_at: Timestamp,
}

/// Where a delivery is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum DeliveryStatus {
    /// Not delivered yet; the next attempt is at `next_attempt_at`.
    Pending,
    /// A 2xx answer was received.
    Delivered,
    /// No 2xx answer within the retry window (a day), or the target became forbidden.
    Failed,
}

impl DeliveryStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pending => "pending",
            Self::Delivered => "delivered",
            Self::Failed => "failed",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        [Self::Pending, Self::Delivered, Self::Failed]
            .into_iter()
            .find(|v| v.as_str() == s)
    }
}

/// One delivery of the log.
#[derive(Clone, Debug, PartialEq)]
pub struct Delivery {
    pub id: DeliveryId,
    /// The `webhook-id` header of every attempt.
    pub msg_id: String,
    pub event_type: EventType,
    pub status: DeliveryStatus,
    pub attempts: i64,
    pub created_at: Timestamp,
    /// When the next attempt is due (pending deliveries only), Unix ms.
    pub next_attempt_ms: Option<i64>,
    pub last_attempt_at: Option<Timestamp>,
    pub last_status_code: Option<i64>,
    pub last_error: Option<String>,
    pub finished_at: Option<Timestamp>,
}

/// A delivery the loop holds the lease of, with what it needs to send it.
#[derive(Clone, Debug)]
pub struct ClaimedDelivery {
    pub id: DeliveryId,
    pub msg_id: String,
    pub event_type: EventType,
    /// The body, byte for byte what is signed.
    pub payload: String,
    /// Attempts made before this one.
    pub attempts: i64,
    /// The event's time (the retry window runs from it).
    pub created_at: Timestamp,
    pub url: String,
    /// `whsec_…` (parsed by the loop).
    pub secret: String,
}

/// Who claims deliveries: the loop's id (the lease owner) and its node.
#[derive(Clone, Copy, Debug)]
pub struct DeliveryLease<'a> {
    pub owner: &'a str,
    pub node: &'a str,
    pub lease_ms: i64,
}

/// What comes of an attempt.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AttemptOutcome {
    Delivered,
    /// Try again at this Unix ms.
    Retry {
        at_ms: i64,
    },
    /// No more attempts.
    Failed,
}

/// An attempt as recorded.
#[derive(Clone, Copy, Debug)]
pub struct AttemptRecord<'a> {
    /// False when the delivery is given up without a request (its window elapsed while no node ran).
    pub attempted: bool,
    pub status_code: Option<u16>,
    pub error: Option<&'a str>,
    pub outcome: AttemptOutcome,
}

/// What an operator-day check reads: the tenant, and the done assessment's recording with its labels and
/// the operator they name (each `None` when erased meanwhile).
#[derive(Clone, Debug)]
pub struct DayCheckSubject {
    pub tenant: String,
    pub recording_id: Option<RecordingId>,
    pub measured_at: Option<String>,
    pub operator: Option<(OperatorId, String)>,
}

/// An operator day that reached a level, and the event announcing it.
#[derive(Clone, Debug)]
pub struct DayNotice {
    pub tenant: String,
    pub operator_id: OperatorId,
    /// YYYY-MM-DD.
    pub day: String,
    /// 1 above the action value, 2 above the limit value.
    pub level: i64,
    pub event: EventType,
    pub payload: String,
}

/// The rows deleted with an operator (in its delete's transaction): the deliveries about its days and the
/// levels its days were announced at. `$1` the tenant, `$2` the operator's id.
pub(super) const OPERATOR_CASCADE: [&str; 2] = [
    "DELETE FROM webhook_deliveries WHERE tenant = $1 AND operator_id = $2",
    "DELETE FROM webhook_day_levels WHERE tenant = $1 AND operator_id = $2",
];

/// Webhooks, their outbox and the operator-day bookkeeping.
#[async_trait]
pub trait WebhookRows {
    async fn create_webhook(
        &self,
        tenant: &str,
        url: &str,
        events: &[EventType],
        secret: &Secret,
    ) -> Result<Webhook, StoreError>;

    async fn webhook(&self, tenant: &str, id: &WebhookId) -> Result<Option<Webhook>, StoreError>;

    /// One page of the tenant's webhooks, newest first (ids before `before`), and whether more follow.
    async fn list_webhooks(
        &self,
        tenant: &str,
        before: Option<&WebhookId>,
        limit: u32,
    ) -> Result<(Vec<Webhook>, bool), StoreError>;

    /// Deletes the webhook and its deliveries (pending ones are never attempted); false when the tenant
    /// has no such webhook.
    async fn delete_webhook(&self, tenant: &str, id: &WebhookId) -> Result<bool, StoreError>;

    /// One page of a webhook's deliveries, newest first, and whether more follow.
    async fn list_deliveries(
        &self,
        tenant: &str,
        webhook: &WebhookId,
        before: Option<&DeliveryId>,
        limit: u32,
    ) -> Result<(Vec<Delivery>, bool), StoreError>;

    /// Claims up to `limit` pending deliveries that are due and whose lease (if any) expired.
    async fn claim_deliveries(
        &self,
        lease: &DeliveryLease<'_>,
        limit: u32,
    ) -> Result<Vec<ClaimedDelivery>, StoreError>;

    /// Records an attempt and releases the lease, while `owner` holds it; false when it no longer does
    /// (the webhook was deleted, or the lease expired and another node claimed the delivery).
    async fn finish_attempt(
        &self,
        id: &DeliveryId,
        owner: &str,
        attempt: &AttemptRecord<'_>,
    ) -> Result<bool, StoreError>;

    /// Releases the leases `node` holds (its previous life crashed mid-attempt): they are due at once.
    async fn release_node_deliveries(&self, node: &str) -> Result<u64, StoreError>;

    /// The operator-day checks inserted before `created_before_ms` and not done yet (a crash came
    /// between a completion and its check), oldest first.
    async fn due_day_checks(
        &self,
        created_before_ms: i64,
        limit: u32,
    ) -> Result<Vec<AssessmentId>, StoreError>;

    /// Inserts a day check for the tenant's `assessment` (a recording just dated into a day) when one of
    /// its webhooks takes operator-day events; true when there is one to run.
    async fn request_day_check(
        &self,
        tenant: &str,
        assessment: &AssessmentId,
    ) -> Result<bool, StoreError>;

    /// What the check of `assessment` needs; `None` when there is no such check (done already).
    async fn day_check_subject(
        &self,
        assessment: &AssessmentId,
    ) -> Result<Option<DayCheckSubject>, StoreError>;

    /// Ends the check of `assessment` and, with a notice whose level the day had not been announced at,
    /// records the level and writes the notice's deliveries, in one transaction. False when the check was
    /// done already (by another node); nothing is written then.
    async fn finish_day_check(
        &self,
        assessment: &AssessmentId,
        notice: Option<&DayNotice>,
    ) -> Result<bool, StoreError>;
}

#[derive(sqlx::FromRow)]
struct WebhookRow {
    id: WebhookId,
    url: String,
    events: String,
    created_at: Timestamp,
}

impl From<WebhookRow> for Webhook {
    fn from(r: WebhookRow) -> Self {
        Self {
            id: r.id,
            url: r.url,
            events: decode_events(&r.events),
            created_at: r.created_at,
        }
    }
}

const WEBHOOK_COLUMNS: &str = "id, url, events, created_at";

#[derive(sqlx::FromRow)]
struct DeliveryRow {
    id: DeliveryId,
    msg_id: String,
    event_type: String,
    status: String,
    attempts: i64,
    created_at: Timestamp,
    next_attempt_ms: i64,
    last_attempt_at: Option<Timestamp>,
    last_status_code: Option<i64>,
    last_error: Option<String>,
    finished_at: Option<Timestamp>,
}

const DELIVERY_COLUMNS: &str = "id, msg_id, event_type, status, attempts, created_at, next_attempt_ms, \
     last_attempt_at, last_status_code, last_error, finished_at";

fn event_type(id: &DeliveryId, s: &str) -> Result<EventType, StoreError> {
    EventType::parse(s)
        .ok_or_else(|| StoreError::Corrupt(format!("delivery {id}: event type {s:?}")))
}

impl TryFrom<DeliveryRow> for Delivery {
    type Error = StoreError;
    fn try_from(r: DeliveryRow) -> Result<Self, StoreError> {
        let status = DeliveryStatus::parse(&r.status).ok_or_else(|| {
            StoreError::Corrupt(format!("delivery {}: status {:?}", r.id, r.status))
        })?;
        Ok(Self {
            event_type: event_type(&r.id, &r.event_type)?,
            next_attempt_ms: (status == DeliveryStatus::Pending).then_some(r.next_attempt_ms),
            status,
            id: r.id,
            msg_id: r.msg_id,
            attempts: r.attempts,
            created_at: r.created_at,
            last_attempt_at: r.last_attempt_at,
            last_status_code: r.last_status_code,
            last_error: r.last_error,
            finished_at: r.finished_at,
        })
    }
}

/// The `webhook-id` of a delivery: `msg_` and its id's hex digits.
fn msg_id(id: &DeliveryId) -> String {
    format!("msg_{}", id.as_str().replace('-', ""))
}

fn encode(e: serde_json::Error) -> StoreError {
    StoreError::Corrupt(format!("event not serialisable: {e}"))
}

/// The webhooks of a tenant with their event types.
type Subscriptions = Vec<(WebhookId, Vec<EventType>)>;

macro_rules! webhook_rows {
    ($backend:ty, $db:ty, $claim_lock:literal) => {
        impl $backend {
            async fn subscriptions(
                tx: &mut Transaction<'static, $db>,
                tenant: &str,
            ) -> Result<Subscriptions, StoreError> {
                let rows: Vec<(WebhookId, String)> =
                    sqlx::query_as("SELECT id, events FROM webhooks WHERE tenant = $1 ORDER BY id")
                        .bind(tenant)
                        .fetch_all(&mut **tx)
                        .await?;
                Ok(rows
                    .into_iter()
                    .map(|(id, events)| (id, decode_events(&events)))
                    .collect())
            }

            /// One pending delivery per webhook of `subs` subscribed to `event`.
            async fn insert_deliveries(
                tx: &mut Transaction<'static, $db>,
                tenant: &str,
                subs: &Subscriptions,
                event: EventType,
                payload: &str,
                operator: Option<&OperatorId>,
            ) -> Result<u64, StoreError> {
                let (at, at_ms) = (now(), now_ms());
                let mut n = 0;
                for (webhook, _) in subs.iter().filter(|(_, events)| events.contains(&event)) {
                    let id = DeliveryId::new();
                    sqlx::query(
                        "INSERT INTO webhook_deliveries (id, webhook_id, tenant, msg_id, event_type, payload, \
                         operator_id, status, attempts, created_at, next_attempt_ms) \
                         VALUES ($1, $2, $3, $4, $5, $6, $7, 'pending', 0, $8, $9)",
                    )
                    .bind(&id)
                    .bind(webhook)
                    .bind(tenant)
                    .bind(msg_id(&id))
                    .bind(event.as_str())
                    .bind(payload)
                    .bind(operator)
                    .bind(at)
                    .bind(at_ms)
                    .execute(&mut **tx)
                    .await?;
                    n += 1;
                }
                Ok(n)
            }

            /// The outbox rows of a finished job, in the caller's (the completion's or failure's)
            /// transaction: `assessment.done` or `assessment.failed` for each subscribed webhook and, for a
            /// done assessment of an operator's recording when a webhook takes operator-day events, the
            /// day check that follows the commit ([`crate::webhooks::operator_days`]).
            pub(super) async fn outbox_assessment(
                tx: &mut Transaction<'static, $db>,
                job: &AssessmentId,
                failure: Option<&JobFailure>,
            ) -> Result<(), StoreError> {
                let row: Option<(String, RecordingId, Option<String>, String, Option<AssessmentId>)> =
                    sqlx::query_as(
                        "SELECT a.tenant, a.recording_id, r.operator_id, a.kind, a.baseline_assessment_id \
                         FROM assessments a JOIN recordings r ON r.id = a.recording_id WHERE a.id = $1",
                    )
                    .bind(job)
                    .fetch_optional(&mut **tx)
                    .await?;
                let Some((tenant, recording, operator, kind, baseline)) = row else {
                    return Ok(());
                };
                let kind = AssessmentKind::try_from(kind)?;
                let subs = Self::subscriptions(tx, &tenant).await?;
                if subs.is_empty() {
                    return Ok(());
                }
                let (event, data) = match failure {
                    None => (
                        EventType::AssessmentDone,
                        AssessmentData::done(job.clone(), recording),
                    ),
                    Some(f) => (
                        EventType::AssessmentFailed,
                        AssessmentData::failed(job.clone(), recording, f),
                    ),
                };
                let data = data.of_kind(kind, baseline);
                let payload = event::body(event, now(), data).map_err(encode)?;
                Self::insert_deliveries(tx, &tenant, &subs, event, &payload, None).await?;
                let wants_days = subs
                    .iter()
                    .any(|(_, events)| events.iter().any(|e| e.is_operator_day()));
                // A scenario is no measurement: it never moves, nor announces, an operator's day.
                if failure.is_none()
                    && kind == AssessmentKind::Measured
                    && operator.is_some()
                    && wants_days
                {
                    sqlx::query(
                        "INSERT INTO webhook_day_checks (assessment_id, tenant, created_ms) \
                         VALUES ($1, $2, $3) ON CONFLICT (assessment_id) DO NOTHING",
                    )
                    .bind(job)
                    .bind(&tenant)
                    .bind(now_ms())
                    .execute(&mut **tx)
                    .await?;
                }
                Ok(())
            }
        }

        #[async_trait]
        impl WebhookRows for $backend {
            async fn create_webhook(
                &self,
                tenant: &str,
                url: &str,
                events: &[EventType],
                secret: &Secret,
            ) -> Result<Webhook, StoreError> {
                let webhook = Webhook {
                    id: WebhookId::new(),
                    url: url.to_owned(),
                    events: events.to_vec(),
                    created_at: now(),
                };
                let mut tx = self.begin_write().await?;
                sqlx::query(
                    "INSERT INTO webhooks (id, tenant, url, events, secret, created_at) \
                     VALUES ($1, $2, $3, $4, $5, $6)",
                )
                .bind(&webhook.id)
                .bind(tenant)
                .bind(url)
                .bind(encode_events(events))
                .bind(secret.as_str())
                .bind(webhook.created_at)
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(webhook)
            }

            async fn webhook(
                &self,
                tenant: &str,
                id: &WebhookId,
            ) -> Result<Option<Webhook>, StoreError> {
                let row: Option<WebhookRow> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {WEBHOOK_COLUMNS} FROM webhooks WHERE tenant = $1 AND id = $2"
                )))
                .bind(tenant)
                .bind(id)
                .fetch_optional(&self.pool)
                .await?;
                Ok(row.map(Webhook::from))
            }

            async fn list_webhooks(
                &self,
                tenant: &str,
                before: Option<&WebhookId>,
                limit: u32,
            ) -> Result<(Vec<Webhook>, bool), StoreError> {
                let limit = limit.clamp(1, 500);
                let rows: Vec<WebhookRow> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {WEBHOOK_COLUMNS} FROM webhooks WHERE tenant = $1 AND ($2 IS NULL OR id < $2) \
                     ORDER BY id DESC LIMIT $3"
                )))
                .bind(tenant)
                .bind(before)
                .bind(i64::from(limit) + 1)
                .fetch_all(&self.pool)
                .await?;
                let more = rows.len() > limit as usize;
                Ok((
                    rows.into_iter()
                        .take(limit as usize)
                        .map(Webhook::from)
                        .collect(),
                    more,
                ))
            }

            async fn delete_webhook(&self, tenant: &str, id: &WebhookId) -> Result<bool, StoreError> {
                let mut tx = self.begin_write().await?;
                let done = sqlx::query("DELETE FROM webhooks WHERE tenant = $1 AND id = $2")
                    .bind(tenant)
                    .bind(id)
                    .execute(&mut *tx)
                    .await?;
                if done.rows_affected() == 0 {
                    return Ok(false);
                }
                sqlx::query("DELETE FROM webhook_deliveries WHERE webhook_id = $1")
                    .bind(id)
                    .execute(&mut *tx)
                    .await?;
                tx.commit().await?;
                Ok(true)
            }

            async fn list_deliveries(
                &self,
                tenant: &str,
                webhook: &WebhookId,
                before: Option<&DeliveryId>,
                limit: u32,
            ) -> Result<(Vec<Delivery>, bool), StoreError> {
                let limit = limit.clamp(1, 500);
                let rows: Vec<DeliveryRow> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {DELIVERY_COLUMNS} FROM webhook_deliveries WHERE tenant = $1 AND webhook_id = $2 \
                     AND ($3 IS NULL OR id < $3) ORDER BY id DESC LIMIT $4"
                )))
                .bind(tenant)
                .bind(webhook)
                .bind(before)
                .bind(i64::from(limit) + 1)
                .fetch_all(&self.pool)
                .await?;
                let more = rows.len() > limit as usize;
                let items = rows
                    .into_iter()
                    .take(limit as usize)
                    .map(Delivery::try_from)
                    .collect::<Result<_, _>>()?;
                Ok((items, more))
            }

            async fn claim_deliveries(
                &self,
                lease: &DeliveryLease<'_>,
                limit: u32,
            ) -> Result<Vec<ClaimedDelivery>, StoreError> {
                let mut tx = self.begin_write().await?;
                let now_ms = now_ms();
                let ids: Vec<DeliveryId> = sqlx::query_scalar(concat!(
                    "SELECT id FROM webhook_deliveries WHERE status = 'pending' AND next_attempt_ms <= $1 \
                     AND (lease_until_ms IS NULL OR lease_until_ms < $1) ORDER BY next_attempt_ms LIMIT $2",
                    $claim_lock
                ))
                .bind(now_ms)
                .bind(i64::from(limit.max(1)))
                .fetch_all(&mut *tx)
                .await?;
                let mut claimed = Vec::with_capacity(ids.len());
                for id in ids {
                    sqlx::query(
                        "UPDATE webhook_deliveries SET lease_owner = $1, lease_node = $2, lease_until_ms = $3 \
                         WHERE id = $4",
                    )
                    .bind(lease.owner)
                    .bind(lease.node)
                    .bind(now_ms + lease.lease_ms)
                    .bind(&id)
                    .execute(&mut *tx)
                    .await?;
                    let row: Option<(String, String, String, i64, Timestamp, String, String)> =
                        sqlx::query_as(
                            "SELECT d.msg_id, d.event_type, d.payload, d.attempts, d.created_at, w.url, w.secret \
                             FROM webhook_deliveries d JOIN webhooks w ON w.id = d.webhook_id WHERE d.id = $1",
                        )
                        .bind(&id)
                        .fetch_optional(&mut *tx)
                        .await?;
                    // A delivery without its webhook cannot be (they are deleted together): skipped.
                    let Some((msg_id, event, payload, attempts, created_at, url, secret)) = row else {
                        continue;
                    };
                    claimed.push(ClaimedDelivery {
                        event_type: event_type(&id, &event)?,
                        id,
                        msg_id,
                        payload,
                        attempts,
                        created_at,
                        url,
                        secret,
                    });
                }
                tx.commit().await?;
                Ok(claimed)
            }

            async fn finish_attempt(
                &self,
                id: &DeliveryId,
                owner: &str,
                attempt: &AttemptRecord<'_>,
            ) -> Result<bool, StoreError> {
                let at = now();
                let (status, next_ms, finished) = match attempt.outcome {
                    AttemptOutcome::Delivered => (DeliveryStatus::Delivered, 0, Some(at)),
                    AttemptOutcome::Failed => (DeliveryStatus::Failed, 0, Some(at)),
                    AttemptOutcome::Retry { at_ms } => (DeliveryStatus::Pending, at_ms, None),
                };
                let mut tx = self.begin_write().await?;
                // A final delivery keeps no body: the log says what happened, not what was sent. A
                // delivery given up without a request keeps its last answer, and says why after it.
                let done = sqlx::query(
                    "UPDATE webhook_deliveries SET attempts = attempts + $1, \
                     last_attempt_at = CASE WHEN $1 = 1 THEN $2 ELSE last_attempt_at END, \
                     last_status_code = CASE WHEN $1 = 1 THEN $3 ELSE last_status_code END, \
                     last_error = CASE WHEN $1 = 1 THEN $4 \
                     ELSE $4 || COALESCE('; the last attempt: ' || last_error, '') END, \
                     status = $5, next_attempt_ms = $6, \
                     payload = CASE WHEN $5 = 'pending' THEN payload ELSE '' END, finished_at = $7, \
                     lease_owner = NULL, lease_node = NULL, lease_until_ms = NULL \
                     WHERE id = $8 AND lease_owner = $9",
                )
                .bind(i64::from(attempt.attempted))
                .bind(at)
                .bind(attempt.status_code.map(i64::from))
                .bind(attempt.error)
                .bind(status.as_str())
                .bind(next_ms)
                .bind(finished)
                .bind(id)
                .bind(owner)
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(done.rows_affected() == 1)
            }

            async fn release_node_deliveries(&self, node: &str) -> Result<u64, StoreError> {
                let mut tx = self.begin_write().await?;
                let done = sqlx::query(
                    "UPDATE webhook_deliveries SET lease_owner = NULL, lease_node = NULL, lease_until_ms = NULL \
                     WHERE status = 'pending' AND lease_node = $1",
                )
                .bind(node)
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(done.rows_affected())
            }

            async fn due_day_checks(
                &self,
                created_before_ms: i64,
                limit: u32,
            ) -> Result<Vec<AssessmentId>, StoreError> {
                Ok(sqlx::query_scalar(
                    "SELECT assessment_id FROM webhook_day_checks WHERE created_ms < $1 \
                     ORDER BY created_ms LIMIT $2",
                )
                .bind(created_before_ms)
                .bind(i64::from(limit.max(1)))
                .fetch_all(&self.pool)
                .await?)
            }

            async fn request_day_check(
                &self,
                tenant: &str,
                assessment: &AssessmentId,
            ) -> Result<bool, StoreError> {
                let mut tx = self.begin_write().await?;
                let subs = Self::subscriptions(&mut tx, tenant).await?;
                if !subs
                    .iter()
                    .any(|(_, events)| events.iter().any(|e| e.is_operator_day()))
                {
                    return Ok(false);
                }
                sqlx::query(
                    "INSERT INTO webhook_day_checks (assessment_id, tenant, created_ms) \
                     VALUES ($1, $2, $3) ON CONFLICT (assessment_id) DO NOTHING",
                )
                .bind(assessment)
                .bind(tenant)
                .bind(now_ms())
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(true)
            }

            async fn day_check_subject(
                &self,
                assessment: &AssessmentId,
            ) -> Result<Option<DayCheckSubject>, StoreError> {
                type Row = (
                    String,
                    Option<RecordingId>,
                    Option<String>,
                    Option<String>,
                    Option<OperatorId>,
                );
                let row: Option<Row> = sqlx::query_as(
                    "SELECT c.tenant, r.id, r.operator_id, r.measured_at, o.id \
                     FROM webhook_day_checks c \
                     LEFT JOIN assessments a ON a.id = c.assessment_id \
                     LEFT JOIN recordings r ON r.id = a.recording_id \
                     LEFT JOIN operators o ON o.tenant = c.tenant AND o.external_id = r.operator_id \
                     WHERE c.assessment_id = $1",
                )
                .bind(assessment)
                .fetch_optional(&self.pool)
                .await?;
                Ok(row.map(|(tenant, recording_id, label, measured_at, operator)| DayCheckSubject {
                    tenant,
                    recording_id,
                    measured_at,
                    operator: operator.zip(label),
                }))
            }

            async fn finish_day_check(
                &self,
                assessment: &AssessmentId,
                notice: Option<&DayNotice>,
            ) -> Result<bool, StoreError> {
                let mut tx = self.begin_write().await?;
                let done = sqlx::query("DELETE FROM webhook_day_checks WHERE assessment_id = $1")
                    .bind(assessment)
                    .execute(&mut *tx)
                    .await?;
                if done.rows_affected() != 1 {
                    return Ok(false);
                }
                if let Some(n) = notice {
                    // Raised only: a day announced above the limit is not announced above the action
                    // value later, and each level once.
                    let raised = sqlx::query(
                        "INSERT INTO webhook_day_levels (tenant, operator_id, day, level) VALUES ($1, $2, $3, $4) \
                         ON CONFLICT (tenant, operator_id, day) DO UPDATE SET level = excluded.level \
                         WHERE webhook_day_levels.level < excluded.level",
                    )
                    .bind(&n.tenant)
                    .bind(&n.operator_id)
                    .bind(&n.day)
                    .bind(n.level)
                    .execute(&mut *tx)
                    .await?;
                    if raised.rows_affected() == 1 {
                        let subs = Self::subscriptions(&mut tx, &n.tenant).await?;
                        Self::insert_deliveries(
                            &mut tx,
                            &n.tenant,
                            &subs,
                            n.event,
                            &n.payload,
                            Some(&n.operator_id),
                        )
                        .await?;
                    }
                }
                tx.commit().await?;
                Ok(true)
            }
        }
    };
}

webhook_rows!(SqliteDb, Sqlite, "");
webhook_rows!(PgDb, Postgres, " FOR UPDATE SKIP LOCKED");
