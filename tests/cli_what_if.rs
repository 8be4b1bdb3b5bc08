//! `spinedose what-if FILE` and `analyze` on a recording with floor and head channels, through the real
//! binary. Known answers: the suspension's closed form (tests/support/channels.rs) and the exposure laws.

use std::process::{Command, Output};

#[path = "support/channels.rs"]
mod channels_data;
use channels_data::{suspension_modulus, weighted_rms_closed_form};
use spinedose_core::head_validation::predicted_head_z_ms2;
use spinedose_core::spine::SpineOptions;
use spinedose_core::{BodyMass, SampleRate};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args(args)
        .output()
        .expect("the spinedose binary runs")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON document on stdout")
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number, got {v}"))
}

#[test]
fn what_if_prints_the_comparison_and_analyze_the_channel_sections() {
    let m = channels_data::measurement(60.0, 200.0, 2.0, 0.3, 0.05, false, |seat, hz| {
        predicted_head_z_ms2(
            seat,
            SampleRate::new(hz).unwrap(),
            BodyMass::default(),
            &SpineOptions::default(),
        )
        .unwrap()
    });
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("day.csv");
    std::fs::write(&path, m.csv(true, true)).unwrap();
    let file = path.display().to_string();

    let report = json(&run(&["analyze", &file]));
    let seat_value = f(&report["seat_isolation"]["seat_value_percent"]);
    let want = 100.0 * weighted_rms_closed_form(&m.tones_hz, |f| suspension_modulus(f, 2.0, 0.3))
        / weighted_rms_closed_form(&m.tones_hz, |_| 1.0);
    assert!(
        (seat_value - want).abs() / want < 0.03,
        "{seat_value} vs {want}"
    );
    assert!(f(&report["validation"]["head_z"]["correlation"]) > 0.99);

    let soft = json(&run(&[
        "what-if",
        &file,
        "--suspension-hz",
        "1.0",
        "--suspension-damping",
        "0.4",
    ]));
    assert!(
        soft["scenario"].as_str().unwrap().contains("suspension"),
        "{soft}"
    );
    assert!(f(&soft["a8_ms2"]["change_percent"]) < -10.0, "{soft}");

    let half = json(&run(&[
        "what-if",
        &file,
        "--scenario-daily-exposure-h",
        "4",
    ]));
    let want = 100.0 * (0.5f64.powf(0.5) - 1.0);
    assert!(
        (f(&half["a8_ms2"]["change_percent"]) - want).abs() < 1e-6,
        "{half}"
    );

    // No scenario, or a bad one: exit 2 with one line naming it.
    let out = run(&["what-if", &file]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no scenario"));
    let out = run(&[
        "what-if",
        &file,
        "--suspension-hz",
        "2",
        "--suspension-damping=-1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--suspension-hz"));

    // Without a floor channel the seat scenario is refused, naming the channel.
    let seat_only = dir.path().join("seat.csv");
    std::fs::write(&seat_only, m.csv(false, false)).unwrap();
    let out = run(&[
        "what-if",
        &seat_only.display().to_string(),
        "--suspension-hz",
        "1.5",
        "--suspension-damping",
        "0.3",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("floor_z"));
}
