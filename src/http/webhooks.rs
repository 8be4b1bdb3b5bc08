//! Webhooks as a resource (`/api/v1/webhooks`, docs/integrator-guide.md "Webhooks"): create (the signing secret is in that
//! answer only), list, get, delete, and each webhook's delivery log. A target is checked against
//! server-side request forgery when it is created ([`crate::webhooks::target`]) and again on every delivery.

use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt};
use super::json_body::ApiJson;
use super::query::{ApiQuery, page_limit};
use super::{ApiContext, Page};
use crate::ids::{DeliveryId, WebhookId};
use crate::store::webhooks::{Delivery, DeliveryStatus, Webhook};
use crate::timestamp::Timestamp;
use crate::webhooks::EventType;
use crate::webhooks::signing::Secret;
use crate::webhooks::target::check_target;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

/// A new webhook.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewWebhook {
    /// Where deliveries are POSTed: an absolute `https` URL (`http` is accepted, for a receiver inside a
    /// network the tenant trusts: the events then travel unencrypted), at most 2048 characters, without
    /// credentials. Private, loopback and link-local targets are refused unless the server runs with
    /// `--webhook-allow-private`.
    #[schema(max_length = 2048, format = "uri")]
    pub url: String,
    /// The event types to deliver: one or more.
    #[schema(min_items = 1)]
    pub events: Vec<EventType>,
}

/// A webhook as listed (its secret is shown only when it is created).
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct WebhookView {
    pub id: WebhookId,
    pub url: String,
    pub events: Vec<EventType>,
    pub created_at: Timestamp,
}

impl From<Webhook> for WebhookView {
    fn from(w: Webhook) -> Self {
        Self {
            id: w.id,
            url: w.url,
            events: w.events,
            created_at: w.created_at,
        }
    }
}

/// A created webhook, with the secret its deliveries are signed with: shown this once.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct CreatedWebhookView {
    pub id: WebhookId,
    pub url: String,
    pub events: Vec<EventType>,
    pub created_at: Timestamp,
    /// `whsec_` and the base64 of 32 random bytes: the Standard Webhooks signing secret. Keep it; it is
    /// not shown again.
    pub secret: String,
}

/// One delivery: an event for this webhook, with every attempt's outcome summed up.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct DeliveryView {
    pub id: DeliveryId,
    /// The `webhook-id` header of every attempt (`msg_…`): a receiver drops a repeat by it.
    pub message_id: String,
    pub event_type: EventType,
    pub status: DeliveryStatus,
    /// Requests made so far.
    pub attempts: i64,
    /// When the event happened.
    pub created_at: Timestamp,
    pub last_attempt_at: Option<Timestamp>,
    /// The HTTP status of the last answer (none when the last attempt got no answer).
    pub last_status_code: Option<i64>,
    /// Why the last attempt did not deliver (none once delivered).
    pub last_error: Option<String>,
    /// When the next attempt is due (pending deliveries only).
    pub next_attempt_at: Option<Timestamp>,
    /// When it was delivered or given up.
    pub finished_at: Option<Timestamp>,
}

impl From<Delivery> for DeliveryView {
    fn from(d: Delivery) -> Self {
        Self {
            id: d.id,
            message_id: d.msg_id,
            event_type: d.event_type,
            status: d.status,
            attempts: d.attempts,
            created_at: d.created_at,
            last_attempt_at: d.last_attempt_at,
            last_status_code: d.last_status_code,
            last_error: d.last_error,
            next_attempt_at: d.next_attempt_ms.map(Timestamp::from_millis),
            finished_at: d.finished_at,
        }
    }
}

/// A path id that is not a UUID names no webhook.
fn webhook_id(id: &str) -> Result<WebhookId, ApiError> {
    id.parse().map_err(|_| ApiError::NotFound(Missing::Webhook))
}

/// The tenant's webhook of a path id (404 otherwise).
async fn load(ctx: &ApiContext, tenant: &str, id: &str) -> Result<Webhook, ApiError> {
    ctx.store
        .webhook(tenant, &webhook_id(id)?)
        .await
        .or_not_found(Missing::Webhook)
}

/// Subscribe a URL to events. The answer holds the signing secret, shown only here.
#[utoipa::path(
    post, path = "/api/v1/webhooks", tag = "webhooks", operation_id = "create_webhook",
    request_body = NewWebhook,
    responses(
        (status = 201, description = "Created; `secret` is shown only in this answer", body = CreatedWebhookView,
         headers(("Location" = String, description = "Path of the webhook"))),
        (status = 400, description = "The body is not JSON", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than 64 KiB", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Not application/json", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "The URL is not an absolute http(s) URL, its target is forbidden (`webhook_target_forbidden`) or does not resolve, or an event type is unknown (`field` names it)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn create(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    ApiJson(body): ApiJson<NewWebhook>,
) -> Result<Response, ApiError> {
    let mut events = body.events;
    if events.is_empty() {
        return Err(ApiError::InvalidBody {
            field: Some("events".into()),
            detail: format!(
                "events: name one or more of {}",
                EventType::ALL.map(EventType::as_str).join(", ")
            ),
        });
    }
    events.sort();
    events.dedup();
    let url = check_target(&body.url, ctx.config.webhook_allow_private)
        .await
        .map_err(ApiError::WebhookTarget)?;
    let secret = Secret::generate();
    let webhook = ctx
        .store
        .create_webhook(&tenant, url.as_str(), &events, &secret)
        .await?;
    let location = format!("/api/v1/webhooks/{}", webhook.id);
    let view = CreatedWebhookView {
        id: webhook.id,
        url: webhook.url,
        events: webhook.events,
        created_at: webhook.created_at,
        secret: secret.as_str().to_owned(),
    };
    let mut response = (StatusCode::CREATED, Json(view)).into_response();
    if let Ok(v) = HeaderValue::from_str(&location) {
        response.headers_mut().insert(header::LOCATION, v);
    }
    Ok(response)
}

/// A page of a list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct PageQuery {
    /// The previous page's `next_cursor` (empty is the first page).
    #[param(max_length = 64, pattern = r"^[0-9a-f-]*$")]
    pub cursor: Option<String>,
    /// Page size, 1..=500 (default 50).
    #[param(minimum = 1, maximum = 500)]
    #[serde(default, deserialize_with = "page_limit")]
    pub limit: Option<u32>,
}

/// The cursor of a page: an id of the previous page's last item.
fn cursor<T: std::str::FromStr>(q: &PageQuery) -> Result<Option<T>, ApiError> {
    q.cursor
        .as_deref()
        .filter(|c| !c.is_empty())
        .map(|c| {
            c.parse::<T>().map_err(|_| ApiError::InvalidQuery {
                field: "cursor".into(),
                detail: "cursor: not a cursor of this list; pass the previous page's next_cursor"
                    .into(),
            })
        })
        .transpose()
}

/// List the tenant's webhooks, newest first.
#[utoipa::path(
    get, path = "/api/v1/webhooks", tag = "webhooks", operation_id = "list_webhooks",
    params(PageQuery),
    responses(
        (status = 200, description = "One page of webhooks (without their secrets)", body = Page<WebhookView>),
        (status = 400, description = "A query parameter does not parse", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn list(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    ApiQuery(q): ApiQuery<PageQuery>,
) -> Result<Json<Page<WebhookView>>, ApiError> {
    let before: Option<WebhookId> = cursor(&q)?;
    let (rows, more) = ctx
        .store
        .list_webhooks(&tenant, before.as_ref(), q.limit.unwrap_or(50))
        .await?;
    let items: Vec<WebhookView> = rows.into_iter().map(WebhookView::from).collect();
    let next_cursor = more
        .then(|| items.last().map(|w| w.id.to_string()))
        .flatten();
    Ok(Json(Page { items, next_cursor }))
}

/// Get a webhook (without its secret).
#[utoipa::path(
    get, path = "/api/v1/webhooks/{id}", tag = "webhooks", operation_id = "get_webhook",
    params(("id" = String, Path, description = "Webhook id")),
    responses(
        (status = 200, description = "The webhook", body = WebhookView),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such webhook for this tenant", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn get(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<Json<WebhookView>, ApiError> {
    Ok(Json(load(&ctx, &tenant, &id).await?.into()))
}

/// Delete a webhook with its delivery log; its pending deliveries are never attempted.
#[utoipa::path(
    delete, path = "/api/v1/webhooks/{id}", tag = "webhooks", operation_id = "delete_webhook",
    params(("id" = String, Path, description = "Webhook id")),
    responses(
        (status = 204, description = "Deleted"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such webhook for this tenant", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn delete(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    if ctx.store.delete_webhook(&tenant, &webhook_id(&id)?).await? {
        Ok(StatusCode::NO_CONTENT)
    } else {
        Err(ApiError::NotFound(Missing::Webhook))
    }
}

/// A webhook's deliveries, newest first: each event's status, attempts and last outcome.
#[utoipa::path(
    get, path = "/api/v1/webhooks/{id}/deliveries", tag = "webhooks", operation_id = "list_webhook_deliveries",
    params(("id" = String, Path, description = "Webhook id"), PageQuery),
    responses(
        (status = 200, description = "One page of deliveries", body = Page<DeliveryView>),
        (status = 400, description = "A query parameter does not parse", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such webhook for this tenant", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn deliveries(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<PageQuery>,
) -> Result<Json<Page<DeliveryView>>, ApiError> {
    let webhook = load(&ctx, &tenant, &id).await?;
    let before: Option<DeliveryId> = cursor(&q)?;
    let (rows, more) = ctx
        .store
        .list_deliveries(&tenant, &webhook.id, before.as_ref(), q.limit.unwrap_or(50))
        .await?;
    let items: Vec<DeliveryView> = rows.into_iter().map(DeliveryView::from).collect();
    let next_cursor = more
        .then(|| items.last().map(|d| d.id.to_string()))
        .flatten();
    Ok(Json(Page { items, next_cursor }))
}
