//! A bounded, expiring, least-recently-used map: what this node remembers of a read for at most `ttl`.
//!
//! Bounded twice: at most `max_entries` entries and at most `max_bytes` of their declared weights; an
//! insert beyond either evicts the least recently used entries first. An entry older than `ttl` is never
//! answered (and is dropped when met). A zero `ttl` disables the cache: nothing is kept.
//!
//! A read that misses and then fills the cache races an invalidation that commits in between (the read
//! saw the old row, the invalidation cleared the cache, the read then puts the old row back). The
//! [`generation`](TtlCache::generation) closes that window: the reader takes it before its query and
//! [`insert`](TtlCache::insert) refuses an entry read under an older generation than the current one.

use hashlink::LruCache;
use std::hash::Hash;
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

/// One remembered value, when it was read and what it weighs (bytes, as the caller counts them).
#[derive(Debug)]
struct Entry<V> {
    value: V,
    read_at: Instant,
    weight_bytes: usize,
}

#[derive(Debug)]
struct Inner<K: Hash + Eq, V> {
    map: LruCache<K, Entry<V>>,
    total_bytes: usize,
    generation: u64,
}

/// See the module docs.
#[derive(Debug)]
pub struct TtlCache<K: Hash + Eq, V> {
    ttl: Duration,
    max_entries: usize,
    max_bytes: usize,
    inner: Mutex<Inner<K, V>>,
}

impl<K: Hash + Eq, V: Clone> TtlCache<K, V> {
    pub fn new(ttl: Duration, max_entries: usize, max_bytes: usize) -> Self {
        Self {
            ttl,
            max_entries,
            max_bytes,
            inner: Mutex::new(Inner {
                map: LruCache::new_unbounded(),
                total_bytes: 0,
                generation: 0,
            }),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner<K, V>> {
        self.inner.lock().unwrap_or_else(PoisonError::into_inner)
    }

    pub fn is_enabled(&self) -> bool {
        !self.ttl.is_zero()
    }

    /// The value read for `key` less than `ttl` before `now`, if there is one.
    pub fn get(&self, key: &K, now: Instant) -> Option<V> {
        self.get_with(key, now, |v| Some(v.clone()))
    }

    /// `f` of the value read for `key` less than `ttl` before `now`, under the lock (so a caller that
    /// needs a part of the value copies only that part).
    pub fn get_with<R>(&self, key: &K, now: Instant, f: impl FnOnce(&V) -> Option<R>) -> Option<R> {
        if !self.is_enabled() {
            return None;
        }
        let mut inner = self.lock();
        let entry = inner.map.get(key)?;
        if now.saturating_duration_since(entry.read_at) < self.ttl {
            return f(&entry.value);
        }
        if let Some(stale) = inner.map.remove(key) {
            inner.total_bytes -= stale.weight_bytes;
        }
        None
    }

    /// What a reader takes before its query and hands to [`insert`](Self::insert).
    pub fn generation(&self) -> u64 {
        self.lock().generation
    }

    /// Remembers `value` (read at `read_at` under `generation`), unless an invalidation came since, the
    /// cache is disabled, or the value alone weighs more than the whole budget. Returns whether it was kept.
    pub fn insert(
        &self,
        key: K,
        value: V,
        weight_bytes: usize,
        generation: u64,
        read_at: Instant,
    ) -> bool {
        if !self.is_enabled() || weight_bytes > self.max_bytes || self.max_entries == 0 {
            return false;
        }
        let mut inner = self.lock();
        if inner.generation != generation {
            return false;
        }
        let entry = Entry {
            value,
            read_at,
            weight_bytes,
        };
        if let Some(old) = inner.map.insert(key, entry) {
            inner.total_bytes -= old.weight_bytes;
        }
        inner.total_bytes += weight_bytes;
        while inner.map.len() > self.max_entries || inner.total_bytes > self.max_bytes {
            match inner.map.remove_lru() {
                Some((_, evicted)) => inner.total_bytes -= evicted.weight_bytes,
                None => break,
            }
        }
        true
    }

    /// Forgets everything and refuses what readers that started before now bring back.
    pub fn clear(&self) {
        let mut inner = self.lock();
        inner.map.clear();
        inner.total_bytes = 0;
        inner.generation = inner.generation.wrapping_add(1);
    }

    /// Entries held, and their total weight in bytes.
    pub fn len_and_bytes(&self) -> (usize, usize) {
        let inner = self.lock();
        (inner.map.len(), inner.total_bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TTL: Duration = Duration::from_secs(5);

    #[test]
    fn answers_until_the_ttl_then_forgets() {
        let cache = TtlCache::new(TTL, 10, 1000);
        let t0 = Instant::now();
        assert!(cache.insert("k", 1, 1, cache.generation(), t0));
        assert_eq!(cache.get(&"k", t0 + Duration::from_millis(4999)), Some(1));
        assert_eq!(cache.get(&"k", t0 + TTL), None);
        assert_eq!(cache.len_and_bytes(), (0, 0), "the stale entry is dropped");
    }

    #[test]
    fn a_zero_ttl_keeps_nothing() {
        let cache = TtlCache::new(Duration::ZERO, 10, 1000);
        let t0 = Instant::now();
        assert!(!cache.insert("k", 1, 1, cache.generation(), t0));
        assert_eq!(cache.get(&"k", t0), None);
    }

    #[test]
    fn the_entry_bound_evicts_the_least_recently_used() {
        let cache = TtlCache::new(TTL, 3, 1000);
        let t0 = Instant::now();
        let g = cache.generation();
        for k in ["a", "b", "c"] {
            cache.insert(k, k.len(), 1, g, t0);
        }
        // "a" used again: "b" is now the least recently used.
        assert!(cache.get(&"a", t0).is_some());
        cache.insert("d", 1, 1, g, t0);
        assert_eq!(cache.len_and_bytes(), (3, 3));
        assert!(cache.get(&"b", t0).is_none());
        for k in ["a", "c", "d"] {
            assert!(cache.get(&k, t0).is_some(), "{k}");
        }
    }

    #[test]
    fn the_byte_bound_evicts_until_the_total_fits() {
        let cache = TtlCache::new(TTL, 100, 10);
        let t0 = Instant::now();
        let g = cache.generation();
        cache.insert(1, (), 4, g, t0);
        cache.insert(2, (), 4, g, t0);
        // 4 + 4 + 7 = 15 > 10: both older entries go (4 + 7 = 11 still exceeds 10 after the first).
        cache.insert(3, (), 7, g, t0);
        assert_eq!(cache.len_and_bytes(), (1, 7));
        // Heavier than the whole budget: refused, nothing evicted.
        assert!(!cache.insert(4, (), 11, g, t0));
        assert_eq!(cache.len_and_bytes(), (1, 7));
        // Replacing an entry counts its new weight only.
        cache.insert(3, (), 2, g, t0);
        assert_eq!(cache.len_and_bytes(), (1, 2));
    }

    #[test]
    fn a_read_from_before_a_clear_is_not_put_back() {
        let cache = TtlCache::new(TTL, 10, 1000);
        let t0 = Instant::now();
        let before = cache.generation();
        cache.insert("k", 1, 1, before, t0);
        cache.clear();
        assert_eq!(cache.get(&"k", t0), None);
        assert!(
            !cache.insert("k", 1, 1, before, t0),
            "read before the clear"
        );
        assert!(cache.insert("k", 2, 1, cache.generation(), t0));
        assert_eq!(cache.get(&"k", t0), Some(2));
    }
}
