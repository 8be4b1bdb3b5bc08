//! A tenant's request rate: a token bucket per tenant on each node, as a route layer on the API. A refused
//! request is a 429 `rate_limited` with `Retry-After`; every answer carries the IETF fields of
//! draft-ietf-httpapi-ratelimit-headers-11 (§3 `RateLimit-Policy: "default";q=<quota>;w=60`, §4
//! `RateLimit: "default";r=<available>;t=<seconds>`).
//!
//! The rate holds per node: N nodes behind a balancer let a tenant through up to N times its rate.
//!
//! Hand-written rather than `governor`: governor's keyed limiter gives every key one fixed quota, and here
//! each tenant's quota changes at run time (`spinedose tenants set-limits`); the fields also need the
//! bucket's level and next refill, which a dozen lines below give exactly.

use super::ApiContext;
use super::error::ApiError;
use axum::extract::{Request, State};
use axum::http::{HeaderMap, HeaderName, HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::collections::HashMap;
use std::sync::{Mutex, PoisonError};
use std::time::Instant;

/// `RateLimit-Policy` (draft-ietf-httpapi-ratelimit-headers-11 §3).
pub const RATELIMIT_POLICY: HeaderName = HeaderName::from_static("ratelimit-policy");
/// `RateLimit` (draft-ietf-httpapi-ratelimit-headers-11 §4).
pub const RATELIMIT: HeaderName = HeaderName::from_static("ratelimit");

/// The policy's window: the quota is per minute.
const WINDOW_S: u64 = 60;

/// One tenant's bucket: `capacity` = requests per minute, refilled at capacity / 60 tokens a second.
#[derive(Clone, Copy, Debug)]
struct Bucket {
    tokens: f64,
    capacity: u64,
    at: Instant,
}

/// What one request found in its tenant's bucket.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decision {
    pub allowed: bool,
    /// The policy's quota (`q`): requests per minute.
    pub quota: u64,
    /// Whole requests still available (`r`) after this one.
    pub remaining: u64,
    /// Seconds until the bucket holds one more whole request (`t`; at least 1). On a refusal, `Retry-After`.
    pub next_token_s: u64,
}

impl Bucket {
    fn full(capacity: u64, at: Instant) -> Self {
        Self {
            tokens: capacity as f64,
            capacity,
            at,
        }
    }

    fn per_second(&self) -> f64 {
        self.capacity as f64 / WINDOW_S as f64
    }

    /// Refills up to `now` under the current `capacity` (a lowered limit cuts the level to it).
    fn refill(&mut self, capacity: u64, now: Instant) {
        if capacity != self.capacity {
            self.capacity = capacity;
        }
        let elapsed_s = now.saturating_duration_since(self.at).as_secs_f64();
        self.tokens = (self.tokens + elapsed_s * self.per_second()).min(self.capacity as f64);
        self.at = now;
    }

    /// Takes one token if there is one.
    fn take(&mut self, capacity: u64, now: Instant) -> Decision {
        self.refill(capacity, now);
        let allowed = self.tokens >= 1.0;
        if allowed {
            self.tokens -= 1.0;
        }
        // Time until the level reaches the next whole token (a full bucket: one token's refill time).
        let missing = if self.tokens >= self.capacity as f64 {
            1.0
        } else {
            self.tokens.floor() + 1.0 - self.tokens
        };
        let next_token_s = (missing / self.per_second()).ceil().max(1.0) as u64;
        Decision {
            allowed,
            quota: self.capacity,
            remaining: self.tokens.floor() as u64,
            next_token_s,
        }
    }

    /// Gives back the token of a request that turned out not to be the tenant's (a revoked key).
    fn refund(&mut self) {
        self.tokens = (self.tokens + 1.0).min(self.capacity as f64);
    }

    fn is_full(&self, now: Instant) -> bool {
        let mut b = *self;
        b.refill(self.capacity, now);
        b.tokens >= b.capacity as f64
    }
}

/// This node's buckets. Which tenant a key belongs to comes from the store's key cache
/// ([`crate::store::Store::tenant_for_key`]), so a refused request costs no query; the tenant found is
/// handed to the `Tenant` extractor with the request, so an allowed one looks its key up once.
#[derive(Debug, Default)]
pub struct RateLimiter {
    buckets: Mutex<HashMap<String, Bucket>>,
}

impl RateLimiter {
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes a token from `tenant`'s bucket of `requests_per_minute`.
    pub fn take(&self, tenant: &str, requests_per_minute: u64, now: Instant) -> Decision {
        let mut buckets = self.buckets.lock().unwrap_or_else(PoisonError::into_inner);
        let bucket = buckets
            .entry(tenant.to_owned())
            .or_insert_with(|| Bucket::full(requests_per_minute, now));
        bucket.take(requests_per_minute, now)
    }

    fn refund(&self, tenant: &str) {
        if let Some(b) = self
            .buckets
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .get_mut(tenant)
        {
            b.refund();
        }
    }

    /// Forgets full buckets (a full bucket is what a new one is): the map holds the tenants that are busy.
    pub fn forget_idle(&self, now: Instant) {
        self.buckets
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .retain(|_, b| !b.is_full(now));
    }
}

/// The request's bearer key, if it sends one.
fn bearer_key(headers: &HeaderMap) -> Option<&str> {
    let value = headers.get(header::AUTHORIZATION)?.to_str().ok()?;
    value
        .strip_prefix("Bearer ")
        .or_else(|| value.strip_prefix("bearer "))
        .map(str::trim)
        .filter(|k| !k.is_empty())
}

/// Writes the two fields of `d` into `headers`.
pub fn set_fields(headers: &mut HeaderMap, d: &Decision) {
    let policy = format!("\"default\";q={};w={WINDOW_S}", d.quota);
    let limit = format!("\"default\";r={};t={}", d.remaining, d.next_token_s);
    if let (Ok(p), Ok(l)) = (
        HeaderValue::from_str(&policy),
        HeaderValue::from_str(&limit),
    ) {
        headers.insert(RATELIMIT_POLICY, p);
        headers.insert(RATELIMIT, l);
    }
}

/// The route layer: a request with a known key takes a token from its tenant's bucket or is refused with
/// 429. Requests without a (known) key pass untouched to the handler, which answers them 401; so do the
/// operations routes, which take no tenant's key.
pub async fn rate_limit(
    State(ctx): State<ApiContext>,
    mut request: Request,
    next: Next,
) -> Response {
    if !request.uri().path().starts_with("/api/") {
        return next.run(request).await;
    }
    let Some(key) = bearer_key(request.headers()).map(str::to_owned) else {
        return next.run(request).await;
    };
    let Some(tenant) = ctx.store.tenant_for_key(&key).await.ok().flatten() else {
        return next.run(request).await;
    };
    let limits = ctx.tenant_limits.get(&tenant);
    let decision = ctx
        .rate_limiter
        .take(&tenant, limits.requests_per_minute, Instant::now());
    let mut response = if decision.allowed {
        request
            .extensions_mut()
            .insert(super::auth::KeyTenant(tenant.clone()));
        let response = next.run(request).await;
        if response.status() == StatusCode::UNAUTHORIZED {
            // Not the tenant's request after all (the handler refused its key): give the token back.
            ctx.rate_limiter.refund(&tenant);
            return response;
        }
        response
    } else {
        ApiError::RateLimited {
            requests_per_minute: decision.quota,
            retry_after_s: decision.next_token_s,
        }
        .into_response()
    };
    set_fields(response.headers_mut(), &decision);
    response
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn a_burst_of_the_quota_passes_then_one_token_per_sixtieth_of_a_minute() {
        let limiter = RateLimiter::new();
        let t0 = Instant::now();
        for i in 0..30 {
            let d = limiter.take("a", 30, t0);
            assert!(d.allowed, "request {i}");
            assert_eq!(d.remaining, 29 - i);
        }
        let refused = limiter.take("a", 30, t0);
        assert_eq!(
            refused,
            Decision {
                allowed: false,
                quota: 30,
                remaining: 0,
                // 30 a minute: a token every 2 s.
                next_token_s: 2,
            }
        );
        // 1.5 s later still none (0.75 of one); at 2 s one.
        assert!(
            !limiter
                .take("a", 30, t0 + Duration::from_millis(1500))
                .allowed
        );
        let d = limiter.take("a", 30, t0 + Duration::from_millis(2000));
        assert!(d.allowed);
        assert_eq!((d.remaining, d.next_token_s), (0, 2));
        // Another tenant's bucket is its own.
        assert!(limiter.take("b", 30, t0).allowed);
    }

    #[test]
    fn a_changed_limit_resizes_the_bucket() {
        let limiter = RateLimiter::new();
        let t0 = Instant::now();
        assert_eq!(limiter.take("a", 6000, t0).remaining, 5999);
        // Lowered to 2 a minute: the level is cut to 2, one is taken.
        let d = limiter.take("a", 2, t0);
        assert_eq!((d.allowed, d.quota, d.remaining), (true, 2, 1));
        assert!(limiter.take("a", 2, t0).allowed);
        let d = limiter.take("a", 2, t0);
        assert_eq!((d.allowed, d.next_token_s), (false, 30));
        // Raised again: it refills at the new rate from its current level.
        let d = limiter.take("a", 600, t0 + Duration::from_millis(200));
        assert_eq!((d.allowed, d.quota, d.remaining), (true, 600, 1));
    }

    #[test]
    fn refunds_and_idle_buckets() {
        let limiter = RateLimiter::new();
        let t0 = Instant::now();
        assert!(limiter.take("a", 1, t0).allowed);
        assert!(!limiter.take("a", 1, t0).allowed);
        limiter.refund("a");
        assert!(limiter.take("a", 1, t0).allowed);
        limiter.forget_idle(t0);
        assert_eq!(limiter.buckets.lock().unwrap().len(), 1, "a is not full");
        limiter.forget_idle(t0 + Duration::from_secs(60));
        assert!(limiter.buckets.lock().unwrap().is_empty());
    }

    #[test]
    fn the_fields_follow_the_draft_syntax() {
        let mut h = HeaderMap::new();
        set_fields(
            &mut h,
            &Decision {
                allowed: true,
                quota: 100,
                remaining: 42,
                next_token_s: 1,
            },
        );
        assert_eq!(h[RATELIMIT_POLICY], "\"default\";q=100;w=60");
        assert_eq!(h[RATELIMIT], "\"default\";r=42;t=1");
    }
}
