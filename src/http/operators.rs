//! Operators as a resource (`/api/v1/operators`), an operator's days and working life (DESIGN.md
//! "Operators, days, working lives"). Bodies parse into an [`OperatorProfile`], whose fields are valid
//! once it exists; a day is computed from the stored reports on every request, so it is never stale.

use super::auth::Tenant;
use super::csv::{cell, wants_csv};
use super::error::{ApiError, Missing, Problem, ResultExt};
use super::json_body::ApiJson;
use super::{ApiContext, Page};
use crate::ids::{AssessmentId, OperatorId, RecordingId};
use crate::store::StoreError;
use crate::store::operators::{
    ActivityRow, Created, ExternalId, Operator, OperatorDeleted, OperatorProfile,
};
use crate::timestamp::Timestamp;
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use chrono::{DateTime, Datelike, NaiveDate, Utc};
use serde::{Deserialize, Deserializer, Serialize};
use spinedose_core::iso2631_1::Eu2002_44;
use spinedose_core::operator_day::{
    DayActivity, LumbarFigures, OperatorDayError, WholeBodyFigures, combine_day,
};
use spinedose_core::report::Report;
use spinedose_core::working_life::{
    RecordedDay, RecordedDays, WorkingLife, WorkingLifeError, WorkingLifePlan, working_life,
};
use spinedose_core::{Axis, Sex, Xyz};
use std::collections::{BTreeMap, HashSet};
use utoipa::{IntoParams, ToSchema};

/// An operator as the API shows it.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct OperatorView {
    pub id: OperatorId,
    /// The `operator_id` label of this operator's recordings.
    pub external_id: String,
    pub display_name: Option<String>,
    pub sex: Option<Sex>,
    pub birth_year: Option<i32>,
    pub exposure_start_year: Option<i32>,
    pub body_mass_kg: Option<f64>,
    pub retirement_age: u32,
    pub days_per_year: u32,
    pub created_at: Timestamp,
}

impl From<Operator> for OperatorView {
    fn from(o: Operator) -> Self {
        let p = o.profile;
        Self {
            id: o.id,
            external_id: o.external_id,
            display_name: p.display_name,
            sex: p.sex,
            birth_year: p.birth_year,
            exposure_start_year: p.exposure_start_year,
            body_mass_kg: p.body_mass_kg,
            retirement_age: p.retirement_age,
            days_per_year: p.days_per_year,
            created_at: o.created_at,
        }
    }
}

/// A new operator: `external_id` and, all optional, its profile.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewOperator {
    /// 1 to 200 characters without control characters; unique per tenant.
    pub external_id: String,
    pub display_name: Option<String>,
    /// `male` or `female`.
    pub sex: Option<String>,
    /// 1900 to the current year.
    pub birth_year: Option<i64>,
    /// 1900 to the current year, not before `birth_year`.
    pub exposure_start_year: Option<i64>,
    /// 30 to 250 kg.
    pub body_mass_kg: Option<f64>,
    /// 1 to 98 years (default 65).
    pub retirement_age: Option<i64>,
    /// 1 to 366 (default 240).
    pub days_per_year: Option<i64>,
}

/// A JSON merge patch of an operator's profile: an absent field is unchanged, `null` clears it (back to
/// the default for `retirement_age` and `days_per_year`). `external_id` does not change.
#[derive(Clone, Debug, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct OperatorPatch {
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<String>)]
    pub display_name: Option<Option<String>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<String>)]
    pub sex: Option<Option<String>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i64>)]
    pub birth_year: Option<Option<i64>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i64>)]
    pub exposure_start_year: Option<Option<i64>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<f64>)]
    pub body_mass_kg: Option<Option<f64>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i64>)]
    pub retirement_age: Option<Option<i64>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i64>)]
    pub days_per_year: Option<Option<i64>>,
}

/// A field that is present (`Some`, possibly `Some(None)` for `null`); absent fields take the default `None`.
fn present<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Option<T>>, D::Error> {
    Option::<T>::deserialize(d).map(Some)
}

fn invalid_field(field: &str, detail: String) -> ApiError {
    ApiError::InvalidBody {
        field: Some(field.to_owned()),
        detail: format!("{field}: {detail}"),
    }
}

fn current_year() -> i64 {
    i64::from(Utc::now().year())
}

fn parse_year(field: &str, v: Option<i64>) -> Result<Option<i32>, ApiError> {
    let now = current_year();
    match v {
        None => Ok(None),
        Some(y) if (1900..=now).contains(&y) => Ok(i32::try_from(y).ok()),
        Some(y) => Err(invalid_field(
            field,
            format!("must be a year from 1900 to {now}, got {y}"),
        )),
    }
}

fn parse_int(field: &str, v: i64, lo: u32, hi: u32) -> Result<u32, ApiError> {
    u32::try_from(v)
        .ok()
        .filter(|n| (lo..=hi).contains(n))
        .ok_or_else(|| invalid_field(field, format!("must be {lo} to {hi}, got {v}")))
}

/// The raw fields of a create or of a patched profile.
struct RawProfile {
    display_name: Option<String>,
    sex: Option<String>,
    birth_year: Option<i64>,
    exposure_start_year: Option<i64>,
    body_mass_kg: Option<f64>,
    retirement_age: Option<i64>,
    days_per_year: Option<i64>,
}

impl RawProfile {
    fn parse(self) -> Result<OperatorProfile, ApiError> {
        let d = OperatorProfile::default();
        let sex = self
            .sex
            .as_deref()
            .map(|s| match s {
                "male" => Ok(Sex::Male),
                "female" => Ok(Sex::Female),
                other => Err(invalid_field(
                    "sex",
                    format!("must be male or female, got {other:?}"),
                )),
            })
            .transpose()?;
        let birth_year = parse_year("birth_year", self.birth_year)?;
        let exposure_start_year = parse_year("exposure_start_year", self.exposure_start_year)?;
        if let (Some(b), Some(s)) = (birth_year, exposure_start_year)
            && s < b
        {
            return Err(invalid_field(
                "exposure_start_year",
                format!("{s} is before the birth year {b}"),
            ));
        }
        let body_mass_kg = match self.body_mass_kg {
            None => None,
            Some(m) if m.is_finite() && (30.0..=250.0).contains(&m) => Some(m),
            Some(m) => {
                return Err(invalid_field(
                    "body_mass_kg",
                    format!("must be 30 to 250 kg, got {m}"),
                ));
            }
        };
        let display_name = match self.display_name {
            Some(n) if n.chars().count() > 200 || n.chars().any(char::is_control) => {
                return Err(invalid_field(
                    "display_name",
                    "must be at most 200 characters without control characters".into(),
                ));
            }
            other => other,
        };
        Ok(OperatorProfile {
            display_name,
            sex,
            birth_year,
            exposure_start_year,
            body_mass_kg,
            retirement_age: self
                .retirement_age
                .map(|v| parse_int("retirement_age", v, 1, 98))
                .transpose()?
                .unwrap_or(d.retirement_age),
            days_per_year: self
                .days_per_year
                .map(|v| parse_int("days_per_year", v, 1, 366))
                .transpose()?
                .unwrap_or(d.days_per_year),
        })
    }
}

impl NewOperator {
    fn parse(self) -> Result<(ExternalId, OperatorProfile), ApiError> {
        let external_id =
            ExternalId::parse(&self.external_id).map_err(|e| invalid_field("external_id", e))?;
        let profile = RawProfile {
            display_name: self.display_name,
            sex: self.sex,
            birth_year: self.birth_year,
            exposure_start_year: self.exposure_start_year,
            body_mass_kg: self.body_mass_kg,
            retirement_age: self.retirement_age,
            days_per_year: self.days_per_year,
        }
        .parse()?;
        Ok((external_id, profile))
    }
}

impl OperatorPatch {
    /// The patched profile, parsed whole.
    fn apply(self, p: OperatorProfile) -> Result<OperatorProfile, ApiError> {
        RawProfile {
            display_name: self.display_name.unwrap_or(p.display_name),
            sex: self.sex.unwrap_or(p.sex.map(|s| s.to_string())),
            birth_year: self.birth_year.unwrap_or(p.birth_year.map(i64::from)),
            exposure_start_year: self
                .exposure_start_year
                .unwrap_or(p.exposure_start_year.map(i64::from)),
            body_mass_kg: self.body_mass_kg.unwrap_or(p.body_mass_kg),
            retirement_age: self
                .retirement_age
                .unwrap_or(Some(i64::from(p.retirement_age))),
            days_per_year: self
                .days_per_year
                .unwrap_or(Some(i64::from(p.days_per_year))),
        }
        .parse()
    }
}

/// A path id that is not a UUID names no operator.
fn operator_id(id: &str) -> Result<OperatorId, ApiError> {
    id.parse()
        .map_err(|_| ApiError::NotFound(Missing::Operator))
}

async fn load(ctx: &ApiContext, tenant: &str, id: &str) -> Result<Operator, ApiError> {
    ctx.store
        .operator(tenant, &operator_id(id)?)
        .await
        .or_not_found(Missing::Operator)
}

/// Create an operator.
#[utoipa::path(
    post, path = "/api/v1/operators", tag = "operators", operation_id = "create_operator",
    request_body = NewOperator,
    responses(
        (status = 201, description = "Created", body = OperatorView,
         headers(("Location" = String, description = "Path of the operator"))),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The tenant has an operator with this external_id", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field is out of range (`field` names it)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn create(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    ApiJson(body): ApiJson<NewOperator>,
) -> Result<Response, ApiError> {
    let (external_id, profile) = body.parse()?;
    match ctx
        .store
        .create_operator(&tenant, &external_id, &profile)
        .await?
    {
        Created::New(operator) => {
            let location = format!("/api/v1/operators/{}", operator.id);
            let mut response =
                (StatusCode::CREATED, Json(OperatorView::from(*operator))).into_response();
            if let Ok(v) = HeaderValue::from_str(&location) {
                response.headers_mut().insert(header::LOCATION, v);
            }
            Ok(response)
        }
        Created::Exists => Err(ApiError::OperatorExists {
            external_id: external_id.as_str().to_owned(),
        }),
    }
}

/// Cursor of the operator list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListOperatorsQuery {
    /// The previous page's `next_cursor`.
    pub cursor: Option<OperatorId>,
    /// Page size, 1..=500 (default 50).
    #[param(minimum = 1, maximum = 500)]
    pub limit: Option<u32>,
}

/// List operators, newest first.
#[utoipa::path(
    get, path = "/api/v1/operators", tag = "operators", operation_id = "list_operators",
    params(ListOperatorsQuery),
    responses(
        (status = 200, description = "One page of operators", body = Page<OperatorView>),
        (status = 400, description = "A query parameter does not parse", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn list(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Query(q): Query<ListOperatorsQuery>,
) -> Result<Json<Page<OperatorView>>, ApiError> {
    let (rows, more) = ctx
        .store
        .list_operators(&tenant, q.cursor.as_ref(), q.limit.unwrap_or(50))
        .await?;
    let items: Vec<OperatorView> = rows.into_iter().map(OperatorView::from).collect();
    let next_cursor = if more {
        items.last().map(|o| o.id.to_string())
    } else {
        None
    };
    Ok(Json(Page { items, next_cursor }))
}

/// Get an operator.
#[utoipa::path(
    get, path = "/api/v1/operators/{id}", tag = "operators", operation_id = "get_operator",
    params(("id" = String, Path, description = "Operator id")),
    responses(
        (status = 200, description = "The operator", body = OperatorView),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator for this tenant", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn get(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<Json<OperatorView>, ApiError> {
    Ok(Json(load(&ctx, &tenant, &id).await?.into()))
}

/// Change an operator's profile (JSON merge patch; `external_id` does not change).
#[utoipa::path(
    patch, path = "/api/v1/operators/{id}", tag = "operators", operation_id = "patch_operator",
    params(("id" = String, Path, description = "Operator id")),
    request_body = OperatorPatch,
    responses(
        (status = 200, description = "The patched operator", body = OperatorView),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field is out of range (`field` names it)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn patch(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<OperatorPatch>,
) -> Result<Json<OperatorView>, ApiError> {
    let current = load(&ctx, &tenant, &id).await?;
    let profile = body.apply(current.profile)?;
    let updated = ctx
        .store
        .update_operator(&tenant, &current.id, &profile)
        .await
        .or_not_found(Missing::Operator)?;
    Ok(Json(updated.into()))
}

/// Whether a delete takes the operator's recordings with it.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DeleteOperatorQuery {
    /// Also delete the recordings labelled with the operator's `external_id` and their assessments.
    #[serde(default)]
    pub cascade: bool,
}

/// Delete an operator. Refused with 409 while recordings carry its `external_id`, unless `cascade=true`.
#[utoipa::path(
    delete, path = "/api/v1/operators/{id}", tag = "operators", operation_id = "delete_operator",
    params(("id" = String, Path, description = "Operator id"), DeleteOperatorQuery),
    responses(
        (status = 204, description = "Deleted"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "Recordings carry the operator's external_id", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn delete(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    Query(q): Query<DeleteOperatorQuery>,
) -> Result<StatusCode, ApiError> {
    match ctx
        .store
        .delete_operator(&tenant, &operator_id(&id)?, q.cascade)
        .await?
    {
        OperatorDeleted::Yes(_) => Ok(StatusCode::NO_CONTENT),
        OperatorDeleted::NotFound => Err(ApiError::NotFound(Missing::Operator)),
        OperatorDeleted::HasRecordings(n) => Err(ApiError::OperatorHasRecordings { n }),
    }
}

/// One activity of a day: a recording's latest done assessment.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct ActivityView {
    pub assessment_id: AssessmentId,
    pub recording_id: RecordingId,
    /// The activity's label (not yet recorded: always null).
    pub activity: Option<String>,
    /// t_d: the assessment's `exposure.daily_exposure_h`.
    pub duration_h: f64,
    /// The assessment's own A(8) (highest axis), m/s².
    pub a8_ms2: Option<f64>,
    /// The assessment's own daily VDV (highest axis), m/s^1.75.
    pub vdv_ms175: Option<f64>,
    /// The assessment's own S_ed, MPa.
    pub s_ed_mpa: Option<f64>,
}

/// An operator's day (UTC date of its recordings' `measured_at`), combined per DESIGN.md.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct DayView {
    /// YYYY-MM-DD.
    pub date: String,
    /// Σ t_d, h.
    pub duration_h: f64,
    pub activities: Vec<ActivityView>,
    /// A_j(8) = √(Σ_i A_j,i(8)²) per axis, m/s² (null when an activity has no ISO 2631-1 section).
    pub a8_axes_ms2: Option<Xyz<f64>>,
    /// The day's A(8): the highest axis.
    pub a8_ms2: Option<f64>,
    pub a8_axis: Option<Axis>,
    /// VDV_j = (Σ_i VDV_j,i⁴)^¼ per axis, m/s^1.75.
    pub vdv_axes_ms175: Option<Xyz<f64>>,
    pub vdv_ms175: Option<f64>,
    pub vdv_axis: Option<Axis>,
    /// HSE points summed per axis, the highest axis.
    pub hse_points: Option<f64>,
    /// D_kd = [Σ_i D_k,i⁶ t_d,i / t_m,i]^(1/6) per axis, m/s² (null when an activity has no ISO 2631-5
    /// section).
    pub daily_dose_ms2: Option<Xyz<f64>>,
    /// ISO 2631-5:2004 S_ed from the day's D_kd, MPa.
    pub s_ed_mpa: Option<f64>,
    /// Directive 2002/44/EC classes of the day's A(8) and VDV.
    pub eu_2002_44: Option<Eu2002_44>,
}

fn parse_date(field: &str, v: Option<&str>) -> Result<Option<NaiveDate>, ApiError> {
    v.map(|s| {
        NaiveDate::parse_from_str(s, "%Y-%m-%d").map_err(|e| ApiError::InvalidQuery {
            field: field.to_owned(),
            detail: format!("{field}: {s:?} is not a YYYY-MM-DD date: {e}"),
        })
    })
    .transpose()
}

/// The UTC date of an RFC 3339 `measured_at`; other text names no day.
fn day_of(measured_at: Option<&str>) -> Option<NaiveDate> {
    measured_at
        .and_then(|s| DateTime::parse_from_rfc3339(s).ok())
        .map(|t| t.with_timezone(&Utc).date_naive())
}

fn day_figures_error(assessment: &AssessmentId, e: OperatorDayError) -> ApiError {
    ApiError::InvalidDayFigures {
        detail: format!("assessment {assessment}: {e}"),
    }
}

/// One activity from a stored report: the view and the core's parsed figures.
fn activity(row: &ActivityRow) -> Result<(ActivityView, DayActivity), ApiError> {
    let report: Report = serde_json::from_str(&row.report).map_err(|e| {
        ApiError::Store(StoreError::Corrupt(format!(
            "assessment {}: report: {e}",
            row.assessment_id
        )))
    })?;
    let whole_body = report
        .iso2631_1
        .as_ref()
        .map(|r| {
            WholeBodyFigures::new(
                Xyz::new(r.axes.x.a8_ms2, r.axes.y.a8_ms2, r.axes.z.a8_ms2),
                Xyz::new(
                    r.axes.x.vdv_daily_ms175,
                    r.axes.y.vdv_daily_ms175,
                    r.axes.z.vdv_daily_ms175,
                ),
            )
        })
        .transpose()
        .map_err(|e| day_figures_error(&row.assessment_id, e))?;
    let lumbar = report
        .iso2631_5
        .as_ref()
        .map(|r| {
            LumbarFigures::new(
                Xyz::new(r.axes.x.dose_ms2, r.axes.y.dose_ms2, r.axes.z.dose_ms2),
                r.measured_s,
            )
        })
        .transpose()
        .map_err(|e| day_figures_error(&row.assessment_id, e))?;
    let duration_h = report.exposure.daily_exposure_h;
    let day_activity = DayActivity::new(duration_h, whole_body, lumbar)
        .map_err(|e| day_figures_error(&row.assessment_id, e))?;
    let view = ActivityView {
        assessment_id: row.assessment_id.clone(),
        recording_id: row.recording_id.clone(),
        activity: None,
        duration_h,
        a8_ms2: report.iso2631_1.as_ref().map(|r| r.a8_ms2),
        vdv_ms175: report.iso2631_1.as_ref().map(|r| r.vdv_daily_ms175),
        s_ed_mpa: report.iso2631_5.as_ref().map(|r| r.s_ed_mpa),
    };
    Ok((view, day_activity))
}

/// The operator's days within `[from, to]` (either open), oldest first.
async fn days_of(
    ctx: &ApiContext,
    tenant: &str,
    operator: &Operator,
    from: Option<NaiveDate>,
    to: Option<NaiveDate>,
) -> Result<Vec<(NaiveDate, DayView)>, ApiError> {
    let rows = ctx
        .store
        .operator_activities(tenant, &operator.external_id)
        .await?;
    let mut seen = HashSet::new();
    let mut by_day: BTreeMap<NaiveDate, Vec<(ActivityView, DayActivity)>> = BTreeMap::new();
    for row in &rows {
        // Rows come newest assessment first per recording: the first is the latest done one.
        if !seen.insert(row.recording_id.clone()) {
            continue;
        }
        let Some(date) = day_of(row.measured_at.as_deref()) else {
            continue;
        };
        if from.is_some_and(|f| date < f) || to.is_some_and(|t| date > t) {
            continue;
        }
        by_day.entry(date).or_default().push(activity(row)?);
    }
    let mut days = Vec::with_capacity(by_day.len());
    for (date, activities) in by_day {
        let figures: Vec<DayActivity> = activities.iter().map(|(_, a)| *a).collect();
        let day = combine_day(&figures).map_err(|e| match e {
            OperatorDayError::DurationsExceedDay { .. } => ApiError::DayExceeds24h {
                date: date.to_string(),
                detail: e.to_string(),
            },
            other => ApiError::InvalidDayFigures {
                detail: format!("day {date}: {other}"),
            },
        })?;
        let wb = day.iso2631_1;
        let lumbar = day.iso2631_5;
        days.push((
            date,
            DayView {
                date: date.to_string(),
                duration_h: day.duration_h,
                activities: activities.into_iter().map(|(v, _)| v).collect(),
                a8_axes_ms2: wb.map(|w| w.a8_axes_ms2),
                a8_ms2: wb.map(|w| w.a8_ms2),
                a8_axis: wb.map(|w| w.a8_axis),
                vdv_axes_ms175: wb.map(|w| w.vdv_axes_ms175),
                vdv_ms175: wb.map(|w| w.vdv_ms175),
                vdv_axis: wb.map(|w| w.vdv_axis),
                hse_points: wb.map(|w| w.hse_points),
                daily_dose_ms2: lumbar.map(|l| l.daily_dose_ms2),
                s_ed_mpa: lumbar.map(|l| l.s_ed_mpa),
                eu_2002_44: wb.map(|w| w.eu_2002_44),
            },
        ));
    }
    Ok(days)
}

/// Date range of the day list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DaysQuery {
    /// First day, YYYY-MM-DD (inclusive; open when absent).
    pub from: Option<String>,
    /// Last day, YYYY-MM-DD (inclusive; open when absent).
    pub to: Option<String>,
}

fn days_csv(days: &[(NaiveDate, DayView)]) -> String {
    let mut out = String::from(
        "date,activities,duration_h,a8_ms2,a8_axis,vdv_ms175,vdv_axis,hse_points,s_ed_mpa,eu_a8,eu_vdv\n",
    );
    for (_, d) in days {
        let eu = d.eu_2002_44.as_ref();
        let row = [
            d.date.clone(),
            d.activities.len().to_string(),
            d.duration_h.to_string(),
            cell(&d.a8_ms2),
            cell(&d.a8_axis),
            cell(&d.vdv_ms175),
            cell(&d.vdv_axis),
            cell(&d.hse_points),
            cell(&d.s_ed_mpa),
            cell(&eu.map(|e| e.a8)),
            cell(&eu.map(|e| e.vdv)),
        ];
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// An operator's days: each day combines the latest done assessment of each of that day's recordings.
///
/// With `Accept: text/csv`, the same rows as CSV (one per day).
#[utoipa::path(
    get, path = "/api/v1/operators/{id}/days", tag = "operators", operation_id = "operator_days",
    params(("id" = String, Path, description = "Operator id"), DaysQuery),
    responses(
        (status = 200, description = "The days, oldest first", content(
            (Vec<DayView> = "application/json"), (String = "text/csv"),
        )),
        (status = 400, description = "A date does not parse", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A day's activities add up to more than 24 h (`detail` names the date)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn days(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    Query(q): Query<DaysQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let from = parse_date("from", q.from.as_deref())?;
    let to = parse_date("to", q.to.as_deref())?;
    let operator = load(&ctx, &tenant, &id).await?;
    let days = days_of(&ctx, &tenant, &operator, from, to).await?;
    if wants_csv(&headers) {
        return Ok((
            [(header::CONTENT_TYPE, "text/csv; charset=utf-8")],
            days_csv(&days),
        )
            .into_response());
    }
    let items: Vec<DayView> = days.into_iter().map(|(_, d)| d).collect();
    Ok(Json(items).into_response())
}

fn working_life_error(e: WorkingLifeError) -> ApiError {
    match e {
        WorkingLifeError::InvalidOperator { field, message } => ApiError::InvalidOperator {
            field: field.to_owned(),
            detail: format!("{field}: {message}"),
        },
        other => ApiError::InvalidDayFigures {
            detail: other.to_string(),
        },
    }
}

/// An operator's working life: ISO 2631-5:2004 R year by year from the recorded days' S_ed, as of today
/// (UTC).
#[utoipa::path(
    get, path = "/api/v1/operators/{id}/working-life", tag = "operators", operation_id = "operator_working_life",
    params(("id" = String, Path, description = "Operator id")),
    responses(
        (status = 200, description = "R to date and at retirement, year by year", body = WorkingLife),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "The operator lacks `birth_year`, or no day has an S_ed", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn get_working_life(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<Json<WorkingLife>, ApiError> {
    let operator = load(&ctx, &tenant, &id).await?;
    let p = &operator.profile;
    let Some(birth_year) = p.birth_year else {
        return Err(ApiError::InvalidOperator {
            field: "birth_year".into(),
            detail:
                "birth_year: the operator has none; a working life needs it (PATCH the operator)"
                    .into(),
        });
    };
    let plan = WorkingLifePlan::new(
        birth_year,
        p.exposure_start_year,
        Some(p.retirement_age),
        Some(f64::from(p.days_per_year)),
    )
    .map_err(working_life_error)?;
    let today = Utc::now().date_naive();
    let days = days_of(&ctx, &tenant, &operator, None, Some(today)).await?;
    let recorded = days
        .iter()
        .filter_map(|(date, d)| d.s_ed_mpa.map(|s| RecordedDay::new(*date, s)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(working_life_error)?;
    let recorded = RecordedDays::new(recorded).map_err(working_life_error)?;
    Ok(Json(
        working_life(&plan, &recorded, today).map_err(working_life_error)?,
    ))
}
