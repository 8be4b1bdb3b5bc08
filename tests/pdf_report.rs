//! `spinedose analyze FILE --pdf OUT.pdf`: a real recording, the real binary, the document read back with
//! poppler (text, page images, page size), and the Rust figure format held to the dashboard's.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "support/pdf.rs"]
mod pdf;

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/seatpad_generic_1000Hz_ms2.csv")
}

fn analyze_pdf(out: &Path, extra: &[&str]) -> serde_json::Value {
    let output = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .arg("analyze")
        .arg(fixture())
        .arg("--pdf")
        .arg(out)
        .args(extra)
        .output()
        .expect("the binary runs");
    assert!(
        output.status.success(),
        "exit {:?}: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("the report JSON")
}

#[test]
fn the_cli_pdf_holds_every_headline_figure_and_renders_every_page() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report.pdf");
    let report = analyze_pdf(&out, &[]);
    let text = pdf::assert_reads_right(&out, &report);
    // The content hash is the file's own SHA-256 (possibly broken across lines).
    let sha = hex::encode(Sha256::digest(std::fs::read(fixture()).unwrap()));
    let squeezed: String = text.split_whitespace().collect();
    assert!(
        squeezed.contains(&sha),
        "the file's SHA-256 {sha} is not in the PDF"
    );
    assert!(
        text.contains("seatpad_generic_1000Hz_ms2.csv"),
        "the file name"
    );
    let pages = pdf::assert_pages_not_blank(&out, dir.path());
    assert!(pages.len() >= 3, "{} pages", pages.len());
    assert!(
        pdf::info(&out, "Page size").starts_with("595.276 x 841.89"),
        "A4 by default: {}",
        pdf::info(&out, "Page size")
    );
}

#[test]
fn letter_paper_is_letter_sized() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("letter.pdf");
    let report = analyze_pdf(&out, &["--paper", "letter"]);
    assert_eq!(pdf::info(&out, "Page size"), "612 x 792 pts (letter)");
    pdf::assert_reads_right(&out, &report);
}

#[test]
fn an_unknown_paper_is_refused_with_exit_2() {
    let output = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .arg("analyze")
        .arg(fixture())
        .args(["--pdf", "/dev/null", "--paper", "a5"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("a5"));
}

/// The Rust `num` and `int` print what `static/format.js` prints, value by value (node runs the module).
#[test]
fn figures_are_formatted_as_the_dashboard_formats_them() {
    let values = [
        0.512_345,
        1234.5,
        999_999.0,
        1_234_567.0,
        0.000_123_456,
        0.000_012_345,
        -0.0456,
        1.125,
        2.0,
        0.1,
        99.96,
        9.9996e-5,
        0.0,
        6.75,
        1.0005,
        123.45,
        0.3535,
        -2_500_000.0,
        45.0,
        7_161.458_33,
    ];
    let module = Path::new(env!("CARGO_MANIFEST_DIR")).join("static/format.js");
    let script = format!(
        "import({:?}).then(m => {{ for (const v of {}) console.log(m.num(v) + '\\t' + m.int(v)); }})",
        format!("file://{}", module.display()),
        serde_json::to_string(&values).unwrap()
    );
    let out = Command::new("node")
        .args(["--input-type=module", "-e", &script])
        .output()
        .expect("node runs (the dashboard's tests need it too)");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(str::to_owned)
        .collect();
    assert_eq!(lines.len(), values.len());
    for (v, js) in values.iter().zip(&lines) {
        let rust = format!(
            "{}\t{}",
            spinedose::pdf::format::num(*v),
            spinedose::pdf::format::int(*v)
        );
        assert_eq!(&rust, js, "value {v}");
    }
}
