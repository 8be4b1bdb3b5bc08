//! `spinedose analyze FILE`: the whole pipeline on one file, the report JSON on stdout.
//!
//! Exit codes: 0 report printed; 2 the input or an option is wrong (one line on stderr naming the file and,
//! for a bad recording, the line and column); 1 anything else (an I/O failure writing the output).

use clap::Args;
use spinedose_core::assessment::{AssessmentOptions, assess};
use spinedose_core::condition::GravityRemoval;
use spinedose_core::ingest::{AxisMap, Format, IngestOptions, Units, decode};
use spinedose_core::iso2631_1::LimitProfile;
use spinedose_core::spine::{Integrator, SeatContact};
use spinedose_core::{ExposureInput, SampleRate, SubjectInput};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args, Debug, Clone)]
pub struct AnalyzeArgs {
    /// The recording: CSV, JSON or raw f32 little-endian x,y,z ("-" reads standard input).
    pub file: PathBuf,
    /// Input format; inferred from the extension (.csv/.txt, .json, .bin/.raw) or the content when absent.
    #[arg(long, value_name = "csv|json|raw-f32le")]
    pub format: Option<Format>,
    /// Units of the samples; from the header or JSON `units` when absent, else m/s² (with a warning).
    #[arg(long, value_name = "m/s2|g|mg")]
    pub units: Option<Units>,
    /// Sample rate in Hz, for files without a time column and for raw binary.
    #[arg(long, value_name = "HZ")]
    pub sample_rate: Option<f64>,
    /// Map source axes to ISO basicentric axes (x fore-aft, y lateral, z up), with sign flips.
    #[arg(long, value_name = "MAP", default_value = "x=x,y=y,z=z")]
    pub axes: AxisMap,
    /// Interpolate irregular timestamps onto a uniform grid instead of refusing the file.
    #[arg(long)]
    pub resample_irregular: bool,
    /// Remove each axis' whole-record mean (gravity, sensor offsets) before every evaluation, or leave the signal as given.
    #[arg(long, value_name = "mean|none", default_value = "mean")]
    pub gravity_removal: GravityRemoval,
    /// Daily exposure time t_d in hours (ISO 2631-5 D_kd, ISO 2631-1 A(8) and daily VDV).
    #[arg(long, value_name = "HOURS", default_value_t = 8.0)]
    pub daily_exposure_h: f64,
    /// Exposure days per year N (ISO 2631-5 R).
    #[arg(long, value_name = "DAYS", default_value_t = 240.0)]
    pub days_per_year: f64,
    /// Age at the start of exposure b, years (ISO 2631-5 R).
    #[arg(long, value_name = "YEARS", default_value_t = 20.0)]
    pub age_start: f64,
    /// Whole years of exposure n (ISO 2631-5 R).
    #[arg(long, value_name = "YEARS", default_value_t = 45.0)]
    pub exposure_years: f64,
    /// The operator's age for the IRF's σ_u(age), years [default: age-start + exposure-years].
    #[arg(long, value_name = "YEARS")]
    pub age: Option<f64>,
    /// The operator's body mass in kg (scales the spine model).
    #[arg(long, value_name = "KG", default_value_t = 75.0)]
    pub body_mass_kg: f64,
    /// Integrator of the spine model: classical RK4 (sub-stepped to h ≤ 1 ms) or the exact first-order-hold step.
    #[arg(long, value_name = "rk4|exact", default_value = "rk4", value_parser = from_name::<Integrator>)]
    pub integrator: Integrator,
    /// Seat contact of the spine model: linear (may pull; flagged) or compression-only (the occupant lifts off).
    #[arg(long, value_name = "linear|compression-only", default_value = "linear", value_parser = from_name::<SeatContact>)]
    pub seat_contact: SeatContact,
    /// Threshold profile for the daily exposure classes: eu (2002/44/EC) or de (z limit 0.8 m/s²).
    #[arg(long, value_name = "eu|de", default_value = "eu")]
    pub limits: LimitProfile,
    /// Write the full-rate model time series as CSV to this file.
    #[arg(long, value_name = "OUT.csv")]
    pub series: Option<PathBuf>,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
}

/// A failure with the exit code it deserves.
struct Failure {
    code: u8,
    message: String,
}

fn usage(message: String) -> Failure {
    Failure { code: 2, message }
}

pub fn run(args: AnalyzeArgs) -> ExitCode {
    match analyze(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("spinedose analyze: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

fn analyze(args: &AnalyzeArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let exposure = ExposureInput {
        daily_exposure_h: Some(args.daily_exposure_h),
        days_per_year: Some(args.days_per_year),
        age_start_years: Some(args.age_start),
        exposure_years: Some(args.exposure_years),
    }
    .parse()
    .map_err(|e| usage(format!("option --{}", cli_flag(&e.to_string()))))?;
    let subject = SubjectInput {
        age_years: args.age,
        body_mass_kg: Some(args.body_mass_kg),
    }
    .parse(&exposure)
    .map_err(|e| usage(format!("option --{}", cli_flag(&e.to_string()))))?;
    let sample_rate = args
        .sample_rate
        .map(SampleRate::new)
        .transpose()
        .map_err(|e| usage(format!("option --sample-rate: {e}")))?;

    let size_hint_bytes = std::fs::metadata(&args.file).ok().map(|m| m.len());
    let ingest = IngestOptions {
        size_hint_bytes,
        format: args.format,
        file_name: Some(name.clone()),
        units: args.units,
        sample_rate,
        axis_map: args.axes,
        resample_irregular: args.resample_irregular,
    };
    let decoded = if name == "-" {
        decode(std::io::stdin().lock(), &ingest)
    } else {
        let file = std::fs::File::open(&args.file)
            .map_err(|e| usage(format!("{name}: cannot open: {e}")))?;
        decode(file, &ingest)
    }
    .map_err(|e| usage(format!("{name}: {e}")))?;

    let mut options = AssessmentOptions::new(exposure, subject);
    options.gravity_removal = args.gravity_removal;
    options.keep_series = args.series.is_some();
    options.spine.integrator = args.integrator;
    options.spine.contact = args.seat_contact;
    options.limits = args.limits.clone();
    let assessment = assess(
        decoded.recording,
        decoded.source.warnings,
        &options,
        &mut |_| {},
    );

    if let (Some(path), Some(series)) = (&args.series, &assessment.series) {
        crate::series_csv::write_file(path, series).map_err(|e| Failure {
            code: 1,
            message: format!("{}: cannot write series: {e}", path.display()),
        })?;
    }
    let json = if args.pretty {
        serde_json::to_string_pretty(&assessment.report)
    } else {
        serde_json::to_string(&assessment.report)
    }
    .map_err(|e| Failure {
        code: 1,
        message: format!("cannot encode the report: {e}"),
    })?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{json}").map_err(|e| Failure {
        code: 1,
        message: format!("cannot write the report: {e}"),
    })
}

/// Parses an option value by the name the report uses for it (the type's serde spelling).
fn from_name<T: serde::de::DeserializeOwned>(name: &str) -> Result<T, String> {
    serde_json::from_value(serde_json::Value::String(name.to_owned())).map_err(|e| e.to_string())
}

/// Turns a core error "age_start_years: …" into the CLI's spelling "age-start: …".
fn cli_flag(message: &str) -> String {
    const FIELDS: [(&str, &str); 6] = [
        ("daily_exposure_h", "daily-exposure-h"),
        ("days_per_year", "days-per-year"),
        ("age_start_years", "age-start"),
        ("exposure_years", "exposure-years"),
        ("age_years", "age"),
        ("body_mass_kg", "body-mass-kg"),
    ];
    FIELDS
        .iter()
        .find_map(|(field, flag)| {
            message
                .strip_prefix(field)
                .map(|rest| format!("{flag}{rest}"))
        })
        .unwrap_or_else(|| message.to_string())
}
