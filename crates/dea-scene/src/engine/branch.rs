//! The `branch` study: a branch of periodic orbits traced by continuation through folds
//! ([`dea_analysis::traced`]), checked before any work and run.

use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::SineDrive;
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::traced::{TraceOptions, traced_branch, traced_response};
use dea_dynamics::Model;
use dea_dynamics::SineVoltages;

use super::drive::{bias, steady_method, with_drive};
use super::{Outcome, PointError};
use crate::SceneError;
use crate::scene::Scene;
use crate::study::StudyKind;

/// A branch study, checked.
#[derive(Debug, Clone)]
pub(crate) struct BranchPlan {
    model: Box<Model>,
    drive: SineDrive,
    /// f where it does not vary, in Hz.
    frequency: f64,
    parameter: DriveParameter,
    from: f64,
    to: f64,
    options: TraceOptions,
}

/// The plan of a `branch` study (`kind` is one), every key checked: distinct finite ends,
/// positive frequencies, the drive values the parameter leaves fixed (Φac for a branch in f
/// or Φdc, f for one in Φac or Φdc; Φdc defaults to 0 V), the number of harmonics.
pub(crate) fn plan(scene: &Scene, kind: &StudyKind) -> Result<Option<BranchPlan>, SceneError> {
    let StudyKind::Branch {
        parameter,
        from,
        to,
        bias: b,
        amplitude: a,
        frequency: f,
        method,
        harmonics,
    } = kind
    else {
        return Ok(None);
    };
    for (key, v) in [("from", *from), ("to", *to)] {
        if !v.is_finite() {
            return Err(SceneError::invalid(key, v, "a finite number"));
        }
    }
    #[allow(clippy::float_cmp)] // a branch of one point, exactly
    if from == to {
        return Err(SceneError::invalid("to", to, "different from `from`"));
    }
    let s = with_drive(scene, [("bias", *b), ("amplitude", *a), ("frequency", *f)])?;
    let model = s.model()?;
    let drive = s.drive.unwrap_or_default();
    let amplitude = match (parameter, drive.amplitude) {
        (DriveParameter::Amplitude, _) => 0.0,
        (_, Some(a)) => a,
        (_, None) => {
            return Err(SceneError::missing(
                "amplitude",
                "a branch in f or Phi_dc needs Phi_ac (or [drive] amplitude)",
            ));
        }
    };
    let frequency = match (parameter, drive.frequency) {
        (DriveParameter::Frequency, _) => {
            for (key, v) in [("from", *from), ("to", *to)] {
                if v <= 0.0 {
                    return Err(SceneError::invalid(key, v, "a frequency above 0 Hz"));
                }
            }
            *from
        }
        (_, Some(f)) => f,
        (_, None) => {
            return Err(SceneError::missing(
                "frequency",
                "a branch in Phi_ac or Phi_dc needs the drive frequency (or [drive] frequency)",
            ));
        }
    };
    let options = TraceOptions {
        // A traced branch keeps one method along it: the scene's tolerance does not apply.
        method: steady_method(*method, *harmonics, None)?,
        shooting: ShootingOptions {
            solver: s.solver()?,
            ..ShootingOptions::default()
        },
        ..TraceOptions::default()
    };
    let drive = SineDrive::new(SineVoltages {
        bias: bias(&s),
        amplitude,
    })
    .map_err(SceneError::Analysis)?;
    Ok(Some(BranchPlan {
        model: Box::new(model),
        drive,
        frequency,
        parameter: *parameter,
        from: *from,
        to: *to,
        options,
    }))
}

impl BranchPlan {
    /// Traces the branch; a start without an orbit is the study's error.
    pub(crate) fn run(&self) -> Result<Outcome, PointError> {
        let (branch, resonance) = match self.parameter {
            DriveParameter::Frequency => {
                let r = traced_response(
                    &self.model,
                    &self.drive,
                    (self.from, self.to),
                    &self.options,
                )?;
                (r.branch, r.resonance)
            }
            p => (
                traced_branch(
                    &self.model,
                    &self.drive,
                    self.frequency,
                    p,
                    (self.from, self.to),
                    &self.options,
                )?,
                None,
            ),
        };
        Ok(Outcome::Branch {
            bias: self.drive.bias(),
            amplitude: self.drive.amplitude(),
            frequency: self.frequency,
            branch,
            resonance,
        })
    }
}
