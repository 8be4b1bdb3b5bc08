//! How many uploads a node takes at once, overall and per tenant. An upload holds a decoder thread and a
//! database write while it lasts, so a client that opens many and trickles bytes must not take them all:
//! past its own share a tenant gets 429, past the node's capacity everyone gets 503, both with
//! `Retry-After`, and a slot is given back when its upload's handler ends, however it ends.

use super::error::ApiError;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};

/// The node's upload slots.
#[derive(Debug)]
pub struct UploadSlots {
    max_total: u32,
    max_per_tenant: u32,
    /// Uploads in progress per tenant (no entry: none), and their sum.
    in_progress: Mutex<(HashMap<String, u32>, u32)>,
}

/// One upload's slot; dropping it frees the slot.
#[derive(Debug)]
pub struct UploadSlot {
    slots: Arc<UploadSlots>,
    tenant: String,
}

impl UploadSlots {
    pub fn new(max_total: u32, max_per_tenant: u32) -> Arc<Self> {
        Arc::new(Self {
            max_total: max_total.max(1),
            max_per_tenant: max_per_tenant.max(1),
            in_progress: Mutex::new((HashMap::new(), 0)),
        })
    }

    /// A slot for one upload of `tenant`, or why there is none.
    pub fn acquire(self: &Arc<Self>, tenant: &str) -> Result<UploadSlot, ApiError> {
        let mut guard = self
            .in_progress
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        let (per_tenant, total) = &mut *guard;
        let mine = per_tenant.get(tenant).copied().unwrap_or(0);
        if mine >= self.max_per_tenant {
            return Err(ApiError::TooManyUploads {
                limit: self.max_per_tenant,
            });
        }
        if *total >= self.max_total {
            return Err(ApiError::ServerBusy {
                limit: self.max_total,
            });
        }
        per_tenant.insert(tenant.to_owned(), mine + 1);
        *total += 1;
        Ok(UploadSlot {
            slots: self.clone(),
            tenant: tenant.to_owned(),
        })
    }

    /// Uploads in progress (all tenants).
    pub fn in_progress(&self) -> u32 {
        self.in_progress
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .1
    }
}

impl Drop for UploadSlot {
    fn drop(&mut self) {
        let mut guard = self
            .slots
            .in_progress
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        let (per_tenant, total) = &mut *guard;
        *total = total.saturating_sub(1);
        if let Some(n) = per_tenant.get_mut(&self.tenant) {
            *n = n.saturating_sub(1);
            if *n == 0 {
                per_tenant.remove(&self.tenant);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tenant_gets_its_share_and_the_node_its_capacity() {
        let slots = UploadSlots::new(3, 2);
        let a1 = slots.acquire("a").unwrap();
        let _a2 = slots.acquire("a").unwrap();
        assert!(matches!(
            slots.acquire("a"),
            Err(ApiError::TooManyUploads { limit: 2 })
        ));
        let _b1 = slots.acquire("b").unwrap();
        assert!(matches!(
            slots.acquire("c"),
            Err(ApiError::ServerBusy { limit: 3 })
        ));
        assert_eq!(slots.in_progress(), 3);
        drop(a1);
        assert_eq!(slots.in_progress(), 2);
        let _c1 = slots.acquire("c").unwrap();
        // a is back to one upload, but the node is full again.
        assert!(matches!(
            slots.acquire("a"),
            Err(ApiError::ServerBusy { .. })
        ));
    }
}
