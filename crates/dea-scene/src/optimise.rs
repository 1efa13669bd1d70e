//! Design optimisation (`dea optimise`): the best design in a box of numeric scene keys for an
//! objective, under a safety margin to failure, by COBYLA (the `cobyla` crate) from several
//! starts of a space-filling (Halton) set, run in parallel.
//!
//! **Objectives** (maximised, except the tuning): `static-stroke`, D − D0 at an operating
//! voltage; `stroke-before-failure`, the largest static D − D0 before the first failure;
//! `resonant-amplitude`, the steady amplitude at resonance under Φac and Φdc (the frequency
//! response over 0.8–1.2 × the 2f resonance of the small-signal model, refined); and
//! `natural-frequency`, |f_n(Φdc) − target| minimised; and `critical-voltage`, the first static
//! failure voltage, maximised (the other end of a Pareto front, [`crate::pareto`]).
//!
//! **Constraint.** With a margin K and an operating voltage V (the static stroke's voltage, or
//! Φdc + Φac for the dynamic objectives), the first static failure voltage must be at least
//! K V; every design must also be valid (a design the scene cannot build is infeasible). The
//! keys are scaled to [0, 1] over their box, so that lengths in m and moduli in Pa are
//! stepped alike; the result says whether the margin is active (within 1e-3 of K V).

use cobyla::{Func, RhoBeg, StopTols, minimize};
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::SineDrive;
use dea_analysis::linear::natural_frequency;
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::SineVoltages;
use rayon::prelude::*;
use serde::Serialize;
use thiserror::Error;

use crate::{Scene, SceneError};

/// An objective by its name, as `dea optimise --objective` and a study's `objective` write it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveName {
    /// [`Objective::StaticStroke`].
    StaticStroke,
    /// [`Objective::StrokeBeforeFailure`].
    StrokeBeforeFailure,
    /// [`Objective::ResonantAmplitude`].
    ResonantAmplitude,
    /// [`Objective::NaturalFrequency`].
    NaturalFrequency,
    /// [`Objective::CriticalVoltage`].
    CriticalVoltage,
}

/// The drive and target an objective may need, each `None` where not given.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Operating {
    /// The operating voltage of `static-stroke`, in V.
    pub voltage: Option<f64>,
    /// Φac of `resonant-amplitude`, in V.
    pub amplitude: Option<f64>,
    /// Φdc, in V (0 where not given).
    pub bias: Option<f64>,
    /// The natural frequency wanted by `natural-frequency`, in Hz.
    pub target: Option<f64>,
}

impl ObjectiveName {
    /// The name as written.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::StaticStroke => "static-stroke",
            Self::StrokeBeforeFailure => "stroke-before-failure",
            Self::ResonantAmplitude => "resonant-amplitude",
            Self::NaturalFrequency => "natural-frequency",
            Self::CriticalVoltage => "critical-voltage",
        }
    }

    /// The objective with what it needs from `at`; an error names the missing or non-finite
    /// value (`voltage`, `amplitude`, `bias`, `target`).
    pub fn with(self, at: Operating) -> Result<Objective, SceneError> {
        let need = |v: Option<f64>, key: &str| match v {
            Some(x) if x.is_finite() => Ok(x),
            Some(x) => Err(SceneError::invalid(key, x, "a finite number")),
            None => Err(SceneError::missing(
                key,
                format!("the objective {} needs it", self.name()),
            )),
        };
        let bias = need(Some(at.bias.unwrap_or(0.0)), "bias")?;
        Ok(match self {
            Self::StaticStroke => Objective::StaticStroke {
                voltage: need(at.voltage, "voltage")?,
            },
            Self::StrokeBeforeFailure => Objective::StrokeBeforeFailure,
            Self::ResonantAmplitude => Objective::ResonantAmplitude {
                amplitude: need(at.amplitude, "amplitude")?,
                bias,
            },
            Self::NaturalFrequency => Objective::NaturalFrequency {
                target: need(at.target, "target")?,
                bias,
            },
            Self::CriticalVoltage => Objective::CriticalVoltage,
        })
    }
}

/// What a design is judged by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// D − D0 at `voltage` (V), maximised.
    StaticStroke {
        /// The operating voltage, in V.
        voltage: f64,
    },
    /// The largest static D − D0 before the first failure, maximised.
    StrokeBeforeFailure,
    /// The steady amplitude at resonance under Φac = `amplitude` and Φdc = `bias` (V),
    /// maximised.
    ResonantAmplitude {
        /// Φac, in V.
        amplitude: f64,
        /// Φdc, in V.
        bias: f64,
    },
    /// |f_n(Φdc = `bias`) − `target`| (Hz), minimised.
    NaturalFrequency {
        /// The frequency wanted, in Hz.
        target: f64,
        /// Φdc, in V.
        bias: f64,
    },
    /// The first static failure voltage (V), maximised.
    CriticalVoltage,
}

impl Objective {
    /// The operating voltage the margin refers to, where the objective has one.
    pub(crate) fn operating_voltage(self) -> Option<f64> {
        match self {
            Self::StaticStroke { voltage } => Some(voltage.abs()),
            Self::ResonantAmplitude { amplitude, bias } => Some(bias.abs() + amplitude.abs()),
            Self::NaturalFrequency { bias, .. } => Some(bias.abs()).filter(|v| *v > 0.0),
            Self::StrokeBeforeFailure | Self::CriticalVoltage => None,
        }
    }

    /// The factor from the objective's value (m, Hz or V) to what the optimiser minimises
    /// (strokes in mm and voltages in kV, negated so that larger is better; Hz from the
    /// target as it is), so every objective is of order one.
    fn scale(self) -> f64 {
        match self {
            Self::NaturalFrequency { .. } => 1.0,
            Self::CriticalVoltage => -1e-3,
            _ => -1e3,
        }
    }
}

/// One key's box.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The numeric scene key.
    pub key: String,
    /// The lower end.
    pub low: f64,
    /// The upper end.
    pub high: f64,
}

/// The best design found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Optimum {
    /// Each key's value, in the order asked.
    pub parameters: Vec<(String, f64)>,
    /// The objective there (m for strokes and amplitudes, Hz from the target for tuning, V for
    /// the critical voltage).
    pub objective: f64,
    /// The first static failure voltage of the design, in V.
    pub critical_voltage: f64,
    /// Whether the margin constraint holds with equality (within 1e-3).
    pub margin_active: bool,
    /// Evaluations of the objective over all starts.
    pub evaluations: usize,
    /// The starts run.
    pub starts: usize,
}

/// Why there is no optimum.
#[derive(Debug, Error)]
pub enum OptimiseError {
    /// A key, a box or an option is wrong (exit 2).
    #[error(transparent)]
    Input(#[from] SceneError),
    /// No design of the box meets the margin and is valid (exit 1).
    #[error("no design in the box is valid and meets the margin: {0}")]
    Infeasible(NoDesign),
}

/// Why a search of the box found no design.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NoDesign {
    /// No start of an optimisation ended on a valid design above the margin.
    #[error(
        "none of {starts} starts ended on a valid design with a first failure at least {margin} times the operating voltage"
    )]
    BelowMargin {
        /// COBYLA starts.
        starts: usize,
        /// The margin K on the operating voltage.
        margin: f64,
    },
    /// No start found an end of a Pareto front (`end`: which end).
    #[error(
        "{end}: none of {starts} starts ended on a valid design with a first failure above the operating voltage"
    )]
    NoEnd {
        /// "the best design for the objective" or "the design of the largest critical voltage".
        end: &'static str,
        /// COBYLA starts.
        starts: usize,
    },
    /// No start of a front's point found a valid design above its floor.
    #[error("no valid design of {starts} starts fails above {floor} V")]
    BelowFloor {
        /// COBYLA starts.
        starts: usize,
        /// The floor on the first failure voltage, in V.
        floor: f64,
    },
    /// The front's most robust design has no value of the objective.
    #[error(
        "the design of the largest critical voltage ({critical_voltage} V) has no answer for the objective"
    )]
    NoObjective {
        /// Its first failure voltage, in V.
        critical_voltage: f64,
    },
}

/// The value a failed evaluation counts as: far worse than any design.
const WORST: f64 = 1e6;

/// What one design gives: the objective to minimise, the constraint (≥ 0 when met) and its
/// critical voltage (V).
type Judged = (f64, f64, f64);

/// What one design gives ([`Judged`]), its first failure voltage at least `floor` (V) where
/// there is one; `None` for a design without an answer.
fn judge(
    scene: &Scene,
    vary: &[Vary],
    objective: Objective,
    floor: Option<f64>,
    x: &[f64],
) -> Option<Judged> {
    let mut s = scene.clone();
    for (v, u) in vary.iter().zip(x) {
        s.set(&v.key, v.low + (v.high - v.low) * u.clamp(0.0, 1.0))
            .ok()?;
    }
    let a = s.actuator().ok()?;
    let fail = failure(&a, &FailureOptions::default()).ok()?;
    let constraint = floor.map_or(0.0, |v| fail.voltage / v - 1.0);
    let raw = match objective {
        Objective::StaticStroke { voltage } => {
            if voltage.abs() >= fail.voltage {
                return Some((WORST, constraint, fail.voltage));
            }
            let e = equilibrium(&a, voltage, &EquilibriumOptions::default()).ok()?;
            e.position - a.reference_position()
        }
        Objective::StrokeBeforeFailure => fail.displacement,
        Objective::CriticalVoltage => fail.voltage,
        Objective::ResonantAmplitude { amplitude, bias } => {
            let model = s.model().ok()?;
            let fn0 = natural_frequency(&model.oscillator(), bias).ok()?.frequency;
            let centre = if bias == 0.0 { 0.5 * fn0 } else { fn0 };
            let f: Vec<f64> = (0..17)
                .map(|i| centre * (0.8 + 0.025 * f64::from(i)))
                .collect();
            let drive = SineDrive::new(SineVoltages { bias, amplitude }).ok()?;
            let r = frequency_response(&model, &drive, &f, &ResponseOptions::default()).ok()?;
            r.resonance.amplitude
        }
        Objective::NaturalFrequency { target, bias } => {
            let model = s.model().ok()?;
            (natural_frequency(&model.oscillator(), bias).ok()?.frequency - target).abs()
        }
    };
    Some((raw * objective.scale(), constraint, fail.voltage))
}

/// `o`'s design judged for `objective` (a design another objective found, say), its first
/// failure at least `floor` (V); `None` where it has no answer or misses the floor.
pub(crate) fn judged(
    scene: &Scene,
    vary: &[Vary],
    objective: Objective,
    floor: Option<f64>,
    o: &Optimum,
) -> Option<Optimum> {
    let x: Vec<f64> = vary
        .iter()
        .zip(&o.parameters)
        .map(|(v, (_, p))| (p - v.low) / (v.high - v.low))
        .collect();
    let (value, constraint, critical) = judge(scene, vary, objective, floor, &x)?;
    (constraint >= -1e-9 && value < WORST).then(|| Optimum {
        parameters: o.parameters.clone(),
        objective: value / objective.scale(),
        critical_voltage: critical,
        margin_active: floor.is_some() && constraint.abs() < 1e-3,
        evaluations: o.evaluations + 1,
        starts: o.starts,
    })
}

/// The i-th point of the Halton sequence in `dim` dimensions (bases 2, 3, 5, 7, 11, …).
fn halton(i: usize, dim: usize) -> Vec<f64> {
    const PRIMES: [usize; 10] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29];
    (0..dim)
        .map(|d| {
            let b = PRIMES[d % PRIMES.len()];
            let (mut f, mut r, mut n) = (1.0, 0.0, i + 1);
            while n > 0 {
                #[allow(clippy::cast_precision_loss)]
                let bf = b as f64;
                f /= bf;
                #[allow(clippy::cast_precision_loss)]
                let digit = (n % b) as f64;
                r += f * digit;
                n /= b;
            }
            r
        })
        .collect()
}

/// Checks the box: at least one key, each numeric, in the scene, distinct, of the design
/// (not `drive.*` or `solver.*`), with finite LO < HI.
pub fn check_box(scene: &Scene, vary: &[Vary]) -> Result<(), SceneError> {
    if vary.is_empty() {
        return Err(SceneError::invalid(
            "vary",
            "(none)",
            "at least one KEY=LO:HI",
        ));
    }
    for (i, v) in vary.iter().enumerate() {
        scene.check_key_in(&v.key, "vary")?;
        if vary[..i].iter().any(|w| w.key == v.key)
            || v.key.starts_with("drive.")
            || v.key.starts_with("solver.")
        {
            return Err(SceneError::invalid(
                "vary",
                format!("{:?}", v.key),
                "distinct keys of the design (not drive.* or solver.*)",
            ));
        }
        if !(v.low.is_finite() && v.high.is_finite() && v.low < v.high) {
            return Err(SceneError::invalid(
                format!("vary.{}", v.key),
                format!("{}:{}", v.low, v.high),
                "LO:HI, finite, with LO < HI",
            ));
        }
    }
    Ok(())
}

/// Checks a margin: finite and at least 1.
pub fn check_margin(margin: f64) -> Result<(), SceneError> {
    if margin.is_finite() && margin >= 1.0 {
        Ok(())
    } else {
        Err(SceneError::invalid(
            "margin",
            margin,
            "a factor of at least 1",
        ))
    }
}

/// The best design of `scene` over the box `vary` for `objective` under the margin `margin`
/// (K ≥ 1; 1 for none), from `starts` COBYLA runs (at least one), in parallel. Errors: a key
/// that is not numeric, not in the scene, repeated, or a drive or solver key; a box with
/// LO ≥ HI or not finite; a margin below 1; no feasible design found.
pub fn optimise(
    scene: &Scene,
    vary: &[Vary],
    objective: Objective,
    margin: f64,
    starts: usize,
) -> Result<Optimum, OptimiseError> {
    check_box(scene, vary)?;
    check_margin(margin)?;
    let floor = objective.operating_voltage().map(|v| margin * v);
    search(scene, vary, objective, floor, starts)
        .map_err(|starts| OptimiseError::Infeasible(NoDesign::BelowMargin { starts, margin }))
}

/// The best design for `objective` whose first failure voltage is at least `floor` (V), from
/// `starts` COBYLA runs; the box is checked. `Err(starts)` where no start ends on a feasible
/// design.
pub(crate) fn search(
    scene: &Scene,
    vary: &[Vary],
    objective: Objective,
    floor: Option<f64>,
    starts: usize,
) -> Result<Optimum, usize> {
    let dim = vary.len();
    let starts = starts.max(1);
    let run = |x0: Vec<f64>| {
        // COBYLA asks for the objective and the constraint at the same point one after the
        // other: one evaluation of the design answers both.
        let last: std::cell::RefCell<Option<(Vec<f64>, Option<Judged>)>> =
            std::cell::RefCell::new(None);
        let evaluations = std::cell::Cell::new(0_usize);
        let at = |x: &[f64]| {
            let mut last = last.borrow_mut();
            match last.as_ref() {
                Some((y, j)) if y.as_slice() == x => *j,
                _ => {
                    evaluations.set(evaluations.get() + 1);
                    let j = judge(scene, vary, objective, floor, x);
                    *last = Some((x.to_vec(), j));
                    j
                }
            }
        };
        let f = |x: &[f64], (): &mut ()| at(x).map_or(WORST, |j| j.0);
        let c = |x: &[f64], (): &mut ()| at(x).map_or(-1.0, |j| j.1);
        let cons: Vec<&dyn Func<()>> = vec![&c];
        let tols = StopTols {
            xtol_abs: vec![1e-7; dim],
            ftol_rel: 1e-10,
            ..StopTols::default()
        };
        let out = minimize(
            f,
            &x0,
            &vec![(0.0, 1.0); dim],
            &cons,
            (),
            400,
            RhoBeg::All(0.1),
            Some(tols),
        );
        let x = match out {
            Ok((_, x, _)) | Err((_, x, _)) => x,
        };
        (x, evaluations.get())
    };
    let results: Vec<(Vec<f64>, usize)> = (0..starts)
        .into_par_iter()
        .map(|i| run(halton(i, dim)))
        .collect();
    let evaluations = results.iter().map(|r| r.1).sum();
    let best = results
        .iter()
        .filter_map(|(x, _)| {
            let (value, constraint, critical) = judge(scene, vary, objective, floor, x)?;
            (constraint >= -1e-9 && value < WORST).then_some((x, value, constraint, critical))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let Some((x, value, constraint, critical)) = best else {
        return Err(starts);
    };
    let parameters = vary
        .iter()
        .zip(x)
        .map(|(v, u)| (v.key.clone(), v.low + (v.high - v.low) * u.clamp(0.0, 1.0)))
        .collect();
    Ok(Optimum {
        parameters,
        objective: value / objective.scale(),
        critical_voltage: critical,
        margin_active: floor.is_some() && constraint.abs() < 1e-3,
        evaluations,
        starts,
    })
}
