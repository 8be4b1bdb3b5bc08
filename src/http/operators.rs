//! Operators as a resource (`/api/v1/operators`), an operator's days and working life (DESIGN.md
//! "Operators, days, working lives"). Bodies parse into an [`OperatorProfile`], whose fields are valid
//! once it exists; a day is computed from the stored reports on every request, so it is never stale.

use super::auth::Tenant;
use super::csv_body::{cell, csv_response, wants_csv};
use super::error::{ApiError, Missing, Problem, ResultExt};
use super::json_body::ApiJson;
use super::query::{ApiQuery, page_limit};
use super::{ApiContext, Page};
use crate::days::{Day, DayView, DaysError, days_from_rows, operator_days, working_life_of};
use crate::fleet::{FleetFigures, Last30Days, by_risk, fleet_figures};
use crate::ids::OperatorId;
use crate::record::{
    ProfileMismatch, UndatedRecording, profile_mismatches, undated, undated_warning,
};
use crate::store::operators::{
    ActivityRow, Created, ExternalId, Operator, OperatorDeleted, OperatorProfile,
};
use crate::timestamp::Timestamp;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use chrono::{Datelike, NaiveDate, Utc};
use serde::{Deserialize, Deserializer, Serialize};
use spinedose_core::Sex;
use spinedose_core::Warning;
use spinedose_core::iso2631_5::risk::Risk;
use spinedose_core::working_life::WorkingLife;
use std::collections::HashMap;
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
    /// The recorded days of the last 30 (today included, UTC); null when `figures_problem` says why.
    pub last_30_days: Option<Last30Days>,
    /// ISO 2631-5:2004 R through the retirement year (null without `birth_year` or a day with S_ed).
    pub r_at_retirement: Option<f64>,
    /// The 2004 class of `r_at_retirement`: low (< 0.8), moderate, high (> 1.2).
    pub r_risk: Option<Risk>,
    /// Why the figures are missing when a stored day cannot be combined (e.g. more than 24 h).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub figures_problem: Option<String>,
    /// Recordings whose `measured_at` names no day: they count in no day until dated
    /// (`PATCH /api/v1/recordings/{id}`).
    pub undated_recordings: Vec<UndatedRecording>,
    /// Current assessments whose subject the profile no longer gives (the profile changed since):
    /// re-assessing the recording (`POST /api/v1/assessments {recording_id}`) makes them follow it.
    pub profile_mismatches: Vec<ProfileMismatch>,
    /// `undated_recordings` while there are any, saying how to date them.
    pub warnings: Vec<Warning>,
}

/// What the view shows beside the profile and figures.
struct RecordNotes {
    undated: Vec<UndatedRecording>,
    mismatches: Vec<ProfileMismatch>,
}

impl OperatorView {
    fn new(o: Operator, figures: Result<FleetFigures, String>, notes: RecordNotes) -> Self {
        let p = o.profile;
        let (figures, figures_problem) = match figures {
            Ok(f) => (Some(f), None),
            Err(problem) => (None, Some(problem)),
        };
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
            r_at_retirement: figures.as_ref().and_then(|f| f.r_at_retirement),
            r_risk: figures.as_ref().and_then(|f| f.r_risk),
            last_30_days: figures.map(|f| f.last_30_days),
            figures_problem,
            warnings: undated_warning(&notes.undated).into_iter().collect(),
            undated_recordings: notes.undated,
            profile_mismatches: notes.mismatches,
        }
    }
}

/// The fleet figures from one operator's activity rows as of `today`; a day that cannot be combined is the
/// operator's problem, not the list's.
fn figures_of(
    operator: &Operator,
    rows: &[ActivityRow],
    today: NaiveDate,
) -> Result<Result<FleetFigures, String>, ApiError> {
    match days_from_rows(rows, None, Some(today)) {
        Ok(days) => Ok(Ok(fleet_figures(operator, &days, today))),
        Err(DaysError::Store(e)) => Err(e.into()),
        Err(other) => Ok(Err(other.to_string())),
    }
}

/// The operator as the API shows it, with its fleet figures as of today.
async fn view(
    ctx: &ApiContext,
    tenant: &str,
    operator: Operator,
) -> Result<OperatorView, ApiError> {
    let rows = ctx
        .store
        .operator_activities(tenant, &operator.external_id)
        .await?;
    let figures = figures_of(&operator, &rows, Utc::now().date_naive())?;
    let notes = record_notes(ctx, tenant, &operator, &rows).await?;
    Ok(OperatorView::new(operator, figures, notes))
}

async fn record_notes(
    ctx: &ApiContext,
    tenant: &str,
    operator: &Operator,
    rows: &[ActivityRow],
) -> Result<RecordNotes, ApiError> {
    let dates = ctx
        .store
        .operator_recording_dates(tenant, &operator.external_id)
        .await?;
    Ok(RecordNotes {
        undated: undated(dates),
        mismatches: profile_mismatches(operator, rows)?,
    })
}

/// A new operator: `external_id` and, all optional, its profile.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewOperator {
    /// 1 to 200 characters without control characters; unique per tenant.
    #[schema(
        min_length = 1,
        max_length = 200,
        pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$"
    )]
    pub external_id: String,
    /// At most 200 characters without control characters.
    #[schema(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub display_name: Option<String>,
    /// `male` or `female`.
    #[schema(value_type = Option<Sex>)]
    pub sex: Option<String>,
    /// 1900 to the current year.
    #[schema(minimum = 1900, value_type = Option<i32>)]
    pub birth_year: Option<WholeNumber>,
    /// 1900 to the current year, not before `birth_year`.
    #[schema(minimum = 1900, value_type = Option<i32>)]
    pub exposure_start_year: Option<WholeNumber>,
    /// 30 to 250 kg.
    #[schema(minimum = 30, maximum = 250)]
    pub body_mass_kg: Option<f64>,
    /// 1 to 98 years (default 65).
    #[schema(minimum = 1, maximum = 98, value_type = Option<i32>)]
    pub retirement_age: Option<WholeNumber>,
    /// 1 to 366 (default 240).
    #[schema(minimum = 1, maximum = 366, value_type = Option<i32>)]
    pub days_per_year: Option<WholeNumber>,
}

/// The `[from, to]` of a day range (either open).
pub(crate) fn parse_range(
    q: &DaysQuery,
) -> Result<(Option<NaiveDate>, Option<NaiveDate>), ApiError> {
    Ok((
        parse_date("from", q.from.as_deref())?,
        parse_date("to", q.to.as_deref())?,
    ))
}

/// A JSON merge patch of an operator's profile: an absent field is unchanged, `null` clears it (back to
/// the default for `retirement_age` and `days_per_year`). `external_id` does not change.
#[derive(Clone, Debug, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct OperatorPatch {
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<String>, max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub display_name: Option<Option<String>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<Sex>)]
    pub sex: Option<Option<String>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i32>, minimum = 1900)]
    pub birth_year: Option<Option<WholeNumber>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i32>, minimum = 1900)]
    pub exposure_start_year: Option<Option<WholeNumber>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<f64>, minimum = 30, maximum = 250)]
    pub body_mass_kg: Option<Option<f64>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i32>, minimum = 1, maximum = 98)]
    pub retirement_age: Option<Option<WholeNumber>>,
    #[serde(default, deserialize_with = "present")]
    #[schema(value_type = Option<i32>, minimum = 1, maximum = 366)]
    pub days_per_year: Option<Option<WholeNumber>>,
}

/// An integer field as JSON Schema counts integers: `1990` and `1990.0` alike (a float with a fraction, or
/// beyond ±2⁶³, is refused).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WholeNumber(pub i64);

impl<'de> Deserialize<'de> for WholeNumber {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let n = serde_json::Number::deserialize(d)?;
        if let Some(i) = n.as_i64() {
            return Ok(Self(i));
        }
        match n.as_f64() {
            Some(f) if f.fract() == 0.0 && f.abs() < 9.2e18 => Ok(Self(f as i64)),
            _ => Err(serde::de::Error::custom(format!(
                "{n} is not a whole number in range"
            ))),
        }
    }
}

fn whole(v: Option<WholeNumber>) -> Option<i64> {
    v.map(|w| w.0)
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
            birth_year: whole(self.birth_year),
            exposure_start_year: whole(self.exposure_start_year),
            body_mass_kg: self.body_mass_kg,
            retirement_age: whole(self.retirement_age),
            days_per_year: whole(self.days_per_year),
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
            birth_year: self
                .birth_year
                .map(whole)
                .unwrap_or(p.birth_year.map(i64::from)),
            exposure_start_year: self
                .exposure_start_year
                .map(whole)
                .unwrap_or(p.exposure_start_year.map(i64::from)),
            body_mass_kg: self.body_mass_kg.unwrap_or(p.body_mass_kg),
            retirement_age: self
                .retirement_age
                .map(whole)
                .unwrap_or(Some(i64::from(p.retirement_age))),
            days_per_year: self
                .days_per_year
                .map(whole)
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

/// The tenant's operator of a path id (404 otherwise).
pub(crate) async fn load_operator(
    ctx: &ApiContext,
    tenant: &str,
    id: &str,
) -> Result<Operator, ApiError> {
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
        (status = 400, description = "The body is not JSON", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The tenant has an operator with this external_id", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than 64 KiB", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Not application/json", body = Problem, content_type = "application/problem+json"),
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
            let mut response = (
                StatusCode::CREATED,
                Json(view(&ctx, &tenant, *operator).await?),
            )
                .into_response();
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

/// The order of the operator list.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum OperatorSort {
    /// Newest operator first (the default).
    #[default]
    Newest,
    /// Highest risk first: R at retirement, then the last 30 days' highest A(8), then VDV; operators
    /// without figures last.
    Risk,
}

/// Paging, order and filter of the operator list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListOperatorsQuery {
    /// The previous page's `next_cursor` (opaque; only valid with the same `sort`; empty is the first page).
    #[param(max_length = 64, pattern = r"^[0-9a-f-]*$")]
    pub cursor: Option<String>,
    /// Page size, 1..=500 (default 50).
    #[param(minimum = 1, maximum = 500)]
    #[serde(default, deserialize_with = "page_limit")]
    pub limit: Option<u32>,
    /// `newest` (default) or `risk`.
    #[param(inline)]
    pub sort: Option<OperatorSort>,
    /// Only operators with a recording carrying this machine label.
    pub vehicle_id: Option<String>,
}

fn bad_cursor(detail: &str) -> ApiError {
    ApiError::InvalidQuery {
        field: "cursor".into(),
        detail: format!(
            "cursor: {detail}; pass the previous page's next_cursor with the same sort"
        ),
    }
}

/// List operators with their last-30-day figures and R at retirement, newest first or by risk.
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
    ApiQuery(q): ApiQuery<ListOperatorsQuery>,
) -> Result<Json<Page<OperatorView>>, ApiError> {
    let limit = q.limit.unwrap_or(50).clamp(1, 500) as usize;
    let vehicle = q.vehicle_id.as_deref();
    let today = Utc::now().date_naive();
    if q.sort.unwrap_or_default() == OperatorSort::Risk {
        return Ok(Json(
            by_risk_page(&ctx, &tenant, q.cursor.as_deref(), limit, vehicle, today).await?,
        ));
    }
    let before = q
        .cursor
        .as_deref()
        .filter(|c| !c.is_empty())
        .map(|c| {
            c.parse::<OperatorId>()
                .map_err(|_| bad_cursor("not an operator id"))
        })
        .transpose()?;
    let (rows, more) = ctx
        .store
        .list_operators(&tenant, before.as_ref(), limit as u32, vehicle)
        .await?;
    let mut items = Vec::with_capacity(rows.len());
    for operator in rows {
        items.push(view(&ctx, &tenant, operator).await?);
    }
    let next_cursor = more
        .then(|| items.last().map(|o| o.id.to_string()))
        .flatten();
    Ok(Json(Page { items, next_cursor }))
}

/// A page of the whole fleet ranked by risk; the cursor is the offset of the page's first operator.
async fn by_risk_page(
    ctx: &ApiContext,
    tenant: &str,
    cursor: Option<&str>,
    limit: usize,
    vehicle: Option<&str>,
    today: NaiveDate,
) -> Result<Page<OperatorView>, ApiError> {
    let offset = cursor
        .filter(|c| !c.is_empty())
        .map(|c| {
            c.parse::<usize>()
                .map_err(|_| bad_cursor("not a risk-order offset"))
        })
        .transpose()?
        .unwrap_or(0);
    let operators = ctx.store.all_operators(tenant, vehicle).await?;
    let mut rows: HashMap<String, Vec<ActivityRow>> = HashMap::new();
    for (external_id, row) in ctx.store.tenant_activities(tenant).await? {
        rows.entry(external_id).or_default().push(row);
    }
    let mut ranked = Vec::with_capacity(operators.len());
    for operator in operators {
        let own = rows
            .get(&operator.external_id)
            .map_or(&[][..], Vec::as_slice);
        let figures = figures_of(&operator, own, today)?;
        ranked.push((operator, figures));
    }
    // Stable on the newest-first input: equal risks keep the newest operator first.
    ranked.sort_by(|a, b| by_risk(a.1.as_ref().ok(), b.1.as_ref().ok()));
    let more = ranked.len() > offset.saturating_add(limit);
    let mut items: Vec<OperatorView> = Vec::with_capacity(limit.min(ranked.len()));
    for (operator, figures) in ranked.into_iter().skip(offset).take(limit) {
        let own = rows
            .get(&operator.external_id)
            .map_or(&[][..], Vec::as_slice);
        let notes = record_notes(ctx, tenant, &operator, own).await?;
        items.push(OperatorView::new(operator, figures, notes));
    }
    let next_cursor = more.then(|| (offset + items.len()).to_string());
    Ok(Page { items, next_cursor })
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
    let operator = load_operator(&ctx, &tenant, &id).await?;
    Ok(Json(view(&ctx, &tenant, operator).await?))
}

/// Change an operator's profile (JSON merge patch; `external_id` does not change).
#[utoipa::path(
    patch, path = "/api/v1/operators/{id}", tag = "operators", operation_id = "patch_operator",
    params(("id" = String, Path, description = "Operator id")),
    request_body = OperatorPatch,
    responses(
        (status = 200, description = "The patched operator", body = OperatorView),
        (status = 400, description = "The body is not JSON", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than 64 KiB", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Not application/json", body = Problem, content_type = "application/problem+json"),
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
    let current = load_operator(&ctx, &tenant, &id).await?;
    let profile = body.apply(current.profile)?;
    let updated = ctx
        .store
        .update_operator(&tenant, &current.id, &profile)
        .await
        .or_not_found(Missing::Operator)?;
    Ok(Json(view(&ctx, &tenant, updated).await?))
}

/// Whether a delete takes the operator's recordings with it.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DeleteOperatorQuery {
    /// Also delete the recordings labelled with the operator's `external_id` and their assessments.
    #[serde(default)]
    pub cascade: bool,
    /// Erase: the operator, every recording labelled with it and all stored of them (samples, results,
    /// series), so nothing of it remains in the database or the blob store (implies `cascade`).
    #[serde(default)]
    pub erase: bool,
}

/// Delete an operator. Refused with 409 while recordings carry its `external_id`, unless `cascade=true`.
#[utoipa::path(
    delete, path = "/api/v1/operators/{id}", tag = "operators", operation_id = "delete_operator",
    params(("id" = String, Path, description = "Operator id"), DeleteOperatorQuery),
    responses(
        (status = 204, description = "Deleted"),
        (status = 400, description = "`cascade` is not true or false", body = Problem, content_type = "application/problem+json"),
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
    ApiQuery(q): ApiQuery<DeleteOperatorQuery>,
) -> Result<StatusCode, ApiError> {
    if q.erase {
        let erased = ctx
            .store
            .erase_operator(&tenant, &operator_id(&id)?)
            .await?;
        return super::audit::erased(erased, Missing::Operator);
    }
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

fn parse_date(field: &str, v: Option<&str>) -> Result<Option<NaiveDate>, ApiError> {
    v.map(|s| {
        NaiveDate::parse_from_str(s, "%Y-%m-%d").map_err(|e| ApiError::InvalidQuery {
            field: field.to_owned(),
            detail: format!("{field}: {s:?} is not a YYYY-MM-DD date: {e}"),
        })
    })
    .transpose()
}

/// Date range of the day list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DaysQuery {
    /// First day, YYYY-MM-DD (inclusive; open when absent).
    #[param(format = Date)]
    pub from: Option<String>,
    /// Last day, YYYY-MM-DD (inclusive; open when absent).
    #[param(format = Date)]
    pub to: Option<String>,
}

fn days_csv(days: &[Day]) -> String {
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
    ApiQuery(q): ApiQuery<DaysQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let (from, to) = parse_range(&q)?;
    let operator = load_operator(&ctx, &tenant, &id).await?;
    let days = operator_days(&*ctx.store, &tenant, &operator, from, to).await?;
    if wants_csv(&headers) {
        return Ok(csv_response(days_csv(&days)));
    }
    let items: Vec<DayView> = days.into_iter().map(|(_, d)| d).collect();
    Ok(Json(items).into_response())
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
    let operator = load_operator(&ctx, &tenant, &id).await?;
    let today = Utc::now().date_naive();
    let days = operator_days(&*ctx.store, &tenant, &operator, None, Some(today)).await?;
    Ok(Json(working_life_of(&operator, &days, today)?))
}
