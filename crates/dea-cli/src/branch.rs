//! `dea branch`: a branch of periodic orbits traced by continuation, as JSON or CSV (the
//! `branch` study's table, [`dea_scene::tables::branch_table`]).

use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::SineDrive;
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::traced::{TraceOptions, traced_branch, traced_response};
use dea_dynamics::SineVoltages;
use dea_scene::tables::branch_table;

use crate::args::{MethodArg, ParameterArg, finite_arg};
use crate::output::to_json;
use crate::{CliError, Output, Scene};

/// The arguments of `dea branch`.
pub struct BranchArgs {
    /// What varies.
    pub parameter: ParameterArg,
    /// Where the branch starts (Hz or V).
    pub from: f64,
    /// Where it heads (Hz or V).
    pub to: f64,
    /// Φac where it does not vary, in V.
    pub amplitude: f64,
    /// Φdc where it does not vary, in V.
    pub bias: f64,
    /// f where it does not vary, in Hz (needed for a branch in Φac or Φdc).
    pub frequency: Option<f64>,
    /// The orbits' method.
    pub method: MethodArg,
    /// Harmonics for harmonic balance.
    pub harmonics: usize,
}

/// `dea branch`: the branch of `s` traced by continuation.
pub fn branch(s: &Scene, a: &BranchArgs) -> Result<Output, CliError> {
    let (from, to) = (finite_arg("from", a.from)?, finite_arg("to", a.to)?);
    #[allow(clippy::float_cmp)] // a branch of one point, exactly
    if from == to {
        return Err(CliError::invalid("to", to, "must differ from --from"));
    }
    let method = a.method.steady_method(a.harmonics)?;
    let model = s.model()?;
    let options = TraceOptions {
        method,
        shooting: ShootingOptions {
            solver: s.solver()?,
            ..ShootingOptions::default()
        },
        ..TraceOptions::default()
    };
    let drive = SineDrive::new(SineVoltages {
        bias: finite_arg("bias", a.bias)?,
        amplitude: finite_arg("amplitude", a.amplitude)?,
    })?;
    let (branch, resonance) = match a.parameter {
        ParameterArg::Frequency => {
            for (name, v) in [("from", from), ("to", to)] {
                if v <= 0.0 {
                    return Err(CliError::invalid(name, v, "a frequency must be above 0 Hz"));
                }
            }
            let r = traced_response(&model, &drive, (from, to), &options)?;
            (r.branch, r.resonance)
        }
        ParameterArg::Amplitude | ParameterArg::Bias => {
            let Some(f) = a.frequency else {
                return Err(CliError::MissingFlag {
                    flag: "frequency",
                    why: "a branch in Φac or Φdc needs the drive frequency".into(),
                });
            };
            if !(f.is_finite() && f > 0.0) {
                return Err(CliError::invalid(
                    "frequency",
                    f,
                    "must be finite and above 0 Hz",
                ));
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
        csv: Some(branch_table("branch", &branch).csv().into()),
    })
}
