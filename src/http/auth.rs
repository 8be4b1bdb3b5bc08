//! Bearer API keys: the request's key is hashed (SHA-256) and looked up; the tenant it belongs to scopes
//! every query of the request. Another tenant's ids are answered 404, never 403, so ids leak nothing.
//!
//! The lookup is [`crate::store::Store::tenant_for_key`]: this node's key cache, read from the database
//! at most `--auth-cache-ttl-s` ago (a revocation through this node holds at once, one through another
//! node or the CLI within that TTL; see [`crate::store::read_cache`]).

use super::ApiContext;
use super::error::ApiError;
use axum::extract::FromRequestParts;
use axum::http::header;
use axum::http::request::Parts;

/// The authenticated tenant of a request.
#[derive(Clone, Debug)]
pub struct Tenant(pub String);

/// The tenant the rate-limit layer already found for this request's key (a request extension only that
/// layer inserts): the extractor takes it rather than look the key up a second time.
#[derive(Clone, Debug)]
pub(super) struct KeyTenant(pub(super) String);

impl FromRequestParts<ApiContext> for Tenant {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, ctx: &ApiContext) -> Result<Self, ApiError> {
        if let Some(KeyTenant(tenant)) = parts.extensions.remove::<KeyTenant>() {
            return Ok(Tenant(tenant));
        }
        let key = parts
            .headers
            .get(header::AUTHORIZATION)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| {
                v.strip_prefix("Bearer ")
                    .or_else(|| v.strip_prefix("bearer "))
            })
            .map(str::trim)
            .filter(|k| !k.is_empty())
            .ok_or(ApiError::Unauthorized)?;
        let tenant = ctx
            .store
            .tenant_for_key(key)
            .await?
            .ok_or(ApiError::Unauthorized)?;
        Ok(Tenant(tenant))
    }
}
