//! The router, built from utoipa-annotated handlers so the OpenAPI document cannot drift from the code,
//! and the document itself (`spinedose openapi`, `GET /api/openapi.json`, Swagger UI at `/docs`).

use super::{
    ApiContext, assessments, audit, operator_plots, operators, ops, plots, recordings, reports,
    segments, webhooks, what_if,
};
use axum::extract::DefaultBodyLimit;
use utoipa::openapi::header::{Header, HeaderBuilder};
use utoipa::openapi::path::Operation;
use utoipa::openapi::response::ResponseBuilder;
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::openapi::{Object, Ref, RefOr, Type};
use utoipa::{Modify, OpenApi};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "spinedose",
        description = "Lower-back risk of seat shock and vibration: ISO 2631-5 (S_ed, R), ISO 2631-1 / EU 2002/44/EC (a_w, VDV, A(8)), a 4-body spine model and the Ayari injury risk factor. Errors are RFC 9457 problem+json. Every /api/v1 route is rate limited per tenant and node (a token bucket of the tenant's requests per minute): beyond, 429 `rate_limited` with Retry-After; answers carry `RateLimit-Policy` and `RateLimit` (draft-ietf-httpapi-ratelimit-headers).",
        license(name = "MIT OR Apache-2.0"),
    ),
    // A header parameter's schema is not collected from the routes as bodies are.
    components(schemas(super::content_encoding::UploadCoding)),
    modifiers(&BearerAuth),
    tags(
        (name = "recordings", description = "Seat acceleration recordings"),
        (name = "assessments", description = "Assessments (durable jobs), reports, series and plots"),
        (name = "operators", description = "Operators, their days and working lives"),
        (name = "webhooks", description = "Webhooks: events POSTed to a URL, signed per the Standard Webhooks specification"),
        (name = "audit", description = "The tenant's audit trail (ids, never labels)"),
        (name = "operations", description = "Health, readiness and metrics"),
    )
)]
struct ApiDoc;

struct BearerAuth;

impl Modify for BearerAuth {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        let components = openapi.components.get_or_insert_with(Default::default);
        components.add_security_scheme(
            "bearer",
            SecurityScheme::Http(
                HttpBuilder::new()
                    .scheme(HttpAuthScheme::Bearer)
                    .description(Some("An API key from `spinedose keys create`"))
                    .build(),
            ),
        );
        components.add_security_scheme(
            "metrics_token",
            SecurityScheme::Http(
                HttpBuilder::new()
                    .scheme(HttpAuthScheme::Bearer)
                    .description(Some("The `--metrics-token` of the server, when it has one"))
                    .build(),
            ),
        );
    }
}

/// Every API route with its OpenAPI description. The upload route alone gets the upload body limit.
pub fn api_router(max_upload_bytes: usize) -> OpenApiRouter<ApiContext> {
    let uploads = OpenApiRouter::new()
        .routes(routes!(recordings::upload, recordings::list_recordings))
        .layer(DefaultBodyLimit::max(max_upload_bytes));
    let mut router = OpenApiRouter::with_openapi(ApiDoc::openapi())
        .merge(uploads)
        .routes(routes!(
            recordings::get_recording,
            recordings::patch_recording,
            recordings::delete_recording
        ))
        .routes(routes!(segments::append_segment))
        .routes(routes!(segments::close_recording))
        .routes(routes!(assessments::create, assessments::list))
        .routes(routes!(assessments::get, assessments::delete))
        .routes(routes!(assessments::series))
        .routes(routes!(what_if::create_what_if))
        .routes(routes!(plots::plot))
        .routes(routes!(reports::assessment_pdf))
        .routes(routes!(operators::create, operators::list))
        .routes(routes!(operators::get, operators::patch, operators::delete))
        .routes(routes!(operators::days))
        .routes(routes!(operators::get_working_life))
        .routes(routes!(operator_plots::operator_plot))
        .routes(routes!(reports::operator_pdf))
        .routes(routes!(webhooks::create, webhooks::list))
        .routes(routes!(webhooks::get, webhooks::delete))
        .routes(routes!(webhooks::deliveries))
        .routes(routes!(audit::list_audit))
        .routes(routes!(ops::healthz))
        .routes(routes!(ops::readyz))
        .routes(routes!(ops::metrics));
    document_tenant_limits(router.get_openapi_mut());
    router
}

/// The tenant limits every API route shares, written into each operation (the rate-limit layer is one
/// route layer, not an annotation per handler): a 429 `rate_limited`, the `RateLimit` fields on its
/// answers, and the upload's stored-bytes refusals.
fn document_tenant_limits(doc: &mut utoipa::openapi::OpenApi) {
    let text = |description: &str| {
        HeaderBuilder::new()
            .schema(Some(Object::with_type(Type::String)))
            .description(Some(description))
            .build()
    };
    let policy = text(
        "The tenant's request-rate policy (draft-ietf-httpapi-ratelimit-headers): `\"default\";q=<requests per minute>;w=60`",
    );
    let limit = text(
        "The tenant's current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `\"default\";r=<requests available now>;t=<seconds until one more>`",
    );
    let retry_after = HeaderBuilder::new()
        .schema(Some(Object::with_type(Type::Integer)))
        .description(Some("Seconds to wait"))
        .build();
    const RATE_LIMITED: &str =
        "the tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)";
    for (path, item) in doc.paths.paths.iter_mut() {
        if !path.starts_with("/api/v1/") {
            continue;
        }
        let is_upload = path == "/api/v1/recordings";
        for (method, op) in [
            ("get", item.get.as_mut()),
            ("put", item.put.as_mut()),
            ("post", item.post.as_mut()),
            ("patch", item.patch.as_mut()),
            ("delete", item.delete.as_mut()),
        ] {
            let Some(op) = op else { continue };
            add_rate_limit(op, RATE_LIMITED, &retry_after, &policy, &limit);
            if is_upload && method == "post" {
                extend(
                    op,
                    "413",
                    "; or the upload alone is larger than the tenant's stored-bytes quota (`tenant_quota_exceeded`, with `quota_bytes` and `upload_bytes`)",
                );
                extend(
                    op,
                    "507",
                    "; or the upload would take the tenant past its stored-bytes quota (`tenant_storage_full`, with `quota_bytes`, `used_bytes` and `upload_bytes`)",
                );
            }
        }
    }
}

fn add_rate_limit(
    op: &mut Operation,
    refusal: &str,
    retry_after: &Header,
    policy: &Header,
    limit: &Header,
) {
    for (status, response) in op.responses.responses.iter_mut() {
        if let RefOr::T(r) = response
            && status.starts_with('2')
        {
            r.headers
                .entry("RateLimit-Policy".into())
                .or_insert_with(|| policy.clone().into());
            r.headers
                .entry("RateLimit".into())
                .or_insert_with(|| limit.clone().into());
        }
    }
    if !extend(op, "429", &format!("; or {refusal}")) {
        let mut first = refusal.to_owned();
        first[..1].make_ascii_uppercase();
        let response = ResponseBuilder::new()
            .description(first)
            .content(
                "application/problem+json",
                utoipa::openapi::ContentBuilder::new()
                    .schema(Some(Ref::from_schema_name("Problem")))
                    .build(),
            )
            .header("Retry-After", retry_after.clone())
            .header("RateLimit-Policy", policy.clone())
            .header("RateLimit", limit.clone());
        op.responses.responses.insert("429".into(), response.into());
    }
}

/// Appends `more` to the description of the operation's `status` response; false when it has none.
fn extend(op: &mut Operation, status: &str, more: &str) -> bool {
    match op.responses.responses.get_mut(status) {
        Some(RefOr::T(r)) => {
            if !r.description.contains(more) {
                r.description.push_str(more);
            }
            true
        }
        _ => false,
    }
}

/// A worker node's routes: health, readiness and metrics only.
pub fn ops_router() -> OpenApiRouter<ApiContext> {
    OpenApiRouter::new()
        .routes(routes!(ops::healthz))
        .routes(routes!(ops::readyz))
        .routes(routes!(ops::metrics))
}

/// The OpenAPI document of this build.
pub fn openapi() -> utoipa::openapi::OpenApi {
    api_router(1).split_for_parts().1
}

/// The document as YAML (what `spinedose openapi` prints and `openapi.yaml` holds).
pub fn openapi_yaml() -> Result<String, String> {
    openapi().to_yaml().map_err(|e| e.to_string())
}
