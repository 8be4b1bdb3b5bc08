use clap::Parser;
use std::process::ExitCode;

/// mimalloc for the service's many small per-request blocks on both cores (Cargo.toml says why).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// `mi_option_purge_delay` in mimalloc.h's `mi_option_e` (15 in its v2 and v3 headers; the crate names no
/// constant for it).
const MI_OPTION_PURGE_DELAY: libmimalloc_sys::mi_option_t = 15;

fn main() -> ExitCode {
    // Freed pages go back to the system at once, not after mimalloc's default 10 ms that only pass on a
    // later allocation: without it an idle server kept an 8-hour upload's 450 MiB (70 MiB with it, 44 MiB
    // with glibc's malloc), and a cached GET loses none of mimalloc's gain.
    // SAFETY: sets one option's value; mimalloc reads its options atomically, from any thread.
    unsafe { libmimalloc_sys::mi_option_set(MI_OPTION_PURGE_DELAY, 0) };
    spinedose::cli::run(spinedose::cli::Cli::parse())
}
