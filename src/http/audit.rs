//! `GET /api/v1/audit` (the tenant's trail, newest first) and the middleware that writes it: after a
//! request that deleted, erased or exported something succeeded, one event naming the request's API key
//! id, the action and the target's id. The trail follows from what the server answered, so no handler can
//! forget it; key creation and revocation (the command line) are recorded by `spinedose keys`.

use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem};
use super::query::{ApiQuery, page_limit};
use super::{ApiContext, Page};
use crate::ids::AuditId;
use crate::store::audit::{AuditAction, AuditEvent};
use crate::store::erasure::Erased;
use axum::Json;
use axum::extract::{MatchedPath, Request, State};
use axum::http::{Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::Response;
use serde::Deserialize;
use utoipa::IntoParams;

/// A page of the trail.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListAuditQuery {
    /// The previous page's `next_cursor`.
    pub cursor: Option<AuditId>,
    /// Page size, 1..=500 (default 50).
    #[param(minimum = 1, maximum = 500)]
    #[serde(default, deserialize_with = "page_limit")]
    pub limit: Option<u32>,
}

/// The tenant's audit trail, newest first: keys created and revoked, deletions, erasures, exports.
#[utoipa::path(
    get, path = "/api/v1/audit", tag = "audit",
    params(ListAuditQuery),
    responses(
        (status = 200, description = "One page of audit events", body = Page<AuditEvent>),
        (status = 400, description = "A query parameter does not parse", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn list_audit(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    ApiQuery(q): ApiQuery<ListAuditQuery>,
) -> Result<Json<Page<AuditEvent>>, ApiError> {
    let (items, more) = ctx
        .store
        .list_audit(&tenant, q.cursor.as_ref(), q.limit.unwrap_or(50))
        .await?;
    let next_cursor = more
        .then(|| items.last().map(|e| e.id.to_string()))
        .flatten();
    Ok(Json(Page { items, next_cursor }))
}

/// The answer to an erasure (`?erase=true`): 204, or 404 naming what is missing.
pub fn erased(erased: Erased, what: Missing) -> Result<StatusCode, ApiError> {
    match erased {
        Erased::Yes => Ok(StatusCode::NO_CONTENT),
        Erased::NotFound => Err(ApiError::NotFound(what)),
    }
}

/// Whether the query string sets `name=true`.
fn flag(query: Option<&str>, name: &str) -> bool {
    query.unwrap_or("").split('&').any(|pair| {
        pair.split_once('=')
            .is_some_and(|(k, v)| k == name && v.eq_ignore_ascii_case("true"))
    })
}

/// The audited act of a request, if it is one: the action and the path segment naming the target.
fn audited(method: &Method, route: &str, query: Option<&str>) -> Option<AuditAction> {
    match (method, route) {
        (&Method::DELETE, "/api/v1/recordings/{id}") => Some(if flag(query, "erase") {
            AuditAction::RecordingErased
        } else {
            AuditAction::RecordingDeleted
        }),
        (&Method::DELETE, "/api/v1/operators/{id}") => Some(if flag(query, "erase") {
            AuditAction::OperatorErased
        } else {
            AuditAction::OperatorDeleted
        }),
        (&Method::DELETE, "/api/v1/assessments/{id}") => Some(if flag(query, "erase") {
            AuditAction::AssessmentErased
        } else {
            AuditAction::AssessmentDeleted
        }),
        (&Method::GET, "/api/v1/operators/{id}/days") => Some(AuditAction::DaysExported),
        (&Method::GET, "/api/v1/assessments/{id}/report.pdf") => Some(AuditAction::ReportExported),
        (&Method::GET, "/api/v1/operators/{id}/report.pdf") => {
            Some(AuditAction::OperatorReportExported)
        }
        _ => None,
    }
}

/// Records the audited requests that succeeded (a route layer: the matched route is known).
pub async fn audit_trail(State(ctx): State<ApiContext>, request: Request, next: Next) -> Response {
    // Borrowed: most requests are not audited, and this runs before every handler.
    let action = request
        .extensions()
        .get::<MatchedPath>()
        .and_then(|r| audited(request.method(), r.as_str(), request.uri().query()));
    let Some(action) = action else {
        return next.run(request).await;
    };
    let target = request
        .uri()
        .path()
        .trim_end_matches("/days")
        .trim_end_matches("/report.pdf")
        .rsplit('/')
        .next()
        .unwrap_or("")
        .to_owned();
    let key = request
        .headers()
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| {
            v.strip_prefix("Bearer ")
                .or_else(|| v.strip_prefix("bearer "))
        })
        .map(|k| k.trim().to_owned());
    // The actor is looked up before the act: a request that revokes nothing still names a live key.
    let actor = match &key {
        Some(k) => ctx.store.key_id_for(k).await.ok().flatten(),
        None => None,
    };
    let tenant = match &key {
        Some(k) => ctx.store.tenant_for_key(k).await.ok().flatten(),
        None => None,
    };
    let response = next.run(request).await;
    let exported_csv = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(b"text/csv"));
    let counts =
        response.status().is_success() && (action != AuditAction::DaysExported || exported_csv);
    if counts
        && let Some(tenant) = tenant
        && let Err(e) = ctx
            .store
            .record_audit(&tenant, actor.as_ref(), action, &target)
            .await
    {
        tracing::error!(error = %e, action = action.as_str(), "writing the audit trail failed");
    }
    response
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_audited_acts() {
        let r = "/api/v1/recordings/{id}";
        let o = "/api/v1/operators/{id}";
        let d = "/api/v1/operators/{id}/days";
        assert_eq!(
            audited(&Method::DELETE, r, None),
            Some(AuditAction::RecordingDeleted)
        );
        assert_eq!(
            audited(&Method::DELETE, r, Some("erase=true")),
            Some(AuditAction::RecordingErased)
        );
        assert_eq!(
            audited(&Method::DELETE, o, Some("cascade=true&erase=TRUE")),
            Some(AuditAction::OperatorErased)
        );
        assert_eq!(
            audited(&Method::DELETE, o, Some("erase=false")),
            Some(AuditAction::OperatorDeleted)
        );
        assert_eq!(
            audited(&Method::GET, d, None),
            Some(AuditAction::DaysExported)
        );
        assert_eq!(
            audited(&Method::GET, "/api/v1/assessments/{id}/report.pdf", None),
            Some(AuditAction::ReportExported)
        );
        assert_eq!(
            audited(&Method::GET, "/api/v1/operators/{id}/report.pdf", None),
            Some(AuditAction::OperatorReportExported)
        );
        assert_eq!(audited(&Method::GET, r, None), None);
    }
}
