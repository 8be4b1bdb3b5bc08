//! A node's stable identity: the name its workers' leases carry, so that a node restarted after a crash
//! recognises the jobs its previous life held and requeues them at once (instead of after their leases
//! expire). Given with `serve --node-id`, or kept in `<data-dir>/node-id` (created on first start).
//!
//! Two processes sharing a data directory must not share an identity (the second would requeue the
//! first's running jobs): the process holding the identity keeps `<data-dir>/node-id.lock` locked, and a
//! second one that finds it locked takes a fresh identity for its life.

use std::fs::File;
use std::path::{Path, PathBuf};

/// `--node-id`: 1–64 characters of `A–Z a–z 0–9 . _ -`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NodeId(String);

/// Not a valid node id.
#[derive(Debug, thiserror::Error)]
#[error("a node id is 1 to 64 characters of A-Z, a-z, 0-9, '.', '_' and '-'; got {0:?}")]
pub struct InvalidNodeId(String);

impl std::str::FromStr for NodeId {
    type Err = InvalidNodeId;
    fn from_str(s: &str) -> Result<Self, InvalidNodeId> {
        let ok = (1..=64).contains(&s.len())
            && s.bytes()
                .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'-'));
        if ok {
            Ok(Self(s.to_owned()))
        } else {
            Err(InvalidNodeId(s.chars().take(80).collect()))
        }
    }
}

impl NodeId {
    pub fn as_str(&self) -> &str {
        &self.0
    }

    fn random() -> Self {
        Self(uuid::Uuid::new_v4().simple().to_string())
    }
}

/// The identity this process runs under, and the lock that keeps it this process's alone.
#[derive(Debug)]
pub struct NodeIdentity {
    pub id: NodeId,
    /// Whether the jobs this identity holds are a previous life's (false for a fresh identity).
    pub reclaims: bool,
    _lock: Option<File>,
}

/// Reading or creating the identity file failed.
#[derive(Debug, thiserror::Error)]
#[error("node identity {path}: {source}")]
pub struct IdentityError {
    path: PathBuf,
    source: std::io::Error,
}

impl NodeIdentity {
    /// `explicit` when given (the operator vouches that it is unique), else the one kept in `data_dir`.
    pub fn resolve(explicit: Option<&NodeId>, data_dir: &Path) -> Result<Self, IdentityError> {
        if let Some(id) = explicit {
            return Ok(Self {
                id: id.clone(),
                reclaims: true,
                _lock: None,
            });
        }
        let lock_path = data_dir.join("node-id.lock");
        let err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| IdentityError { path, source }
        };
        let lock = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(err(&lock_path))?;
        if lock.try_lock().is_err() {
            let id = NodeId::random();
            tracing::warn!(
                node = id.as_str(),
                "another live process holds this data directory's node identity; running under a fresh one"
            );
            return Ok(Self {
                id,
                reclaims: false,
                _lock: None,
            });
        }
        let path = data_dir.join("node-id");
        let id = match std::fs::read_to_string(&path) {
            Ok(text) => text
                .trim()
                .parse()
                .map_err(|e: InvalidNodeId| IdentityError {
                    path: path.clone(),
                    source: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
                })?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let id = NodeId::random();
                let tmp = data_dir.join("node-id.tmp");
                std::fs::write(&tmp, format!("{}\n", id.as_str())).map_err(err(&tmp))?;
                std::fs::rename(&tmp, &path).map_err(err(&path))?;
                id
            }
            Err(e) => return Err(err(&path)(e)),
        };
        Ok(Self {
            id,
            reclaims: true,
            _lock: Some(lock),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_identity_survives_a_restart_and_is_not_shared_by_two_live_processes() {
        let dir = tempfile::tempdir().unwrap();
        let first = NodeIdentity::resolve(None, dir.path()).unwrap();
        assert!(first.reclaims);
        // While the first holds it, a second process (here: a second open file description) gets a fresh one.
        let second = NodeIdentity::resolve(None, dir.path()).unwrap();
        assert!(!second.reclaims);
        assert_ne!(second.id, first.id);
        let id = first.id.clone();
        drop(first);
        let again = NodeIdentity::resolve(None, dir.path()).unwrap();
        assert_eq!(again.id, id, "the same identity after a restart");
        assert!(again.reclaims);
    }

    #[test]
    fn node_ids_are_checked() {
        assert!("node-1.a_b".parse::<NodeId>().is_ok());
        for bad in ["", "a b", "ä", "x%", &"a".repeat(65)] {
            assert!(bad.parse::<NodeId>().is_err(), "{bad:?}");
        }
    }
}
