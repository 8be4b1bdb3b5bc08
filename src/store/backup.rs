//! `spinedose backup` and `spinedose restore` for the embedded SQLite database.
//!
//! A backup is `VACUUM INTO`: one read transaction of the live database written out as a new, compact
//! database file, so it is a consistent snapshot even while a server writes (WAL readers do not block
//! writers). It holds the state, not the samples: the blob directory is copied after it (blobs are written
//! before the row that refers to them and never changed, so a copy taken after the database backup holds
//! every blob the backup refers to; blobs it holds beyond those are swept as orphans).
//!
//! A restore checks that the file is a sound spinedose database (SQLite's integrity check, the migration
//! table, every applied migration known to this binary with the same checksum), refuses to replace a
//! database that a process holds open (every [`super::sqlite::SqliteDb`] holds a shared lock on
//! `<database>.open-lock` for its life), and replaces the file atomically, dropping the old WAL.

use super::StoreError;
use super::sqlite::{MIGRATOR, open_lock_path};
use sqlx::sqlite::SqliteConnectOptions;
use sqlx::{ConnectOptions, Connection, SqliteConnection};
use std::path::{Path, PathBuf};

/// What went wrong in a backup or restore.
#[derive(Debug, thiserror::Error)]
pub enum BackupError {
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{0} exists; choose a new file")]
    TargetExists(PathBuf),
    #[error("{path} is not a spinedose database: {reason}")]
    NotSpinedose { path: PathBuf, reason: String },
    #[error(
        "{0} is held open by a running spinedose process (serve, keys, store copy); stop it before restoring"
    )]
    InUse(PathBuf),
    #[error("{0} exists; pass --force to replace it")]
    WouldOverwrite(PathBuf),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BackupError + '_ {
    move |source| BackupError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// What a verified database holds.
#[derive(Debug)]
pub struct BackupSummary {
    /// The newest applied migration's version.
    pub migration: i64,
    pub recordings: i64,
    pub assessments: i64,
}

async fn connect(path: &Path, read_only: bool) -> Result<SqliteConnection, StoreError> {
    Ok(SqliteConnectOptions::new()
        .filename(path)
        .read_only(read_only)
        // A backup file is written by no one else: no locks, no WAL of its own.
        .immutable(read_only)
        .busy_timeout(std::time::Duration::from_secs(10))
        .connect()
        .await?)
}

/// Writes a consistent copy of the database at `db` to `to` (a new file), then verifies the copy.
pub async fn backup(db: &Path, to: &Path) -> Result<BackupSummary, BackupError> {
    if to.exists() {
        return Err(BackupError::TargetExists(to.to_path_buf()));
    }
    if !db.exists() {
        return Err(BackupError::NotSpinedose {
            path: db.to_path_buf(),
            reason: "no such file".into(),
        });
    }
    let mut tmp = to.as_os_str().to_owned();
    tmp.push(".partial");
    let tmp = PathBuf::from(tmp);
    let _ = std::fs::remove_file(&tmp);
    let target = tmp.to_str().ok_or_else(|| BackupError::Io {
        path: tmp.clone(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not UTF-8"),
    })?;
    let mut conn = connect(db, false).await?;
    let vacuumed = sqlx::query("VACUUM INTO $1")
        .bind(target)
        .execute(&mut conn)
        .await;
    conn.close().await.map_err(StoreError::Db)?;
    if let Err(e) = vacuumed {
        let _ = std::fs::remove_file(&tmp);
        return Err(StoreError::Db(e).into());
    }
    let summary = match verify(&tmp).await {
        Ok(s) => s,
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
    };
    std::fs::File::open(&tmp)
        .and_then(|f| f.sync_all())
        .map_err(io(&tmp))?;
    std::fs::rename(&tmp, to).map_err(io(to))?;
    Ok(summary)
}

/// The file is a sound SQLite database whose applied migrations are all this binary's.
pub async fn verify(path: &Path) -> Result<BackupSummary, BackupError> {
    let not = |reason: String| BackupError::NotSpinedose {
        path: path.to_path_buf(),
        reason,
    };
    let mut conn = connect(path, true)
        .await
        .map_err(|e| not(format!("cannot open it as SQLite: {e}")))?;
    let checked = async {
        let integrity: String = sqlx::query_scalar("PRAGMA integrity_check")
            .fetch_one(&mut conn)
            .await
            .map_err(|e| not(format!("not a readable SQLite database: {e}")))?;
        if integrity != "ok" {
            return Err(not(format!("integrity check: {integrity}")));
        }
        let applied: Vec<(i64, Vec<u8>, bool)> = sqlx::query_as(
            "SELECT version, checksum, success FROM _sqlx_migrations ORDER BY version",
        )
        .fetch_all(&mut conn)
        .await
        .map_err(|e| not(format!("no migration table: {e}")))?;
        for (version, checksum, success) in &applied {
            let known = MIGRATOR.iter().find(|m| m.version == *version);
            match known {
                None => {
                    return Err(not(format!(
                        "migration {version} is unknown to this binary (a newer version wrote it)"
                    )));
                }
                Some(m) if m.checksum.as_ref() != checksum.as_slice() => {
                    return Err(not(format!(
                        "migration {version} differs from this binary's"
                    )));
                }
                Some(_) if !success => {
                    return Err(not(format!("migration {version} did not complete")));
                }
                Some(_) => {}
            }
        }
        let Some((migration, _, _)) = applied.last() else {
            return Err(not("no migration applied".into()));
        };
        let recordings: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM recordings")
            .fetch_one(&mut conn)
            .await
            .map_err(|e| not(e.to_string()))?;
        let assessments: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM assessments")
            .fetch_one(&mut conn)
            .await
            .map_err(|e| not(e.to_string()))?;
        Ok(BackupSummary {
            migration: *migration,
            recordings,
            assessments,
        })
    }
    .await;
    let _ = conn.close().await;
    checked
}

/// Puts the backup `from` in place of the database at `db` (refused while a process holds `db` open, and
/// when `db` exists unless `force`).
pub async fn restore(from: &Path, db: &Path, force: bool) -> Result<BackupSummary, BackupError> {
    let summary = verify(from).await?;
    if let Some(dir) = db.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
    }
    let lock_path = open_lock_path(db);
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .map_err(io(&lock_path))?;
    if lock.try_lock().is_err() {
        return Err(BackupError::InUse(db.to_path_buf()));
    }
    if db.exists() && !force {
        return Err(BackupError::WouldOverwrite(db.to_path_buf()));
    }
    let with_suffix = |suffix: &str| {
        let mut p = db.as_os_str().to_owned();
        p.push(suffix);
        PathBuf::from(p)
    };
    let tmp = with_suffix(".restoring");
    std::fs::copy(from, &tmp).map_err(io(&tmp))?;
    std::fs::File::open(&tmp)
        .and_then(|f| f.sync_all())
        .map_err(io(&tmp))?;
    // The old database's WAL would be replayed onto the restored file: it goes first.
    for suffix in ["-wal", "-shm"] {
        let p = with_suffix(suffix);
        match std::fs::remove_file(&p) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(&p)(e)),
        }
    }
    std::fs::rename(&tmp, db).map_err(io(db))?;
    drop(lock);
    Ok(summary)
}
