use clap::Parser;
use std::process::ExitCode;

/// mimalloc for the service's many small per-request blocks on both cores (Cargo.toml says why).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    spinedose::cli::run(spinedose::cli::Cli::parse())
}
