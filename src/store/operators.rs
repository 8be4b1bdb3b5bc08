//! Operators: the people whose recordings make days and working lives (DESIGN.md "Operators, days, working
//! lives"). A recording's `operator_id` label is an operator's `external_id`, unique per tenant; an upload
//! naming an unknown one creates it ([`OperatorRows::ensure_operator`]).

use super::postgres::PgDb;
use super::recordings::RECORDING_CASCADE;
use super::sqlite::SqliteDb;
use super::{Store, StoreError, now};
use crate::ids::{AssessmentId, OperatorId, RecordingId};
use crate::timestamp::Timestamp;
use async_trait::async_trait;
use spinedose_core::Sex;
use spinedose_core::working_life::{DEFAULT_DAYS_PER_YEAR, DEFAULT_RETIREMENT_AGE_YEARS};

/// The longest `external_id`, characters.
pub const MAX_EXTERNAL_ID_CHARS: usize = 200;

/// An operator's `external_id`: 1 to 200 characters, none of them a control character (what telematics
/// systems send as the `operator_id` label).
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub struct ExternalId(String);

impl ExternalId {
    pub fn parse(s: &str) -> Result<Self, String> {
        let n = s.chars().count();
        if n == 0 || n > MAX_EXTERNAL_ID_CHARS {
            return Err(format!(
                "must be 1 to {MAX_EXTERNAL_ID_CHARS} characters, got {n}"
            ));
        }
        if s.chars().any(char::is_control) {
            return Err("must not contain control characters".into());
        }
        Ok(Self(s.to_owned()))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// What is known of an operator besides its ids; valid once built (the HTTP layer parses each field).
#[derive(Clone, Debug, PartialEq)]
pub struct OperatorProfile {
    pub display_name: Option<String>,
    pub sex: Option<Sex>,
    pub birth_year: Option<i32>,
    pub exposure_start_year: Option<i32>,
    pub body_mass_kg: Option<f64>,
    pub retirement_age: u32,
    pub days_per_year: u32,
}

impl Default for OperatorProfile {
    fn default() -> Self {
        Self {
            display_name: None,
            sex: None,
            birth_year: None,
            exposure_start_year: None,
            body_mass_kg: None,
            retirement_age: DEFAULT_RETIREMENT_AGE_YEARS,
            // 240: an integer, as the column is.
            days_per_year: DEFAULT_DAYS_PER_YEAR as u32,
        }
    }
}

impl OperatorProfile {
    /// The profile as an assessment reads it (the fields it can fill in a request).
    pub fn as_core(&self) -> spinedose_core::profile::Profile {
        spinedose_core::profile::Profile {
            sex: self.sex,
            body_mass_kg: self.body_mass_kg,
            birth_year: self.birth_year,
            exposure_start_year: self.exposure_start_year,
            retirement_age: self.retirement_age,
            days_per_year: self.days_per_year,
        }
    }
}

/// A stored operator.
#[derive(Clone, Debug, PartialEq)]
pub struct Operator {
    pub id: OperatorId,
    pub external_id: String,
    pub created_at: Timestamp,
    pub profile: OperatorProfile,
}

#[derive(sqlx::FromRow)]
struct Row {
    id: OperatorId,
    external_id: String,
    display_name: Option<String>,
    sex: Option<String>,
    birth_year: Option<i64>,
    exposure_start_year: Option<i64>,
    body_mass_kg: Option<f64>,
    retirement_age: i64,
    days_per_year: i64,
    created_at: Timestamp,
}

const COLUMNS: &str = "id, external_id, display_name, sex, birth_year, exposure_start_year, body_mass_kg, \
     retirement_age, days_per_year, created_at";

impl TryFrom<Row> for Operator {
    type Error = StoreError;
    fn try_from(r: Row) -> Result<Self, StoreError> {
        let corrupt = |what: &str| StoreError::Corrupt(format!("operator {}: {what}", r.id));
        let year = |v: Option<i64>, what: &str| {
            v.map(|y| i32::try_from(y).map_err(|_| corrupt(what)))
                .transpose()
        };
        let sex = r
            .sex
            .as_deref()
            .map(|s| s.parse::<Sex>().map_err(|_| corrupt("sex")))
            .transpose()?;
        let profile = OperatorProfile {
            display_name: r.display_name.clone(),
            sex,
            birth_year: year(r.birth_year, "birth_year")?,
            exposure_start_year: year(r.exposure_start_year, "exposure_start_year")?,
            body_mass_kg: r.body_mass_kg,
            retirement_age: u32::try_from(r.retirement_age)
                .map_err(|_| corrupt("retirement_age"))?,
            days_per_year: u32::try_from(r.days_per_year).map_err(|_| corrupt("days_per_year"))?,
        };
        Ok(Self {
            id: r.id,
            external_id: r.external_id,
            created_at: r.created_at,
            profile,
        })
    }
}

/// The outcome of a create.
#[derive(Debug)]
pub enum Created {
    New(Box<Operator>),
    /// The tenant has an operator with this `external_id` already.
    Exists,
}

/// The outcome of a delete.
#[derive(Debug, PartialEq, Eq)]
pub enum OperatorDeleted {
    /// Deleted, with the recordings deleted with it (a cascade).
    Yes(Vec<RecordingId>),
    NotFound,
    /// `n` recordings carry the operator's `external_id` and no cascade was asked.
    HasRecordings(i64),
}

/// A done *measured* assessment of one of an operator's recordings, newest assessment first per recording
/// (scenarios never count in a record).
#[derive(Clone, Debug)]
pub struct ActivityRow {
    pub recording_id: RecordingId,
    pub measured_at: Option<String>,
    pub assessment_id: AssessmentId,
    /// The report's JSON.
    pub report: String,
}

/// The operator queries, one implementation for both backends.
#[async_trait]
pub trait OperatorRows {
    async fn create_operator(
        &self,
        tenant: &str,
        external_id: &ExternalId,
        profile: &OperatorProfile,
    ) -> Result<Created, StoreError>;

    async fn operator(&self, tenant: &str, id: &OperatorId)
    -> Result<Option<Operator>, StoreError>;

    /// One page of a tenant's operators, newest first (ids before `before`), plus whether more follow;
    /// with `vehicle_id`, only operators with a recording carrying that machine label.
    async fn list_operators(
        &self,
        tenant: &str,
        before: Option<&OperatorId>,
        limit: u32,
        vehicle_id: Option<&str>,
    ) -> Result<(Vec<Operator>, bool), StoreError>;

    /// Every operator of the tenant (with `vehicle_id`, as in [`Self::list_operators`]), newest first: the
    /// risk ranking orders them all.
    async fn all_operators(
        &self,
        tenant: &str,
        vehicle_id: Option<&str>,
    ) -> Result<Vec<Operator>, StoreError>;

    /// Replaces the profile; `None` when the tenant has no such operator.
    async fn update_operator(
        &self,
        tenant: &str,
        id: &OperatorId,
        profile: &OperatorProfile,
    ) -> Result<Option<Operator>, StoreError>;

    /// Deletes the operator; with `cascade` also its recordings' assessments (jobs, results, series) and
    /// its recordings' rows, in one transaction. The blobs are the caller's ([`Store::delete_operator`]).
    async fn delete_operator_rows(
        &self,
        tenant: &str,
        id: &OperatorId,
        cascade: bool,
    ) -> Result<OperatorDeleted, StoreError>;

    /// Creates the operator `external_id` with the default profile unless the tenant has it.
    async fn ensure_operator(
        &self,
        tenant: &str,
        external_id: &ExternalId,
    ) -> Result<(), StoreError>;

    /// The tenant's operator whose `external_id` is this (a recording's `operator_id` label).
    async fn operator_by_external_id(
        &self,
        tenant: &str,
        external_id: &str,
    ) -> Result<Option<Operator>, StoreError>;

    /// The complete recordings labelled with `external_id` (id, created_at, file_name, measured_at), oldest
    /// first: the caller picks those whose `measured_at` names no day.
    async fn operator_recording_dates(
        &self,
        tenant: &str,
        external_id: &str,
    ) -> Result<Vec<RecordingDate>, StoreError>;

    /// Every done measured assessment of the recordings labelled with `external_id`, ordered by recording
    /// and then newest assessment first (the first row of each recording is its current assessment).
    async fn operator_activities(
        &self,
        tenant: &str,
        external_id: &str,
    ) -> Result<Vec<ActivityRow>, StoreError>;

    /// [`Self::operator_activities`] of every operator of the tenant at once, as (external_id, row).
    async fn tenant_activities(
        &self,
        tenant: &str,
    ) -> Result<Vec<(String, ActivityRow)>, StoreError>;
}

/// Operators with a recording labelled with machine `$n` (or all when it is NULL).
fn vehicle_filter(param: u8) -> String {
    format!(
        "(${param} IS NULL OR EXISTS (SELECT 1 FROM recordings r WHERE r.tenant = operators.tenant \
         AND r.operator_id = operators.external_id AND r.vehicle_id = ${param}))"
    )
}

const ACTIVITIES_SQL: &str = "SELECT rec.operator_id, rec.id, rec.measured_at, a.id, res.report \
     FROM recordings rec \
     JOIN assessments a ON a.recording_id = rec.id \
     JOIN jobs j ON j.assessment_id = a.id \
     JOIN assessment_results res ON res.assessment_id = a.id \
     WHERE rec.tenant = $1 AND j.status = 'done' AND a.kind = 'measured'";

type ActivityTuple = (String, RecordingId, Option<String>, AssessmentId, String);

fn activity_row(t: ActivityTuple) -> (String, ActivityRow) {
    let (operator, recording_id, measured_at, assessment_id, report) = t;
    (
        operator,
        ActivityRow {
            recording_id,
            measured_at,
            assessment_id,
            report,
        },
    )
}

/// When a recording of an operator was measured, as its label says.
#[derive(Clone, Debug, sqlx::FromRow)]
pub struct RecordingDate {
    pub id: RecordingId,
    pub created_at: Timestamp,
    pub file_name: Option<String>,
    pub measured_at: Option<String>,
}

macro_rules! operator_rows {
    ($backend:ty) => {
        #[async_trait]
        impl OperatorRows for $backend {
            async fn operator_by_external_id(
                &self,
                tenant: &str,
                external_id: &str,
            ) -> Result<Option<Operator>, StoreError> {
                let row: Option<Row> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {COLUMNS} FROM operators WHERE tenant = $1 AND external_id = $2"
                )))
                .bind(tenant)
                .bind(external_id)
                .fetch_optional(&self.pool)
                .await?;
                row.map(Operator::try_from).transpose()
            }

            async fn operator_recording_dates(
                &self,
                tenant: &str,
                external_id: &str,
            ) -> Result<Vec<RecordingDate>, StoreError> {
                Ok(sqlx::query_as(
                    "SELECT id, created_at, file_name, measured_at FROM recordings \
                     WHERE tenant = $1 AND operator_id = $2 AND status = 'complete' ORDER BY id",
                )
                .bind(tenant)
                .bind(external_id)
                .fetch_all(&self.pool)
                .await?)
            }

            async fn create_operator(
                &self,
                tenant: &str,
                external_id: &ExternalId,
                profile: &OperatorProfile,
            ) -> Result<Created, StoreError> {
                let operator = Operator {
                    id: OperatorId::new(),
                    external_id: external_id.as_str().to_owned(),
                    created_at: now(),
                    profile: profile.clone(),
                };
                let mut tx = self.begin_write().await?;
                let inserted = sqlx::query(
                    "INSERT INTO operators (id, tenant, external_id, display_name, sex, birth_year, \
                     exposure_start_year, body_mass_kg, retirement_age, days_per_year, created_at) \
                     VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11)",
                )
                .bind(&operator.id)
                .bind(tenant)
                .bind(&operator.external_id)
                .bind(&profile.display_name)
                .bind(profile.sex.map(|s| s.to_string()))
                .bind(profile.birth_year.map(i64::from))
                .bind(profile.exposure_start_year.map(i64::from))
                .bind(profile.body_mass_kg)
                .bind(i64::from(profile.retirement_age))
                .bind(i64::from(profile.days_per_year))
                .bind(operator.created_at)
                .execute(&mut *tx)
                .await;
                match inserted {
                    Ok(_) => {}
                    Err(sqlx::Error::Database(e)) if e.is_unique_violation() => {
                        return Ok(Created::Exists);
                    }
                    Err(e) => return Err(e.into()),
                }
                tx.commit().await?;
                Ok(Created::New(Box::new(operator)))
            }

            async fn operator(
                &self,
                tenant: &str,
                id: &OperatorId,
            ) -> Result<Option<Operator>, StoreError> {
                let row: Option<Row> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {COLUMNS} FROM operators WHERE tenant = $1 AND id = $2"
                )))
                .bind(tenant)
                .bind(id)
                .fetch_optional(&self.pool)
                .await?;
                row.map(Operator::try_from).transpose()
            }

            async fn list_operators(
                &self,
                tenant: &str,
                before: Option<&OperatorId>,
                limit: u32,
                vehicle_id: Option<&str>,
            ) -> Result<(Vec<Operator>, bool), StoreError> {
                let limit = limit.clamp(1, 500);
                let rows: Vec<Row> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {COLUMNS} FROM operators WHERE tenant = $1 AND ($2 IS NULL OR id < $2) \
                     AND {} ORDER BY id DESC LIMIT $3",
                    vehicle_filter(4)
                )))
                .bind(tenant)
                .bind(before)
                .bind(i64::from(limit) + 1)
                .bind(vehicle_id)
                .fetch_all(&self.pool)
                .await?;
                let more = rows.len() > limit as usize;
                let items = rows
                    .into_iter()
                    .take(limit as usize)
                    .map(Operator::try_from)
                    .collect::<Result<_, _>>()?;
                Ok((items, more))
            }

            async fn all_operators(
                &self,
                tenant: &str,
                vehicle_id: Option<&str>,
            ) -> Result<Vec<Operator>, StoreError> {
                let rows: Vec<Row> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {COLUMNS} FROM operators WHERE tenant = $1 AND {} ORDER BY id DESC",
                    vehicle_filter(2)
                )))
                .bind(tenant)
                .bind(vehicle_id)
                .fetch_all(&self.pool)
                .await?;
                rows.into_iter().map(Operator::try_from).collect()
            }

            async fn update_operator(
                &self,
                tenant: &str,
                id: &OperatorId,
                profile: &OperatorProfile,
            ) -> Result<Option<Operator>, StoreError> {
                let mut tx = self.begin_write().await?;
                let done = sqlx::query(
                    "UPDATE operators SET display_name = $3, sex = $4, birth_year = $5, \
                     exposure_start_year = $6, body_mass_kg = $7, retirement_age = $8, days_per_year = $9 \
                     WHERE tenant = $1 AND id = $2",
                )
                .bind(tenant)
                .bind(id)
                .bind(&profile.display_name)
                .bind(profile.sex.map(|s| s.to_string()))
                .bind(profile.birth_year.map(i64::from))
                .bind(profile.exposure_start_year.map(i64::from))
                .bind(profile.body_mass_kg)
                .bind(i64::from(profile.retirement_age))
                .bind(i64::from(profile.days_per_year))
                .execute(&mut *tx)
                .await?;
                if done.rows_affected() == 0 {
                    return Ok(None);
                }
                tx.commit().await?;
                self.operator(tenant, id).await
            }

            async fn delete_operator_rows(
                &self,
                tenant: &str,
                id: &OperatorId,
                cascade: bool,
            ) -> Result<OperatorDeleted, StoreError> {
                let mut tx = self.begin_write().await?;
                let external_id: Option<String> = sqlx::query_scalar(
                    "SELECT external_id FROM operators WHERE tenant = $1 AND id = $2",
                )
                .bind(tenant)
                .bind(id)
                .fetch_optional(&mut *tx)
                .await?;
                let Some(external_id) = external_id else {
                    return Ok(OperatorDeleted::NotFound);
                };
                let recordings: Vec<RecordingId> = sqlx::query_scalar(
                    "SELECT id FROM recordings WHERE tenant = $1 AND operator_id = $2 ORDER BY id",
                )
                .bind(tenant)
                .bind(&external_id)
                .fetch_all(&mut *tx)
                .await?;
                if !recordings.is_empty() && !cascade {
                    // At most a few million rows: fits i64.
                    return Ok(OperatorDeleted::HasRecordings(recordings.len() as i64));
                }
                for rec in &recordings {
                    for sql in RECORDING_CASCADE {
                        sqlx::query(sql).bind(rec).execute(&mut *tx).await?;
                    }
                }
                for sql in super::webhooks::OPERATOR_CASCADE {
                    sqlx::query(sql).bind(tenant).bind(id).execute(&mut *tx).await?;
                }
                sqlx::query("DELETE FROM operators WHERE tenant = $1 AND id = $2")
                    .bind(tenant)
                    .bind(id)
                    .execute(&mut *tx)
                    .await?;
                tx.commit().await?;
                Ok(OperatorDeleted::Yes(recordings))
            }

            async fn ensure_operator(
                &self,
                tenant: &str,
                external_id: &ExternalId,
            ) -> Result<(), StoreError> {
                let d = OperatorProfile::default();
                let mut tx = self.begin_write().await?;
                sqlx::query(
                    "INSERT INTO operators (id, tenant, external_id, retirement_age, days_per_year, created_at) \
                     VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (tenant, external_id) DO NOTHING",
                )
                .bind(OperatorId::new())
                .bind(tenant)
                .bind(external_id.as_str())
                .bind(i64::from(d.retirement_age))
                .bind(i64::from(d.days_per_year))
                .bind(now())
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(())
            }

            async fn operator_activities(
                &self,
                tenant: &str,
                external_id: &str,
            ) -> Result<Vec<ActivityRow>, StoreError> {
                let rows: Vec<ActivityTuple> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "{ACTIVITIES_SQL} AND rec.operator_id = $2 ORDER BY rec.id, a.id DESC"
                )))
                .bind(tenant)
                .bind(external_id)
                .fetch_all(&self.pool)
                .await?;
                Ok(rows.into_iter().map(|t| activity_row(t).1).collect())
            }

            async fn tenant_activities(
                &self,
                tenant: &str,
            ) -> Result<Vec<(String, ActivityRow)>, StoreError> {
                let rows: Vec<ActivityTuple> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "{ACTIVITIES_SQL} AND rec.operator_id IS NOT NULL \
                     ORDER BY rec.operator_id, rec.id, a.id DESC"
                )))
                .bind(tenant)
                .fetch_all(&self.pool)
                .await?;
                Ok(rows.into_iter().map(activity_row).collect())
            }
        }
    };
}

operator_rows!(SqliteDb);
operator_rows!(PgDb);

impl Store {
    /// Deletes the operator (and with `cascade` its recordings), then the recordings' samples (a blob left
    /// by a failed delete is swept later).
    pub async fn delete_operator(
        &self,
        tenant: &str,
        id: &OperatorId,
        cascade: bool,
    ) -> Result<OperatorDeleted, StoreError> {
        let deleted = self.delete_operator_rows(tenant, id, cascade).await?;
        if let OperatorDeleted::Yes(recordings) = &deleted {
            // Its recordings' assessments are gone: this node answers none of them from memory.
            self.forget_done_views();
            for rec in recordings {
                if let Err(e) = self.blobs().delete_recording(rec).await {
                    tracing::warn!(recording = %rec, error = %e, "deleting samples failed; the sweeper retries");
                }
            }
        }
        Ok(deleted)
    }
}
