//! The command line: `serve` (the service), `analyze` (one file, the report on stdout), `openapi` (the
//! API description as YAML), `keys` (API key administration).

use crate::config::ServeConfig;
use crate::startup::{Application, shutdown_signal};
use crate::store::Store;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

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
    /// Print the OpenAPI document (YAML).
    Openapi,
    /// Print the built-in ISO 2631-5:2018 constants as JSON (edit a copy, pass it with
    /// `--iso2631-5-2018-constants`).
    #[command(name = "constants-2018")]
    Constants2018,
    /// Manage API keys.
    Keys {
        /// Directory holding the database (as for `serve`).
        #[arg(
            long,
            env = "SPINEDOSE_DATA_DIR",
            default_value = "./data",
            global = true
        )]
        data_dir: PathBuf,
        #[command(subcommand)]
        command: KeysCommand,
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
        Command::Keys { data_dir, command } => {
            let rt = match runtime() {
                Ok(rt) => rt,
                Err(code) => return code,
            };
            rt.block_on(keys(data_dir, command))
        }
    }
}

async fn serve(config: ServeConfig) -> ExitCode {
    let data_dir = config.data_dir.clone();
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

async fn keys(data_dir: PathBuf, command: KeysCommand) -> ExitCode {
    let store = match Store::open(&data_dir).await {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let result = match command {
        KeysCommand::Create { tenant } => store.create_key(&tenant).await.map(|(info, key)| {
            eprintln!("created key {} for tenant {}", info.id, info.tenant);
            println!("{key}");
            true
        }),
        KeysCommand::List => store.list_keys().await.map(|keys| {
            for k in keys {
                println!(
                    "{}\t{}\t{}…\t{}\t{}",
                    k.id,
                    k.tenant,
                    k.prefix,
                    k.created_at,
                    k.revoked_at.as_deref().unwrap_or("active")
                );
            }
            true
        }),
        KeysCommand::Revoke { id } => store.revoke_key(&id).await.inspect(|&revoked| {
            if revoked {
                eprintln!("revoked {id}");
            } else {
                eprintln!("error: no active key with id {id}");
            }
        }),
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
