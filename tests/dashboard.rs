//! The dashboard in a real browser: starts the real `spinedose serve` on port 0 with a fresh data
//! directory, then runs `tests/browser/dashboard.mjs` (Debian's headless Chromium driven by
//! playwright-core), which signs in, uploads the example recording, waits for the result and checks
//! the cards, tables and plots against the API's own report, submits a second assessment with non-default
//! options, opens a recording with floor and head channels and runs a what-if from its result page, and
//! runs axe-core (WCAG 2 A/AA) on every view it visits, failing on any violation. Screenshots
//! land in `tests/artifacts/`.
//!
//! A second test runs the page's formatting helpers under `node --test`.
//!
//! Needs `/usr/bin/chromium` (or `$CHROMIUM`) and `tests/browser/node_modules` (playwright-core, axe-core);
//! `scripts/install-test-deps.sh` installs them.

#[path = "support/channels.rs"]
mod channels_data;

use spinedose_core::head_validation::predicted_head_z_ms2;
use spinedose_core::spine::SpineOptions;
use spinedose_core::{BodyMass, SampleRate};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

/// How long the server may take to print its address (a guard against a hung start, not a measurement).
const START_GUARD: Duration = Duration::from_secs(60);

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The server process, killed when the test ends however it ends.
struct Server {
    child: Child,
    base_url: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The address in a line such as `listening on http://127.0.0.1:40123` (plain or inside a JSON log line).
fn listening_url(line: &str) -> Option<String> {
    let start = line.find("listening on http://")? + "listening on ".len();
    let url: String = line[start..]
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != '"' && *c != '\'' && *c != ',')
        .collect();
    Some(url.trim_end_matches('/').to_owned())
}

fn start_server(data_dir: &Path) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args(["serve", "--bind", "127.0.0.1:0", "--data-dir"])
        .arg(data_dir)
        .env("RUST_LOG", "warn")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("the spinedose binary starts");
    let stdout = child.stdout.take().expect("stdout is piped");
    let (tx, rx) = mpsc::channel();
    // Keep draining stdout after the address line so the server never blocks on a full pipe.
    thread::spawn(move || {
        let mut sent = false;
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            println!("[server] {line}");
            if !sent && let Some(url) = listening_url(&line) {
                let _ = tx.send(url);
                sent = true;
            }
        }
    });
    let mut server = Server {
        child,
        base_url: String::new(),
    };
    match rx.recv_timeout(START_GUARD) {
        Ok(url) => server.base_url = url,
        Err(_) => {
            let status = server.child.try_wait().ok().flatten();
            panic!(
                "spinedose serve printed no `listening on http://ADDR` line on stdout (exit status: {status:?})"
            );
        }
    }
    server
}

/// `<data dir>/initial-api-key`, which the server writes on first start with an empty database.
fn initial_key(data_dir: &Path) -> String {
    let path = data_dir.join("initial-api-key");
    let deadline = Instant::now() + START_GUARD;
    loop {
        if let Ok(text) = std::fs::read_to_string(&path) {
            let key = text.trim().to_owned();
            if !key.is_empty() {
                return key;
            }
        }
        assert!(
            Instant::now() < deadline,
            "the server wrote no key to {}",
            path.display()
        );
        thread::sleep(Duration::from_millis(50));
    }
}

fn require_browser_tools() -> PathBuf {
    let chromium = std::env::var_os("CHROMIUM")
        .map_or_else(|| PathBuf::from("/usr/bin/chromium"), PathBuf::from);
    assert!(
        chromium.exists(),
        "{} is missing: the dashboard test needs Debian's chromium. Run `bash scripts/install-test-deps.sh` \
         (apt-get install chromium), or set CHROMIUM to a Chromium binary.",
        chromium.display()
    );
    for module in ["playwright-core", "axe-core"] {
        let module = repo().join("tests/browser/node_modules").join(module);
        assert!(
            module.exists(),
            "{} is missing: run `bash scripts/install-test-deps.sh` (npm ci --prefix tests/browser).",
            module.display()
        );
    }
    let node = Command::new("node").arg("--version").output();
    assert!(
        node.as_ref().is_ok_and(|out| out.status.success()),
        "`node` is not on PATH: the dashboard test runs playwright-core with Node.js."
    );
    chromium
}

#[test]
fn dashboard_signs_in_uploads_and_shows_the_report_in_chromium() {
    let chromium = require_browser_tools();
    let data_dir = tempfile::tempdir().expect("a temporary data directory");
    let server = start_server(data_dir.path());
    let key = initial_key(data_dir.path());
    let fixture = repo().join("tests/fixtures/seatpad_generic_1000Hz_ms2.csv");
    let artifacts = repo().join("tests/artifacts");
    // A minute with floor and head channels (tests/support/channels.rs): the result page's seat
    // isolation, head validation and what-if.
    let m = channels_data::measurement(60.0, 200.0, 2.0, 0.3, 0.05, true, |seat, hz| {
        predicted_head_z_ms2(
            seat,
            SampleRate::new(hz).expect("a rate"),
            BodyMass::default(),
            &SpineOptions::default(),
        )
        .expect("the model runs")
    });
    let channels = data_dir.path().join("channels.csv");
    std::fs::write(&channels, m.csv(true, true)).expect("the channels file is written");

    let status = Command::new("node")
        .arg(repo().join("tests/browser/dashboard.mjs"))
        .arg(format!("{}/", server.base_url))
        .arg(&key)
        .arg(&fixture)
        .arg(&artifacts)
        .arg(&channels)
        .env("CHROMIUM", &chromium)
        .stdin(Stdio::null())
        .status()
        .expect("node runs tests/browser/dashboard.mjs");
    assert!(
        status.success(),
        "the browser test failed ({status}); its checks are printed above, screenshots (if it got that far) are in {}",
        artifacts.display()
    );
}

#[test]
fn dashboard_formatting_helpers_pass_their_node_tests() {
    let status = Command::new("node")
        .arg("--test")
        .arg(repo().join("tests/browser/format.test.mjs"))
        .stdin(Stdio::null())
        .status()
        .expect("`node` runs (the dashboard tests need Node.js on PATH)");
    assert!(
        status.success(),
        "node --test tests/browser/format.test.mjs failed ({status})"
    );
}

#[test]
fn the_listening_line_is_read_plain_or_from_a_json_log() {
    assert_eq!(
        listening_url("listening on http://127.0.0.1:40123").as_deref(),
        Some("http://127.0.0.1:40123")
    );
    assert_eq!(
        listening_url(
            r#"{"level":"INFO","message":"listening on http://127.0.0.1:5/","target":"x"}"#
        )
        .as_deref(),
        Some("http://127.0.0.1:5")
    );
    assert_eq!(listening_url("starting"), None);
}
