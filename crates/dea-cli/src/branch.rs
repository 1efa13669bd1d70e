//! `dea branch`: a branch of periodic orbits traced by continuation, as JSON or CSV (the
//! `branch` study's table, [`dea_scene::tables::branch_table`]).

use std::path::Path;

use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::SineDrive;
use dea_analysis::response::SteadyMethod;
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::traced::{TraceOptions, traced_branch, traced_response};
use dea_scene::tables::branch_table;

use crate::args::{MethodArg, ParameterArg, finite_arg};
use crate::output::to_json;
use crate::{CliError, Output, read_scene};

/// The arguments of `dea branch`.
pub(crate) struct BranchArgs<'a> {
    pub(crate) scene: &'a Path,
    pub(crate) parameter: ParameterArg,
    pub(crate) from: f64,
    pub(crate) to: f64,
    pub(crate) amplitude: f64,
    pub(crate) bias: f64,
    pub(crate) frequency: Option<f64>,
    pub(crate) method: MethodArg,
    pub(crate) harmonics: usize,
}

pub(crate) fn branch(a: &BranchArgs<'_>) -> Result<Output, CliError> {
    let (from, to) = (finite_arg("from", a.from)?, finite_arg("to", a.to)?);
    #[allow(clippy::float_cmp)] // a branch of one point, exactly
    if from == to {
        return Err(CliError::Input(format!(
            "invalid --to {to}: must differ from --from"
        )));
    }
    if !(1..=256).contains(&a.harmonics) {
        return Err(CliError::Input(format!(
            "invalid --harmonics {}: must be between 1 and 256",
            a.harmonics
        )));
    }
    let s = read_scene(a.scene)?;
    let model = s.model()?;
    let options = TraceOptions {
        method: match a.method {
            MethodArg::HarmonicBalance => SteadyMethod::HarmonicBalance(a.harmonics),
            MethodArg::Shooting => SteadyMethod::Shooting,
        },
        shooting: ShootingOptions {
            solver: s.solver()?,
            ..ShootingOptions::default()
        },
        ..TraceOptions::default()
    };
    let drive = SineDrive::new(
        finite_arg("bias", a.bias)?,
        finite_arg("amplitude", a.amplitude)?,
    )?;
    let (branch, resonance) = match a.parameter {
        ParameterArg::Frequency => {
            for (name, v) in [("from", from), ("to", to)] {
                if v <= 0.0 {
                    return Err(CliError::Input(format!(
                        "invalid --{name} {v}: a frequency must be above 0 Hz"
                    )));
                }
            }
            let r = traced_response(&model, &drive, (from, to), &options)?;
            (r.branch, r.resonance)
        }
        ParameterArg::Amplitude | ParameterArg::Bias => {
            let Some(f) = a.frequency else {
                return Err(CliError::Input(
                    "missing --frequency: a branch in Φac or Φdc needs the drive frequency".into(),
                ));
            };
            if !(f.is_finite() && f > 0.0) {
                return Err(CliError::Input(format!(
                    "invalid --frequency {f}: must be finite and above 0 Hz"
                )));
            }
            let parameter = if a.parameter == ParameterArg::Amplitude {
                DriveParameter::Amplitude
            } else {
                DriveParameter::Bias
            };
            let b = traced_branch(&model, &drive, f, parameter, (from, to), &options)?;
            (b, None)
        }
    };
    let json = serde_json::json!({
        "parameter": to_json(&branch.parameter)?,
        "points": branch.points.iter().map(|(p, failure)| {
            let mut v = to_json(p)?;
            v["failure"] = to_json(failure)?;
            Ok(v)
        }).collect::<Result<Vec<_>, CliError>>()?,
        "special": to_json(&branch.special)?,
        "resonance": to_json(&resonance)?,
        "end": to_json(&branch.end)?,
        "evaluations": branch.evaluations,
    });
    Ok(Output {
        json,
        csv: Some(branch_table("branch", &branch).csv()),
    })
}
