//! `branch`: a branch of periodic orbits traced by continuation through folds
//! ([`dea_analysis::traced`]) in f, Φac or Φdc, with its special points and, for a branch in
//! f, its resonance.

use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::SineDrive;
use dea_analysis::response::Resonance;
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::traced::{TraceOptions, TracedBranch, traced_branch, traced_response};
use dea_analysis::AnalysisError;
use dea_analysis::films::SteadyFilms;
use dea_dynamics::{Model, SineVoltages};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{bias, steady_method, with_drive};
use super::membrane::{Motion, SurrogateUsed};
use super::{Kind, SteadyChoice, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts, KV, MM};
use crate::plot::{Mark, Series};
use crate::scene::{FilmShape, Scene};
use crate::tables::{Table, number};

/// The keys of a `branch` study: the parameter that varies (`frequency` by default), its ends
/// `from` and `to` (Hz, or V for Φac and Φdc), the drive values it leaves fixed and the
/// steady-state method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Branch {
    #[serde(default = "default_parameter")]
    pub parameter: DriveParameter,
    pub from: f64,
    pub to: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<SteadyChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonics: Option<usize>,
}

fn default_parameter() -> DriveParameter {
    DriveParameter::Frequency
}

/// A branch traced by continuation, under Φdc (V) and Φac (V) where they do not vary, at f
/// (Hz) where it does not vary, with the resonance of a branch in f.
#[derive(Debug, Clone)]
pub struct BranchOutcome {
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// f, in Hz.
    pub frequency: f64,
    /// The branch.
    pub branch: TracedBranch,
    /// The resonance of a branch in f.
    pub resonance: Option<Resonance>,
    /// On a membrane scene, the surrogate the force came from.
    pub surrogate: Option<SurrogateUsed>,
}

/// A branch and, for one in f, its resonance.
type Traced = (TracedBranch, Option<Resonance>);

/// The branch of `model` under `drive` in `parameter` over `range` (f fixed at `frequency`
/// for a branch in Φac or Φdc), for any film model.
fn trace_model<F: SteadyFilms>(
    model: &Model<F>,
    drive: &SineDrive,
    frequency: f64,
    parameter: DriveParameter,
    range: (f64, f64),
    options: &TraceOptions,
) -> Result<Traced, AnalysisError> {
    Ok(match parameter {
        DriveParameter::Frequency => {
            let r = traced_response(model, drive, range, options)?;
            (r.branch, r.resonance)
        }
        p => (traced_branch(model, drive, frequency, p, range, options)?, None),
    })
}

/// [`trace_model`] on a scene's films of either shape: a membrane's surrogate is built on the
/// largest voltage the branch drives them to.
pub(crate) fn trace(
    motion: &Motion,
    drive: &SineDrive,
    frequency: f64,
    parameter: DriveParameter,
    range: (f64, f64),
    options: &TraceOptions,
) -> Result<(Traced, Option<SurrogateUsed>), AnalysisError> {
    Ok(match motion {
        Motion::Cone(model) => (
            trace_model(model, drive, frequency, parameter, range, options)?,
            None,
        ),
        Motion::Membrane(m) => {
            let far = range.0.abs().max(range.1.abs());
            let (b, a) = (drive.bias().abs(), drive.amplitude().abs());
            let peak = match parameter {
                DriveParameter::Frequency => b + a,
                DriveParameter::Amplitude => b + far,
                DriveParameter::Bias => far + a,
            };
            let (model, used) = m.steady_model(peak)?;
            let traced = trace_model(&model, drive, frequency, parameter, range, options)?;
            (traced, Some(used))
        }
    })
}

/// A branch study, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    motion: Motion,
    drive: SineDrive,
    /// f where it does not vary, in Hz.
    frequency: f64,
    parameter: DriveParameter,
    from: f64,
    to: f64,
    options: TraceOptions,
}

impl Kind for Branch {
    type Plan = Plan;
    type Outcome = BranchOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    /// Every key checked: distinct finite ends, positive frequencies, the drive values the
    /// parameter leaves fixed (Φac for a branch in f or Φdc, f for one in Φac or Φdc; Φdc
    /// defaults to 0 V), the number of harmonics.
    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        for (key, v) in [("from", self.from), ("to", self.to)] {
            if !v.is_finite() {
                return Err(SceneError::invalid(key, v, "a finite number"));
            }
        }
        #[allow(clippy::float_cmp)] // a branch of one point, exactly
        if self.from == self.to {
            return Err(SceneError::invalid("to", self.to, "different from `from`"));
        }
        let s = with_drive(scene, [("bias", self.bias), ("amplitude", self.amplitude), ("frequency", self.frequency)])?;
        let motion = Motion::of(&s)?;
        let drive = s.drive.unwrap_or_default();
        let amplitude = match (self.parameter, drive.amplitude) {
            (DriveParameter::Amplitude, _) => 0.0,
            (_, Some(a)) => a,
            (_, None) => {
                return Err(SceneError::missing(
                    "amplitude",
                    "a branch in f or Phi_dc needs Phi_ac (or [drive] amplitude)",
                ));
            }
        };
        let frequency = match (self.parameter, drive.frequency) {
            (DriveParameter::Frequency, _) => {
                for (key, v) in [("from", self.from), ("to", self.to)] {
                    if v <= 0.0 {
                        return Err(SceneError::invalid(key, v, "a frequency above 0 Hz"));
                    }
                }
                self.from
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
            method: steady_method(self.method, self.harmonics, None)?,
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
        Ok(Plan {
            motion,
            drive,
            frequency,
            parameter: self.parameter,
            from: self.from,
            to: self.to,
            options,
        })
    }

    fn size(_: &Plan) -> usize {
        1
    }

    /// Traces the branch; a start without an orbit is the study's error.
    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<BranchOutcome> {
        let ((branch, resonance), surrogate) = trace(
            &plan.motion,
            &plan.drive,
            plan.frequency,
            plan.parameter,
            (plan.from, plan.to),
            &plan.options,
        )?;
        tick(1);
        Ok(BranchOutcome {
            bias: plan.drive.bias(),
            amplitude: plan.drive.amplitude(),
            frequency: plan.frequency,
            branch,
            resonance,
            surrogate,
        })
    }

    fn tables(outcome: &BranchOutcome, name: &str) -> Vec<Table> {
        vec![branch_table(name, &outcome.branch)]
    }

    fn charts(outcome: &BranchOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let branch = &outcome.branch;
        let (unit, x_label) = match branch.parameter {
            DriveParameter::Frequency => (1.0, "drive frequency (Hz)"),
            DriveParameter::Amplitude => (KV, "drive amplitude (kV)"),
            DriveParameter::Bias => (KV, "bias (kV)"),
        };
        let at = |p: f64, a: f64| (p * unit, a * MM);
        let line = branch
            .points
            .iter()
            .map(|(p, _)| at(p.parameter, p.orbit.amplitude))
            .collect();
        let unstable: Vec<_> = branch
            .points
            .iter()
            .filter(|(p, _)| !p.orbit.stable)
            .map(|(p, _)| at(p.parameter, p.orbit.amplitude))
            .collect();
        let crossing: Vec<_> = branch
            .points
            .iter()
            .filter(|(_, f)| f.is_some())
            .map(|(p, _)| at(p.parameter, p.orbit.amplitude))
            .collect();
        let special: Vec<_> = branch
            .special
            .iter()
            .map(|s| at(s.parameter, s.amplitude))
            .collect();
        let title = format!("{}: branch traced by continuation", charts.name());
        charts.add(
            "",
            title,
            x_label,
            "amplitude (mm)",
            // Marks only where there are any, so that the legend names what is drawn.
            std::iter::once(Series::line("periodic orbits", line))
                .chain(
                    [
                        ("unstable", unstable, Mark::Dot),
                        ("cycle crosses a limit", crossing, Mark::Square),
                        ("folds, period doublings", special, Mark::Triangle),
                    ]
                    .into_iter()
                    .filter(|m| !m.1.is_empty())
                    .map(|(label, points, mark)| Series::marks(label, points, mark)),
                )
                .collect(),
        )
    }

    fn summary(outcome: &BranchOutcome) -> Value {
        let branch = &outcome.branch;
        let unstable = branch
            .points
            .iter()
            .filter(|(p, _)| !p.orbit.stable)
            .count();
        let crossing = branch.points.iter().filter(|(_, f)| f.is_some()).count();
        let mut v = json!({
            "parameter": branch.parameter,
            "bias": outcome.bias,
            "amplitude": outcome.amplitude,
            "frequency": outcome.frequency,
            "points": branch.points.len(),
            "unstable_points": unstable,
            "points_crossing_a_limit": crossing,
            "special": branch.special.iter().map(|s| json!({
                "kind": s.kind.name(), "parameter": s.parameter, "amplitude": s.amplitude })).collect::<Vec<_>>(),
            "resonance": outcome.resonance,
            "end": branch.end,
        });
        if let Some(s) = outcome.surrogate {
            s.add_to(&mut v);
        }
        v
    }
}

/// The columns of a traced branch's table (and of `dea branch --csv`).
pub const BRANCH_COLUMNS: [&str; 10] = [
    "parameter",
    "frequency",
    "amplitude",
    "mean",
    "max",
    "min",
    "stable",
    "forward",
    "failure",
    "special",
];

/// A traced branch as a table: a row per point in branch order, then a row per special point
/// (its parameter, amplitude and mean, and its kind in `special`).
#[must_use]
pub fn branch_table(name: &str, branch: &TracedBranch) -> Table {
    let mut t = Table::new(name, &BRANCH_COLUMNS);
    for (p, failure) in &branch.points {
        let o = &p.orbit;
        t.rows.push(vec![
            number(p.parameter),
            number(o.frequency),
            number(o.amplitude),
            number(o.mean),
            number(o.max),
            number(o.min),
            o.stable.to_string(),
            p.forward.to_string(),
            failure
                .as_ref()
                .map_or(String::new(), |f| f.kind.name().to_string()),
            String::new(),
        ]);
    }
    for s in &branch.special {
        let mut row = vec![String::new(); BRANCH_COLUMNS.len()];
        row[0] = number(s.parameter);
        row[2] = number(s.amplitude);
        row[3] = number(s.mean);
        row[9] = s.kind.name().to_string();
        t.rows.push(row);
    }
    t
}

