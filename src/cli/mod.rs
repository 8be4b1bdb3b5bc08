//! The command line: `serve` (the service), `analyze` (one file, the report on stdout), `openapi` (the
//! API description as YAML), `keys` (API key administration), `tenants` (per-tenant limits).

use crate::config::{ServeConfig, StoreArgs, TenantDefaults};
use crate::ids::KeyId;
use crate::startup::{Application, shutdown_signal};
use crate::store::audit::AuditAction;
use crate::store::blobs::BlobStore;
use crate::store::copy::copy_store;
use crate::store::{DatabaseUrl, Store};
use clap::{Parser, Subcommand};
use std::process::ExitCode;
use std::time::Duration;

/// `spinedose tenants set-limits | show`.
pub mod tenants;

#[derive(Parser, Debug)]
#[command(
    name = "spinedose",
    version,
    about = "Lower-back risk from seat shock and vibration"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run the HTTP service.
    Serve(ServeConfig),
    /// Assess one recording file and print the report (JSON).
    Analyze(crate::analyze::AnalyzeArgs),
    /// Assess one recording as measured and under a scenario (a suspension seat driven by the floor
    /// channel, another daily duration or body mass) and print the comparison (JSON).
    #[command(name = "what-if")]
    WhatIf(crate::what_if_cli::WhatIfArgs),
    /// Print the OpenAPI document (YAML).
    Openapi,
    /// Print the built-in ISO 2631-5:2018 constants as JSON (edit a copy, pass it with
    /// `--iso2631-5-2018-constants`).
    #[command(name = "constants-2018")]
    Constants2018,
    /// Move an installation between stores.
    Store {
        #[command(subcommand)]
        command: StoreCommand,
    },
    /// Write a consistent copy of the embedded SQLite database to a new file, while the server runs
    /// (`VACUUM INTO`). The samples are not in it: copy the blob directory after it (see docs/operations.md, Backups).
    Backup {
        /// The store, as for `serve`.
        #[command(flatten)]
        store: StoreArgs,
        /// The new backup file (must not exist).
        #[arg(long, value_name = "FILE")]
        to: std::path::PathBuf,
    },
    /// Put a backup made by `spinedose backup` in place of the embedded database. Stop the server first
    /// (refused while any process holds the database open); checks the file is a spinedose database whose
    /// migrations this binary knows.
    Restore {
        /// The store, as for `serve`.
        #[command(flatten)]
        store: StoreArgs,
        /// The backup file.
        #[arg(long, value_name = "FILE")]
        from: std::path::PathBuf,
        /// Replace an existing database.
        #[arg(long)]
        force: bool,
    },
    /// Manage API keys.
    Keys {
        /// The store, as for `serve`.
        #[command(flatten)]
        store: StoreArgs,
        #[command(subcommand)]
        command: KeysCommand,
    },
    /// Per-tenant limits: request rate, queued assessments, stored bytes (docs/integrator-guide.md, Tenant limits).
    Tenants {
        /// The store, as for `serve`.
        #[command(flatten)]
        store: StoreArgs,
        /// The defaults, as for `serve` (what `show` reports for a tenant without its own).
        #[command(flatten)]
        defaults: TenantDefaults,
        #[command(subcommand)]
        command: crate::cli::tenants::TenantsCommand,
    },
}

#[derive(Subcommand, Debug)]
pub enum StoreCommand {
    /// Copy a whole installation (tenants, hashed keys, recordings with their samples, assessments, jobs,
    /// results) into another store, e.g. the embedded SQLite default into PostgreSQL + an object store.
    /// Resumable (run it again after an interruption: what is there is skipped) and verified (every blob
    /// read back against its chunk checksums, row counts compared). Stop the service first.
    Copy {
        /// The source database (`sqlite://PATH` or `postgres://…`).
        #[arg(long, value_name = "URL")]
        from: DatabaseUrl,
        /// The target database; migrated when new.
        #[arg(long, value_name = "URL")]
        to: DatabaseUrl,
        /// The source's blob store (default for SQLite: `blobs` beside the database file).
        #[arg(long, value_name = "URL")]
        blobs_from: Option<String>,
        /// The target's blob store (`file:///DIR` or `s3://BUCKET/PREFIX`; default for SQLite: `blobs`
        /// beside the database file; required for PostgreSQL).
        #[arg(long, value_name = "URL")]
        blobs_to: Option<String>,
    },
}

#[derive(Subcommand, Debug)]
pub enum KeysCommand {
    /// Create a key; prints the key alone on stdout (it is not shown again).
    Create {
        #[arg(long, default_value = "default")]
        tenant: String,
    },
    /// List keys (id, tenant, prefix, created, revoked).
    List,
    /// Revoke a key by id.
    Revoke { id: String },
}

fn runtime() -> Result<tokio::runtime::Runtime, ExitCode> {
    tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| {
            eprintln!("error: cannot start the async runtime: {e}");
            ExitCode::FAILURE
        })
}

pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Analyze(args) => crate::analyze::run(args),
        Command::WhatIf(args) => crate::what_if_cli::run(args),
        Command::Openapi => match crate::http::openapi::openapi_yaml() {
            Ok(yaml) => {
                print!("{yaml}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Command::Constants2018 => match crate::constants::default_2018_json() {
            Ok(json) => {
                println!("{json}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Command::Serve(config) => {
            crate::telemetry::init_logs();
            let rt = match runtime() {
                Ok(rt) => rt,
                Err(code) => return code,
            };
            let code = rt.block_on(serve(config));
            // A computation still running after the grace period is abandoned (its job was released).
            rt.shutdown_timeout(Duration::from_secs(1));
            code
        }
        Command::Store { command } => {
            let rt = match runtime() {
                Ok(rt) => rt,
                Err(code) => return code,
            };
            rt.block_on(store_command(command))
        }
        Command::Backup { store, to } => {
            let rt = match runtime() {
                Ok(rt) => rt,
                Err(code) => return code,
            };
            rt.block_on(backup_command(&store, Backup::To(to)))
        }
        Command::Restore { store, from, force } => {
            let rt = match runtime() {
                Ok(rt) => rt,
                Err(code) => return code,
            };
            rt.block_on(backup_command(&store, Backup::From { from, force }))
        }
        Command::Keys { store, command } => {
            let rt = match runtime() {
                Ok(rt) => rt,
                Err(code) => return code,
            };
            rt.block_on(keys(store, command))
        }
        Command::Tenants {
            store,
            defaults,
            command,
        } => {
            let rt = match runtime() {
                Ok(rt) => rt,
                Err(code) => return code,
            };
            rt.block_on(tenants::run(store, defaults, command))
        }
    }
}

async fn serve(config: ServeConfig) -> ExitCode {
    let data_dir = config.store.data_dir.clone();
    let app = match Application::build(config).await {
        Ok(app) => app,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if let Some(key) = app.initial_key() {
        println!(
            "initial API key for tenant default (also written to {}): {key}",
            data_dir.join("initial-api-key").display()
        );
    }
    println!("listening on http://{}", app.addr());
    tracing::info!(addr = %app.addr(), "listening on http://{}", app.addr());
    match app.run_until_stopped(shutdown_signal()).await {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The blob store that goes with a database when none is named: `blobs` beside a SQLite file.
fn default_blobs(db: &DatabaseUrl, flag: &str) -> Result<String, String> {
    match db {
        DatabaseUrl::Sqlite(path) => {
            let dir = path.parent().unwrap_or_else(|| std::path::Path::new("."));
            Ok(BlobStore::default_url(dir))
        }
        DatabaseUrl::Postgres(_) => Err(format!("{flag} is required with a PostgreSQL database")),
    }
}

async fn store_command(command: StoreCommand) -> ExitCode {
    let StoreCommand::Copy {
        from,
        to,
        blobs_from,
        blobs_to,
    } = command;
    let blobs = blobs_from
        .map_or_else(|| default_blobs(&from, "--blobs-from"), Ok)
        .and_then(|f| {
            Ok((
                f,
                blobs_to.map_or_else(|| default_blobs(&to, "--blobs-to"), Ok)?,
            ))
        });
    let (blobs_from, blobs_to) = match blobs {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if from == to && blobs_from == blobs_to {
        eprintln!("error: --from and --to name the same store");
        return ExitCode::FAILURE;
    }
    let opened = async {
        let source = Store::open(&from, &blobs_from).await?;
        let target = Store::open(&to, &blobs_to).await?;
        Ok::<_, crate::store::StoreError>((source, target))
    };
    let (source, target) = match opened.await {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    eprintln!(
        "copying {from} ({}) into {to} ({})",
        source.blobs().describe(),
        target.blobs().describe()
    );
    let copied = copy_store(&source, &target, |line| eprintln!("  {line}")).await;
    source.close().await;
    target.close().await;
    match copied {
        Ok(report) => {
            eprintln!(
                "copied {} keys, {} operators, {} webhooks and tenant limits, {} recordings ({} samples; {} already there), {} assessments ({} already there)",
                report.keys_copied,
                report.operators_copied,
                report.settings_copied,
                report.recordings_copied,
                report.samples_copied,
                report.recordings_skipped,
                report.assessments_copied,
                report.assessments_skipped
            );
            println!("table\tsource\ttarget");
            for (table, s, t) in &report.counts {
                println!("{table}\t{s}\t{t}");
            }
            let short = report.short_tables();
            if short.is_empty() {
                eprintln!("verified: every blob against its checksums, every table's row count");
                ExitCode::SUCCESS
            } else {
                eprintln!(
                    "error: the target holds fewer rows than the source in {}",
                    short.join(", ")
                );
                ExitCode::FAILURE
            }
        }
        Err(e) => {
            eprintln!("error: {e} (run the same command again to resume)");
            ExitCode::FAILURE
        }
    }
}

enum Backup {
    To(std::path::PathBuf),
    From {
        from: std::path::PathBuf,
        force: bool,
    },
}

async fn backup_command(store: &StoreArgs, what: Backup) -> ExitCode {
    use crate::store::backup;
    let DatabaseUrl::Sqlite(db) = store.database() else {
        eprintln!(
            "error: backup and restore are for the embedded SQLite database; back PostgreSQL up with pg_dump"
        );
        return ExitCode::FAILURE;
    };
    let (done, verb) = match &what {
        Backup::To(to) => (backup::backup(&db, to).await, "backed up"),
        Backup::From { from, force } => (backup::restore(from, &db, *force).await, "restored"),
    };
    match done {
        Ok(s) => {
            eprintln!(
                "{verb} {} ({} recordings, {} assessments, migration {}); the blob store {} is not in it",
                db.display(),
                s.recordings,
                s.assessments,
                s.migration,
                store.blob_store_url()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Revokes the key `id` and records it in its tenant's audit trail; false when no active key has the id.
async fn revoke(store: &Store, id: &str) -> Result<bool, crate::store::StoreError> {
    let Ok(key_id) = id.parse::<KeyId>() else {
        eprintln!("error: no active key with id {id}");
        return Ok(false);
    };
    let tenant = store
        .list_keys()
        .await?
        .into_iter()
        .find(|k| k.id == key_id)
        .map(|k| k.tenant);
    let revoked = store.revoke_key(&key_id).await?;
    match (revoked, tenant) {
        (true, Some(tenant)) => {
            store
                .record_audit(&tenant, None, AuditAction::KeyRevoked, key_id.as_str())
                .await?;
            eprintln!("revoked {id}");
            Ok(true)
        }
        _ => {
            eprintln!("error: no active key with id {id}");
            Ok(false)
        }
    }
}

async fn keys(store: StoreArgs, command: KeysCommand) -> ExitCode {
    let store = match store.open().await {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let result = match command {
        KeysCommand::Create { tenant } => match store.create_key(&tenant).await {
            Ok((info, key)) => {
                eprintln!("created key {} for tenant {}", info.id, info.tenant);
                println!("{key}");
                store
                    .record_audit(
                        &info.tenant,
                        None,
                        AuditAction::KeyCreated,
                        info.id.as_str(),
                    )
                    .await
                    .map(|()| true)
            }
            Err(e) => Err(e),
        },
        KeysCommand::List => store.list_keys().await.map(|keys| {
            for k in keys {
                println!(
                    "{}\t{}\t{}…\t{}\t{}",
                    k.id,
                    k.tenant,
                    k.prefix,
                    k.created_at,
                    k.revoked_at
                        .map_or_else(|| "active".to_owned(), |t| t.to_string())
                );
            }
            true
        }),
        KeysCommand::Revoke { id } => revoke(&store, &id).await,
    };
    store.close().await;
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
