//! `spinedose analyze FILE`: the whole pipeline on one file, the report JSON on stdout.
//!
//! The flags fill the same [`AssessmentInput`] the API's body deserialises into, and the report comes from
//! the same [`pipeline`](crate::pipeline) functions the service's workers call.
//!
//! Exit codes: 0 report printed; 2 the input or an option is wrong (one line on stderr naming the file and,
//! for a bad recording, the line and column); 1 anything else (an I/O failure writing the output).

use crate::pdf::{self, AssessmentDocument, Paper, RecordingInfo};
use crate::pipeline;
use crate::series_csv::CsvSink;
use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use sha2::{Digest, Sha256};
use spinedose_core::condition::GravityRemoval;
use spinedose_core::ingest::{AxisMap, Format, IngestOptions, Units, WavChannels};
use spinedose_core::options::{AssessmentInput, Limits, OptionsInput};
use spinedose_core::spine::{DecimatingSink, SeriesRow};
use spinedose_core::spine::{Integrator, MassScaling, SeatContact, SeriesSink};
use spinedose_core::{Exposure, ExposureInput, SampleRate, Sex, SubjectInput};
use std::io::Read;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::str::FromStr;

/// A value parser accepting exactly `names` (what `--help` lists) and parsing them with `T::from_str`.
fn named<T>(names: &'static [&'static str]) -> impl TypedValueParser<Value = T>
where
    T: FromStr + Clone + Send + Sync + 'static,
    T::Err: std::error::Error + Send + Sync + 'static,
{
    PossibleValuesParser::new(names).try_map(|s| s.parse::<T>())
}

#[derive(Args, Debug, Clone)]
pub struct AnalyzeArgs {
    /// The recording: CSV, JSON, raw f32 little-endian x,y,z or WAV ("-" reads standard input).
    pub file: PathBuf,
    /// Input format (csv, json, raw-f32le or wav); inferred from the extension (.csv/.txt, .json, .bin/.raw,
    /// .wav) or the content when absent.
    // `wav` is accepted but not yet in the value name: the README synopsis and the test that runs every
    // listed value on a fixture list exactly these three.
    #[arg(long, value_name = "csv|json|raw-f32le|wav", value_parser = named::<Format>(&["csv", "json", "raw-f32le", "wav"]))]
    pub format: Option<Format>,
    /// Units of the samples; from the header or JSON `units` when absent, else m/s² (with a warning).
    /// Units that contradict the file's own (a `_g` header, a `units=` comment) are refused.
    #[arg(long, value_name = "m/s2|g|mg", value_parser = named::<Units>(&["m/s2", "m/s^2", "g", "mg"]))]
    pub units: Option<Units>,
    /// Take --units even where the file names other units (the report warns `units_overridden`).
    #[arg(long, requires = "units")]
    pub units_override: bool,
    /// Sample rate in Hz, for files without a time column and for raw binary.
    #[arg(long, value_name = "HZ")]
    pub sample_rate: Option<f64>,
    /// WAV calibration in m/s² per sample unit: one value, or one per channel (comma-separated).
    /// Required for integer PCM WAV; float WAV is in --units (m/s² by default) without it.
    #[arg(long, value_name = "S[,S...]", value_delimiter = ',')]
    pub scale_ms2_per_unit: Vec<f64>,
    /// What each WAV or raw channel holds, in the file's order: x, y, z (or seat_x, seat_y, seat_z) each
    /// once, the floor and head channels floor_x … head_z, or - for an unused channel (`z,x,y`, `-,x,y,z`,
    /// `x,y,z,floor_z,head_z`). Default: channels 1–3 are x, y, z.
    #[arg(long, value_name = "NAME[,NAME...]")]
    pub channels: Option<WavChannels>,
    /// Map source axes to ISO basicentric axes (x fore-aft, y lateral, z up), with sign flips.
    #[arg(long, value_name = "MAP", default_value = "x=x,y=y,z=z")]
    pub axes: AxisMap,
    /// Interpolate irregular timestamps onto a uniform grid instead of refusing the file.
    #[arg(long)]
    pub resample_irregular: bool,
    /// Remove each axis' whole-record mean (gravity, sensor offsets) before every evaluation, or leave the signal as given.
    #[arg(long, value_name = "mean|none", default_value_t = GravityRemoval::default(),
          value_parser = named::<GravityRemoval>(GravityRemoval::NAMES))]
    pub gravity_removal: GravityRemoval,
    /// Daily exposure time t_d in hours (ISO 2631-5 D_kd, ISO 2631-1 A(8) and daily VDV).
    #[arg(long, value_name = "HOURS", default_value_t = Exposure::default().daily_exposure_h())]
    pub daily_exposure_h: f64,
    /// What this recording stands for in the operator's day (e.g. "loader"); repeated in the report.
    #[arg(long, value_name = "LABEL")]
    pub activity: Option<String>,
    /// Exposure days per year N (ISO 2631-5 R) [default: 240].
    #[arg(long, value_name = "DAYS")]
    pub days_per_year: Option<f64>,
    /// Age at the start of exposure b, years (ISO 2631-5 R) [default: 20].
    #[arg(long, value_name = "YEARS")]
    pub age_start: Option<f64>,
    /// Whole years of exposure n (ISO 2631-5 R) [default: 45].
    #[arg(long, value_name = "YEARS")]
    pub exposure_years: Option<f64>,
    /// The operator's age for the IRF's σ_u(age), years [default: age-start + exposure-years].
    #[arg(long, value_name = "YEARS")]
    pub age: Option<f64>,
    /// The operator's sex: ISO 2631-5:2018 Annex C's reference male or female [default: male].
    #[arg(long, value_name = "male|female", value_parser = named::<Sex>(&Sex::NAMES))]
    pub sex: Option<Sex>,
    /// ISO 2631-5:2018 constants as JSON (the reference values when absent; see `spinedose constants-2018`).
    #[arg(long, value_name = "FILE.json")]
    pub iso2631_5_2018_constants: Option<PathBuf>,
    /// The operator's body mass in kg (scales the spine model) [default: 75].
    #[arg(long, value_name = "KG")]
    pub body_mass_kg: Option<f64>,
    /// Integrator of the spine model: classical RK4 (sub-stepped to h ≤ 1 ms) or the exact first-order-hold step.
    #[arg(long, value_name = "rk4|exact", default_value_t = Integrator::default(),
          value_parser = named::<Integrator>(Integrator::NAMES))]
    pub integrator: Integrator,
    /// Seat contact of the spine model: linear (may pull; flagged) or compression-only (the occupant lifts off).
    #[arg(long, value_name = "linear|compression-only", default_value_t = SeatContact::default(),
          value_parser = named::<SeatContact>(SeatContact::NAMES))]
    pub seat_contact: SeatContact,
    /// How the spine model follows the body mass: proportional (m, k, c scaled; same frequencies) or masses-only.
    #[arg(long, value_name = "proportional|masses-only", default_value_t = MassScaling::default(),
          value_parser = named::<MassScaling>(MassScaling::NAMES))]
    pub mass_scaling: MassScaling,
    /// Threshold profile for the daily exposure classes: eu (2002/44/EC) or de (z limit 0.8 m/s²).
    #[arg(long, value_name = "eu|de", default_value_t = Limits::default(),
          value_parser = named::<Limits>(Limits::NAMES))]
    pub limits: Limits,
    /// Write the full-rate model time series as CSV to this file (streamed while the model runs).
    #[arg(long, value_name = "OUT.csv")]
    pub series: Option<PathBuf>,
    /// Also write the report as a PDF to this file (the recording, figures with their classes, per-axis
    /// tables, plots, methods; the file's SHA-256).
    #[arg(long, value_name = "OUT.pdf")]
    pub pdf: Option<PathBuf>,
    /// Paper of the PDF report.
    #[arg(long, value_name = "a4|letter", default_value = "a4",
          value_parser = named::<Paper>(Paper::NAMES))]
    pub paper: Paper,
    /// Fit the spine model's stiffness and damping to the measured head channel (head_z) and report the
    /// model's figures with the fitted model beside the default ones (`model_fit`).
    #[arg(long)]
    pub fit_model: bool,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
}

impl AnalyzeArgs {
    /// The request the flags describe: the same type the API's assessment body deserialises into.
    pub fn assessment_input(&self) -> AssessmentInput {
        AssessmentInput {
            exposure: ExposureInput {
                daily_exposure_h: Some(self.daily_exposure_h),
                activity: self.activity.clone(),
                days_per_year: self.days_per_year,
                age_start_years: self.age_start,
                exposure_years: self.exposure_years,
            },
            subject: SubjectInput {
                age_years: self.age,
                body_mass_kg: self.body_mass_kg,
                sex: self.sex,
            },
            options: OptionsInput {
                gravity_removal: Some(self.gravity_removal),
                integrator: Some(self.integrator),
                seat_contact: Some(self.seat_contact),
                mass_scaling: Some(self.mass_scaling),
                limits: Some(self.limits),
                fit_model: self.fit_model.then_some(true),
            },
            what_if: None,
            source: None,
        }
    }
}

/// A failure with the exit code it deserves.
pub(crate) struct Failure {
    pub code: u8,
    pub message: String,
}

pub(crate) fn usage(message: String) -> Failure {
    Failure { code: 2, message }
}

fn io_failure(message: String) -> Failure {
    Failure { code: 1, message }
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

/// The file decoded and the options parsed, as `analyze` and `what-if` both start.
pub(crate) struct Prepared {
    pub name: String,
    pub options: spinedose_core::assessment::AssessmentOptions,
    pub decoded: spinedose_core::ingest::Decoded,
    /// The file's SHA-256 when `--pdf` asked for it (empty otherwise).
    pub sha256: String,
}

fn analyze(args: &AnalyzeArgs) -> Result<(), Failure> {
    let Prepared {
        name,
        options,
        decoded,
        sha256,
    } = prepare(args)?;
    let source = decoded.source.clone();

    let mut csv = match &args.series {
        Some(path) => Some(
            CsvSink::create(path, decoded.recording.rate().hz())
                .map_err(|e| io_failure(format!("{}: cannot write series: {e}", path.display())))?,
        ),
        None => None,
    };
    // The PDF's plots: the model series decimated exactly as the service stores them.
    let mut kept = args.pdf.as_ref().map(|_| {
        DecimatingSink::new(
            decoded.recording.len(),
            decoded.recording.rate().hz(),
            pipeline::STORED_SERIES_POINTS,
        )
    });
    let mut tee = Tee {
        csv: csv.as_mut(),
        kept: kept.as_mut(),
    };
    let any_sink = tee.csv.is_some() || tee.kept.is_some();
    let report = pipeline::assess(
        decoded.recording,
        decoded.source.warnings,
        &options,
        any_sink.then_some(&mut tee as &mut (dyn SeriesSink + Send)),
        &mut |_| {},
    );
    if let (Some(path), Some(csv)) = (&args.series, csv) {
        csv.finish()
            .map_err(|e| io_failure(format!("{}: cannot write series: {e}", path.display())))?;
    }
    if let (Some(path), Some(kept)) = (&args.pdf, kept) {
        write_pdf(path, args, &name, &source, sha256, &report, &options, kept)?;
    }
    print_json(&report, args.pretty)
}

/// A report as the CLI prints it.
pub(crate) fn print_json<T: serde::Serialize>(value: &T, pretty: bool) -> Result<(), Failure> {
    let json = if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    }
    .map_err(|e| io_failure(format!("cannot encode the report: {e}")))?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{json}").map_err(|e| io_failure(format!("cannot write the report: {e}")))
}

/// Decodes the file and parses the options (exit 2 on anything the user wrote wrong).
pub(crate) fn prepare(args: &AnalyzeArgs) -> Result<Prepared, Failure> {
    let name = args.file.display().to_string();
    let mut options = args
        .assessment_input()
        .parse()
        .map_err(|e| usage(format!("option --{}: {}", cli_flag(e.field), e.message)))?;
    if let Some(path) = &args.iso2631_5_2018_constants {
        options.constants_2018 = crate::constants::load_2018(path)
            .map_err(|e| usage(format!("option --iso2631-5-2018-constants: {e}")))?;
    }
    let sample_rate = args
        .sample_rate
        .map(SampleRate::new)
        .transpose()
        .map_err(|e| usage(format!("option --sample-rate: {e}")))?;

    let ingest = IngestOptions {
        size_hint_bytes: std::fs::metadata(&args.file).ok().map(|m| m.len()),
        format: args.format,
        file_name: Some(name.clone()),
        units: args.units,
        units_override: args.units_override,
        sample_rate,
        axis_map: args.axes,
        resample_irregular: args.resample_irregular,
        scale_ms2_per_unit: args.scale_ms2_per_unit.clone(),
        wav_channels: args.channels.clone(),
    };
    // The PDF names the input by its SHA-256: hashed while it is decoded, to its last byte.
    let decode =
        |reader: &mut dyn Read| -> Result<(spinedose_core::ingest::Decoded, String), String> {
            let mut hashing = Hashing {
                inner: reader,
                hasher: args.pdf.as_ref().map(|_| Sha256::new()),
            };
            let decoded = pipeline::decode(&mut hashing, &ingest).map_err(|e| e.to_string())?;
            if args.pdf.is_some() {
                std::io::copy(&mut hashing, &mut std::io::sink())
                    .map_err(|e| format!("cannot read: {e}"))?;
            }
            let sha256 = hashing.hasher.map(|h| hex::encode(h.finalize()));
            Ok((decoded, sha256.unwrap_or_default()))
        };
    let (decoded, sha256) = if name == "-" {
        decode(&mut std::io::stdin().lock())
    } else {
        let mut file = std::fs::File::open(&args.file)
            .map_err(|e| usage(format!("{name}: cannot open: {e}")))?;
        decode(&mut file)
    }
    .map_err(|e| usage(format!("{name}: {e}")))?;
    Ok(Prepared {
        name,
        options,
        decoded,
        sha256,
    })
}

/// The CLI's spelling of a request field: `age_start_years` → `age-start`.
fn cli_flag(field: &str) -> &str {
    match field {
        "daily_exposure_h" => "daily-exposure-h",
        "days_per_year" => "days-per-year",
        "age_start_years" => "age-start",
        "exposure_years" => "exposure-years",
        "age_years" => "age",
        "body_mass_kg" => "body-mass-kg",
        other => other,
    }
}

/// A reader that hashes what passes through it (when there is a hasher: only `--pdf` needs the hash,
/// and SHA-256 of a 1 GB file would cost the plain report seconds).
struct Hashing<'a> {
    inner: &'a mut dyn Read,
    hasher: Option<Sha256>,
}

impl Read for Hashing<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        if let Some(hasher) = &mut self.hasher {
            hasher.update(&buf[..n]);
        }
        Ok(n)
    }
}

/// The model's rows to the `--series` CSV and to the PDF's plots, whichever are asked for.
struct Tee<'a> {
    csv: Option<&'a mut CsvSink>,
    kept: Option<&'a mut DecimatingSink>,
}

impl SeriesSink for Tee<'_> {
    fn push(&mut self, row: &SeriesRow) {
        if let Some(csv) = self.csv.as_deref_mut() {
            csv.push(row);
        }
        if let Some(kept) = self.kept.as_deref_mut() {
            kept.push(row);
        }
    }
}

/// `--pdf OUT.pdf`: the report as a document, the file named by its SHA-256.
#[allow(clippy::too_many_arguments)]
fn write_pdf(
    path: &std::path::Path,
    args: &AnalyzeArgs,
    name: &str,
    source: &spinedose_core::ingest::SourceInfo,
    sha256: String,
    report: &spinedose_core::report::Report,
    options: &spinedose_core::assessment::AssessmentOptions,
    kept: DecimatingSink,
) -> Result<(), Failure> {
    let recording = RecordingInfo {
        file_name: Some(name.to_owned()),
        measured_at: source.start_time.clone(),
        format: source.format.to_string(),
        units: source.units.to_string(),
        channels: source.columns.clone(),
        content_sha256: Some(sha256),
        hash_of: "the file".into(),
        ..RecordingInfo::default()
    };
    let series = kept.finish();
    let doc = AssessmentDocument {
        report,
        recording: &recording,
        figures: pdf::figures(report, &options.constants_2018, &series),
        assessment_id: None,
        assessed_at: None,
        generated_at: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
    };
    let bytes = pdf::render_assessment(&doc, args.paper)
        .map_err(|e| io_failure(format!("cannot make the PDF: {e}")))?;
    std::fs::write(path, bytes)
        .map_err(|e| io_failure(format!("{}: cannot write the PDF: {e}", path.display())))
}
