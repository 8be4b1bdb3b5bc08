//! `spinedose what-if FILE`: the recording assessed as measured and under one scenario (a suspension seat
//! driven by the measured floor, another daily duration, another body mass); prints the comparison that
//! `POST /api/v1/assessments/{id}/what-if` puts in its report.
//!
//! Exit codes as `analyze`: 0 printed; 2 the input, an option or the scenario is wrong; 1 anything else.

use crate::analyze::{AnalyzeArgs, Failure, Prepared, prepare, print_json, usage};
use crate::pipeline;
use clap::Args;
use spinedose_core::suspension::Suspension;
use spinedose_core::what_if::{Scenario, SeatScenario, compare};
use std::process::ExitCode;

#[derive(Args, Debug, Clone)]
pub struct WhatIfArgs {
    /// The recording and how to assess it, as for `analyze`.
    #[command(flatten)]
    pub analyze: AnalyzeArgs,
    /// A suspension seat driven by the floor (floor_z): its vertical natural frequency, Hz.
    #[arg(long, value_name = "HZ", requires = "suspension_damping")]
    pub suspension_hz: Option<f64>,
    /// The vertical suspension's damping ratio ζ.
    #[arg(long, value_name = "ZETA", requires = "suspension_hz")]
    pub suspension_damping: Option<f64>,
    /// A fore-aft (x) suspension too: natural frequency, Hz (with --fore-aft-damping).
    #[arg(long, value_name = "HZ", requires_all = ["fore_aft_damping", "suspension_hz"])]
    pub fore_aft_hz: Option<f64>,
    #[arg(long, value_name = "ZETA", requires = "fore_aft_hz")]
    pub fore_aft_damping: Option<f64>,
    /// A lateral (y) suspension too: natural frequency, Hz (with --lateral-damping).
    #[arg(long, value_name = "HZ", requires_all = ["lateral_damping", "suspension_hz"])]
    pub lateral_hz: Option<f64>,
    #[arg(long, value_name = "ZETA", requires = "lateral_hz")]
    pub lateral_damping: Option<f64>,
    /// The scenario's daily exposure, hours (instead of a seat).
    #[arg(long, value_name = "HOURS", conflicts_with_all = ["suspension_hz", "scenario_body_mass_kg"])]
    pub scenario_daily_exposure_h: Option<f64>,
    /// The scenario's body mass, kg (instead of a seat).
    #[arg(long, value_name = "KG", conflicts_with_all = ["suspension_hz", "scenario_daily_exposure_h"])]
    pub scenario_body_mass_kg: Option<f64>,
}

impl WhatIfArgs {
    /// The one scenario the flags describe.
    fn scenario(&self) -> Result<Scenario, Failure> {
        let suspension = |flag: &str, hz: f64, zeta: f64| {
            Suspension::new(hz, zeta).map_err(|e| usage(format!("option --{flag}: {e}")))
        };
        let pair = |flag: &str, hz: Option<f64>, zeta: Option<f64>| match (hz, zeta) {
            (Some(hz), Some(zeta)) => suspension(flag, hz, zeta).map(Some),
            _ => Ok(None),
        };
        if let Some(vertical) = pair("suspension-hz", self.suspension_hz, self.suspension_damping)?
        {
            return Ok(Scenario::Seat(SeatScenario {
                suspension: vertical,
                fore_aft: pair("fore-aft-hz", self.fore_aft_hz, self.fore_aft_damping)?,
                lateral: pair("lateral-hz", self.lateral_hz, self.lateral_damping)?,
            }));
        }
        if let Some(h) = self.scenario_daily_exposure_h {
            return Ok(Scenario::DailyExposureH(h));
        }
        if let Some(kg) = self.scenario_body_mass_kg {
            return Ok(Scenario::BodyMassKg(kg));
        }
        Err(usage(
            "no scenario: give --suspension-hz and --suspension-damping, --scenario-daily-exposure-h \
             or --scenario-body-mass-kg"
                .to_owned(),
        ))
    }
}

pub fn run(args: WhatIfArgs) -> ExitCode {
    match what_if(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("spinedose what-if: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

fn what_if(args: &WhatIfArgs) -> Result<(), Failure> {
    let scenario = args.scenario()?;
    let Prepared {
        name,
        options,
        decoded,
        ..
    } = prepare(&args.analyze)?;
    let warnings = decoded.source.warnings;
    let (recording, scenario_options) = scenario
        .apply(decoded.recording.clone(), &options)
        .map_err(|e| usage(format!("{name}: {e}")))?;
    let baseline = pipeline::assess(
        decoded.recording,
        warnings.clone(),
        &options,
        None,
        &mut |_| {},
    );
    let result = pipeline::assess(recording, warnings, &scenario_options, None, &mut |_| {});
    print_json(&compare(&scenario, &baseline, &result), args.analyze.pretty)
}
