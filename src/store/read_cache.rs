//! What a node remembers of two hot reads, for at most `--auth-cache-ttl-s` (default 5 s; 0 disables):
//!
//! - **API keys**: SHA-256 of a key → its tenant, read by every request. Only keys found (unrevoked)
//!   are kept, so unknown keys cannot fill memory; at most [`MAX_KEYS`] entries.
//! - **Done assessments**: the serialized `GET /api/v1/assessments/{id}` body of a done assessment (done is
//!   final: nothing changes its row until it is deleted), by id with its tenant; at most [`MAX_VIEWS`]
//!   entries and [`MAX_VIEW_BYTES`] bytes, least recently used evicted first.
//!
//! Staleness. A revocation or a deletion through this node's [`Store`] clears the cache concerned at once
//! (and readers already under way do not put the old row back, see [`super::ttl_cache`]). One made through
//! another node, or through the `spinedose keys revoke` command (another process), reaches this node's
//! database but not its memory: here the revoked key still works, and the erased assessment is still
//! answered, for at most the TTL after it committed.

use super::Store;
use super::ttl_cache::TtlCache;
use crate::ids::AssessmentId;
use bytes::Bytes;
use std::time::{Duration, Instant};

/// API keys remembered at once (keys are few; the bound holds against many valid keys, not attackers:
/// unknown keys are never remembered).
pub const MAX_KEYS: usize = 10_000;
/// Done assessments remembered at once.
pub const MAX_VIEWS: usize = 4_096;
/// Bytes of done assessments' bodies remembered at once.
pub const MAX_VIEW_BYTES: usize = 64 * 1024 * 1024;

/// The two caches (see the module docs).
#[derive(Debug)]
pub struct ReadCaches {
    /// SHA-256 of a key → its tenant.
    pub(super) keys: TtlCache<[u8; 32], String>,
    /// Assessment id → (its tenant, the GET body).
    views: TtlCache<AssessmentId, (String, Bytes)>,
}

impl ReadCaches {
    pub fn new(ttl: Duration) -> Self {
        Self {
            keys: TtlCache::new(ttl, MAX_KEYS, MAX_KEYS * 128),
            views: TtlCache::new(ttl, MAX_VIEWS, MAX_VIEW_BYTES),
        }
    }
}

/// How much the caches hold now (tests; a figure for operators).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CacheCounts {
    pub keys: usize,
    pub views: usize,
    pub view_bytes: usize,
}

/// What a reader of a done assessment takes before its query (see [`Store::keep_done_view`]).
#[derive(Clone, Copy, Debug)]
pub struct ViewTicket {
    generation: u64,
    read_at: Instant,
}

impl Store {
    /// How much this node's read caches hold.
    pub fn read_cache_counts(&self) -> CacheCounts {
        let caches = self.read_caches();
        let (views, view_bytes) = caches.views.len_and_bytes();
        CacheCounts {
            keys: caches.keys.len_and_bytes().0,
            views,
            view_bytes,
        }
    }

    /// The remembered `GET` body of `tenant`'s done assessment `id`, if this node has a fresh one.
    pub fn done_view(&self, tenant: &str, id: &AssessmentId) -> Option<Bytes> {
        self.read_caches()
            .views
            .get_with(id, Instant::now(), |(owner, body)| {
                (owner == tenant).then(|| body.clone())
            })
    }

    /// Taken before reading an assessment whose body may be kept.
    pub fn view_ticket(&self) -> ViewTicket {
        ViewTicket {
            generation: self.read_caches().views.generation(),
            read_at: Instant::now(),
        }
    }

    /// Remembers the `GET` body of a done assessment read under `ticket` (not if a deletion came since).
    pub fn keep_done_view(&self, tenant: &str, id: &AssessmentId, body: Bytes, ticket: ViewTicket) {
        let weight = body.len() + tenant.len() + id.as_str().len();
        self.read_caches().views.insert(
            id.clone(),
            (tenant.to_owned(), body),
            weight,
            ticket.generation,
            ticket.read_at,
        );
    }

    /// Forgets every remembered assessment: called after any deletion of assessments commits.
    pub fn forget_done_views(&self) {
        self.read_caches().views.clear();
    }
}
