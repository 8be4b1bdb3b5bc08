use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    spinedose::cli::run(spinedose::cli::Cli::parse())
}
