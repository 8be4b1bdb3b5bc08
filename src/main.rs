use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Lower-back risk from seat shock and vibration (ISO 2631-5, ISO 2631-1, a 4-body spine model, the Ayari IRF).
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Assess one recording and print the report JSON.
    Analyze(spinedose::analyze::AnalyzeArgs),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Analyze(args) => spinedose::analyze::run(args),
    }
}
