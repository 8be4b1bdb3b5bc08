//! Recognising a write that failed for lack of space, wherever it failed: the blob store's file writes
//! (ENOSPC, EFBIG past a file-size limit, EDQUOT past a quota), SQLite (`SQLITE_FULL`), PostgreSQL
//! (`53100 disk_full`). The HTTP layer answers those 507 `insufficient_storage`: the client may retry once
//! space is freed, and nothing stored before was touched (the failed write's transaction rolled back, its
//! half-written blob is swept as an orphan).

use super::StoreError;
use std::error::Error;

/// errno values meaning "no room": ENOSPC, EFBIG, EDQUOT (Linux numbering; others compare the kind).
const FULL_ERRNOS: [i32; 3] = [28, 27, 122];

fn io_is_full(e: &std::io::Error) -> bool {
    matches!(
        e.kind(),
        std::io::ErrorKind::StorageFull
            | std::io::ErrorKind::FileTooLarge
            | std::io::ErrorKind::QuotaExceeded
    ) || e.raw_os_error().is_some_and(|n| FULL_ERRNOS.contains(&n))
}

fn db_is_full(e: &(dyn sqlx::error::DatabaseError + 'static)) -> bool {
    // SQLite's primary code is the low byte of an extended one; PostgreSQL's SQLSTATE class 53.
    match e.code().as_deref() {
        Some("53100") => true,
        Some(code) => code.parse::<i32>().is_ok_and(|n| n & 0xff == 13),
        None => false,
    }
}

impl StoreError {
    /// The write failed because a disk, a file-size limit or a quota is full.
    pub fn is_storage_full(&self) -> bool {
        let mut current: Option<&(dyn Error + 'static)> = Some(self);
        while let Some(e) = current {
            if let Some(io) = e.downcast_ref::<std::io::Error>()
                && io_is_full(io)
            {
                return true;
            }
            if let Some(sqlx::Error::Database(db)) = e.downcast_ref::<sqlx::Error>()
                && db_is_full(db.as_ref())
            {
                return true;
            }
            if let Some(sqlx::Error::Io(io)) = e.downcast_ref::<sqlx::Error>()
                && io_is_full(io)
            {
                return true;
            }
            current = e.source();
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::blobs::BlobError;

    #[test]
    fn a_full_disk_is_recognised_through_the_error_chain() {
        let full = |errno| {
            StoreError::Blob(BlobError::Io {
                path: "/x".into(),
                source: std::io::Error::from_raw_os_error(errno),
            })
        };
        assert!(full(28).is_storage_full(), "ENOSPC");
        assert!(full(27).is_storage_full(), "EFBIG");
        assert!(!full(13).is_storage_full(), "EACCES is not a full disk");
        assert!(!StoreError::Corrupt("x".into()).is_storage_full());
        let wrapped = StoreError::Db(sqlx::Error::Io(std::io::Error::from_raw_os_error(28)));
        assert!(wrapped.is_storage_full());
    }
}
