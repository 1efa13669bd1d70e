//! `dea branch`: a branch of periodic orbits traced by continuation, as JSON or CSV (the
//! `branch` study's table, [`crate::study::branch::branch_table`]).

use crate::study::branch::{branch_table, trace};
use crate::study::membrane::Motion;
use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::SineDrive;
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::traced::TraceOptions;
use dea_dynamics::SineVoltages;

use dea_analysis::response::SteadyMethod;

use super::finite;
use super::output::to_json;
use super::{AskError, Output};
use crate::Scene;

/// The arguments of `dea branch`.
pub struct BranchArgs {
    /// What varies.
    pub parameter: DriveParameter,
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
    /// The orbits' method: harmonic balance or shooting (a traced branch keeps one method, so
    /// a tolerance is refused).
    pub method: SteadyMethod,
}

/// `dea branch`: the branch of `s` traced by continuation.
pub fn branch(s: &Scene, a: &BranchArgs) -> Result<Output, AskError> {
    let (from, to) = (finite("from", a.from)?, finite("to", a.to)?);
    #[allow(clippy::float_cmp)] // a branch of one point, exactly
    if from == to {
        return Err(AskError::invalid(
            "to",
            to,
            "must differ from the start (from)",
        ));
    }
    let method = a.method;
    if let SteadyMethod::Tolerance(t) = method {
        return Err(AskError::invalid(
            "tolerance",
            t,
            "not for a branch, which keeps one method: harmonic balance or shooting",
        ));
    }
    let options = TraceOptions {
        method,
        shooting: ShootingOptions {
            solver: s.solver()?,
            ..ShootingOptions::default()
        },
        ..TraceOptions::default()
    };
    let drive = SineDrive::new(SineVoltages {
        bias: finite("bias", a.bias)?,
        amplitude: finite("amplitude", a.amplitude)?,
    })?;
    let frequency = match a.parameter {
        DriveParameter::Frequency => {
            for (name, v) in [("from", from), ("to", to)] {
                if v <= 0.0 {
                    return Err(AskError::invalid(name, v, "a frequency must be above 0 Hz"));
                }
            }
            from
        }
        DriveParameter::Amplitude | DriveParameter::Bias => {
            let Some(f) = a.frequency else {
                return Err(AskError::MissingArgument {
                    name: "frequency".into(),
                    why: "a branch in Φac or Φdc needs the drive frequency".into(),
                });
            };
            if !(f.is_finite() && f > 0.0) {
                return Err(AskError::invalid(
                    "frequency",
                    f,
                    "must be finite and above 0 Hz",
                ));
            }
            f
        }
    };
    if s.circuit()?.is_some() {
        return super::circuit::branch_with_circuit(
            s,
            &drive,
            frequency,
            (a.parameter, from, to),
            method,
        );
    }
    let ((branch, resonance), surrogate) = trace(
        &Motion::of(s)?,
        &drive,
        frequency,
        a.parameter,
        (from, to),
        &options,
    )?;
    let json = serde_json::json!({
        "parameter": to_json(&branch.parameter)?,
        "points": branch.points.iter().map(|(p, failure)| {
            let mut v = to_json(p)?;
            v["failure"] = to_json(failure)?;
            Ok(v)
        }).collect::<Result<Vec<_>, AskError>>()?,
        "special": to_json(&branch.special)?,
        "resonance": to_json(&resonance)?,
        "end": to_json(&branch.end)?,
        "evaluations": branch.evaluations,
    });
    let mut json = json;
    if let Some(used) = surrogate {
        used.add_to(&mut json);
    }
    Ok(Output {
        json,
        csv: Some(branch_table("branch", &branch).csv().into()),
    })
}
