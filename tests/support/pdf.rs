//! Reading a PDF report as a person would: its text through `pdftotext`, its pages as images through
//! `pdftoppm`, its page size through `pdfinfo` (Debian's poppler-utils, installed by
//! `scripts/install-test-deps.sh`).

#![allow(dead_code)]

use spinedose::pdf::format::num;
use std::path::Path;
use std::process::Command;

fn run(program: &str, args: &[&str]) -> String {
    let out = Command::new(program)
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!("{program} runs (scripts/install-test-deps.sh installs poppler-utils): {e}")
        });
    assert!(
        out.status.success(),
        "{program} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// The document's text, whitespace runs collapsed to one space.
pub fn text(pdf: &Path) -> String {
    let raw = run("pdftotext", &[pdf.to_str().unwrap(), "-"]);
    raw.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `pdfinfo`'s field `name` ("Pages", "Page size").
pub fn info(pdf: &Path, name: &str) -> String {
    let out = run("pdfinfo", &[pdf.to_str().unwrap()]);
    out.lines()
        .find_map(|l| l.strip_prefix(&format!("{name}:")))
        .unwrap_or_else(|| panic!("pdfinfo has no {name}: {out}"))
        .trim()
        .to_owned()
}

/// The headline figures of a report JSON as the PDF must print them: `value unit` (the dashboard's
/// cards: three significant figures).
pub fn headline_strings(report: &serde_json::Value) -> Vec<String> {
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or_else(|| panic!("a number: {v}"));
    let figure = |v: f64, unit: &str| {
        if unit.is_empty() {
            num(v)
        } else {
            format!("{} {unit}", num(v))
        }
    };
    vec![
        figure(f(&report["iso2631_5"]["s_ed_mpa"]), "MPa"),
        figure(f(&report["iso2631_5"]["r"]), ""),
        figure(f(&report["iso2631_5_2018"]["s_d_mpa"]), "MPa"),
        figure(f(&report["iso2631_5_2018"]["r"]), ""),
        figure(f(&report["iso2631_5_2018"]["p_injury"]) * 100.0, "%"),
        figure(f(&report["iso2631_1"]["a8_ms2"]), "m/s²"),
        figure(f(&report["iso2631_1"]["vdv_daily_ms175"]), "m/s¹·⁷⁵"),
        figure(f(&report["spine"]["l5s1_force_n"]["max"]), "N"),
        figure(f(&report["irf"]["model"]["max_percent"]), "%"),
    ]
}

/// Asserts the headline figures, the page numbers and the version are in the PDF's text; returns the text.
pub fn assert_reads_right(pdf: &Path, report: &serde_json::Value) -> String {
    let text = text(pdf);
    for figure in headline_strings(report) {
        assert!(
            text.contains(&format!(" {figure}")),
            "{figure:?} not in the PDF's text: {text}"
        );
    }
    let pages: usize = info(pdf, "Pages").parse().expect("a page count");
    assert!(pages >= 2, "{pages} pages");
    for n in [1, pages] {
        assert!(
            text.contains(&format!("Page {n} of {pages}")),
            "page {n} of {pages} not numbered"
        );
    }
    let software = report["software"].as_str().expect("software");
    assert!(text.contains(software), "{software} not in the text");
    for heading in [
        "Recording",
        "Exposure and subject",
        "Headline figures",
        "Plots",
        "Conventions and methods",
    ] {
        assert!(text.contains(heading), "no {heading:?} section");
    }
    text
}

/// Renders every page at 40 dpi and asserts each has ink: at least 1 % of its pixels not near-white.
/// Returns the page images' paths (kept in `dir`).
pub fn assert_pages_not_blank(pdf: &Path, dir: &Path) -> Vec<std::path::PathBuf> {
    let prefix = dir.join("page");
    run(
        "pdftoppm",
        &[
            "-r",
            "40",
            "-png",
            pdf.to_str().unwrap(),
            prefix.to_str().unwrap(),
        ],
    );
    let mut pages: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("page") && n.ends_with(".png"))
        })
        .collect();
    pages.sort();
    let count: usize = info(pdf, "Pages").parse().unwrap();
    assert_eq!(pages.len(), count, "one image per page");
    for page in &pages {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(page).unwrap()));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
        let frame = reader.next_frame(&mut buf).expect("a frame");
        let channels = frame.color_type.samples();
        let pixels = &buf[..frame.buffer_size()];
        let total = pixels.len() / channels;
        let inked = pixels
            .chunks(channels)
            .filter(|p| p.iter().take(3).any(|&c| c < 200))
            .count();
        assert!(
            inked * 100 >= total,
            "{}: only {inked} of {total} pixels are not white",
            page.display()
        );
    }
    pages
}
