use clap::Parser;
use std::process::ExitCode;
use std::time::Duration;

/// mimalloc for the service's many small per-request blocks on both cores (Cargo.toml says why).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// How often a server hands freed memory back to the system (see [`purge_while_idle`]).
const PURGE_EVERY: Duration = Duration::from_secs(1);

fn main() -> ExitCode {
    let cli = spinedose::cli::Cli::parse();
    if matches!(cli.command, spinedose::cli::Command::Serve(_)) {
        purge_while_idle();
    }
    spinedose::cli::run(cli)
}

/// mimalloc keeps freed pages for its purge delay (1 s) and purges them only from a later allocation
/// call, so an idle server would keep an 8-hour upload's 450 MiB. A thread of its own asks every second
/// for the expired ones: after an 8-hour upload and its job the idle server is back at about 90 MiB
/// within three seconds, while pages freed and reused within a second (a request's, a job's buffers) stay
/// mapped. Returning every page at once (purge delay 0) did the same for the idle server but made each
/// fresh block a page fault, which costs 0.75 s per GiB on this kind of VM (12 % of an upload's CPU).
fn purge_while_idle() {
    let spawned = std::thread::Builder::new()
        .name("spinedose-purge".into())
        .spawn(|| {
            // mimalloc collects through the calling thread's heap: one allocation sets it up.
            let _warm = std::hint::black_box(vec![0u8; 64]);
            loop {
                std::thread::sleep(PURGE_EVERY);
                // SAFETY: mi_collect takes no pointer and may be called from any thread.
                unsafe { libmimalloc_sys::mi_collect(false) };
            }
        });
    if let Err(e) = spawned {
        eprintln!(
            "warning: no memory purge thread ({e}); freed memory returns to the system later"
        );
    }
}
