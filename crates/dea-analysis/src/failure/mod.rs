//! Failure along the static path (Fig. 5): loss of tension (Eq. 9), electrical breakdown
//! (Eq. 10) and pull-in (a fold of Φ(D)), whichever comes first.
//!
//! The path is walked from D0 towards the end of the travel in [`FailureOptions::steps`] even
//! steps in D. At each point the holding voltage Φ(D) is compared with the critical voltages of
//! the active film there, Φ_LT(D) and Φ_EB(D), and the stiffness ∂R/∂D at (D, Φ(D)) is watched:
//! it vanishes exactly where dΦ/dD does, which is the fold. The first margin to change sign is
//! then located by bisection to [`FailureOptions::tolerance`] × L0 in D. If none changes sign,
//! the mode is "none": the film survives to the end of the travel (the block reaches the frame
//! or the Gent lock-up first).
//!
//! The walk works on any [`StaticPath`], so the fold detector can be tested on a path built to
//! have one: for this model none was found (see docs/numerics.md). The cone's path is
//! [`ActuatorPath`], the membrane's [`MembranePath`] (its margins the least over the meridian,
//! each with its place); one walk serves both.
//!
//! [`failure_report`] walks on past the first failure to give each mode's own first voltage
//! on the path, or none where the mode is not met before the path ends (or can no longer be
//! followed: a membrane's film that cannot be solved past the first failure).

mod membrane;

use dea_dynamics::Actuator;
use dea_dynamics::membrane::Place;
use serde::{Deserialize, Serialize};

use dea_numerics::check;
use dea_numerics::roots::bisect;

use crate::error::AnalysisError;

pub use crate::error::FailureMode;
pub use membrane::MembranePath;

/// The first failure on a static path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// The mode.
    pub mode: FailureMode,
    /// The critical voltage, in V (for `None`, the voltage at the end of the travel).
    pub voltage: f64,
    /// D at failure, in m.
    pub position: f64,
    /// D − D0 at failure, the largest actuation displacement, in m.
    pub displacement: f64,
    /// Where on the film it fails, for a path that knows (a membrane's); the cone's film is
    /// uniform.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub location: Option<Place>,
}

impl Failure {
    /// Refuses |Φ| (`voltage`, V) at or past this failure's voltage with
    /// [`AnalysisError::PastFailure`]; a path without a failure admits any voltage.
    ///
    /// # Errors
    /// As said.
    pub fn admit(&self, voltage: f64) -> Result<(), AnalysisError> {
        if self.mode != FailureMode::None && voltage.abs() >= self.voltage {
            return Err(AnalysisError::PastFailure {
                voltage,
                mode: self.mode,
                critical_voltage: self.voltage,
            });
        }
        Ok(())
    }
}

/// The first failure of a static path and each mode's own first crossing on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FailureReport {
    /// The first failure, as [`first_failure`] gives it.
    pub first: Failure,
    /// Where the holding voltage first meets the loss-of-tension voltage, if it does.
    pub loss_of_tension: Option<Failure>,
    /// Where it first meets the breakdown voltage, if it does.
    pub breakdown: Option<Failure>,
    /// Where the path first folds (pull-in), if it does.
    pub pull_in: Option<Failure>,
}

/// Options of the failure walk: the trade of speed for accuracy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FailureOptions {
    /// Even steps of the walk in D (more steps resolve margins that cross twice within a
    /// step; the crossing itself is located by bisection whatever the step).
    pub steps: usize,
    /// Tolerance of the located crossing in D, as a fraction of the path's length.
    pub tolerance: f64,
    /// Tolerance of the located crossing in the failing margin: the relative gap between the
    /// critical voltage and the holding voltage (or the relative stiffness, for a fold).
    /// Near D0 the voltage rises as √(D − D0), so a tolerance in D alone does not fix the
    /// voltage; bisection goes on until both hold, or D can no longer be split.
    pub margin_tolerance: f64,
}

impl FailureOptions {
    /// Checks every option: at least one step and positive tolerances.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        check::at_least_one("steps", self.steps)?;
        check::positive("tolerance", self.tolerance)?;
        check::positive("margin_tolerance", self.margin_tolerance)?;
        Ok(())
    }
}

impl Default for FailureOptions {
    fn default() -> Self {
        Self {
            steps: 64,
            tolerance: 1e-10,
            margin_tolerance: 1e-9,
        }
    }
}

/// One point of a static path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// The voltage that holds the block there, in V.
    pub voltage: f64,
    /// The loss-of-tension voltage there, in V.
    pub loss_of_tension: f64,
    /// The breakdown voltage there, in V.
    pub breakdown: f64,
    /// The stiffness at that voltage, in N/m: positive on a rising branch of Φ(D).
    pub stiffness: f64,
    /// Where on the film each critical voltage is met, for a path that knows.
    pub places: Option<ModePlaces>,
}

/// Where on a film its two critical voltages are the least.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModePlaces {
    /// The loss-of-tension voltage's place.
    pub loss_of_tension: Place,
    /// The breakdown voltage's place.
    pub breakdown: Place,
}

/// A static path parametrised by the block position.
pub trait StaticPath {
    /// The first and last positions of the path, in m.
    fn span(&self) -> (f64, f64);
    /// The path at position D (`position`, m).
    fn point(&self, position: f64) -> Result<PathPoint, AnalysisError>;
}

/// The static path of an actuator: from D0 to the end of the travel.
#[derive(Debug, Clone, Copy)]
pub struct ActuatorPath<'a>(pub &'a Actuator);

impl StaticPath for ActuatorPath<'_> {
    fn span(&self) -> (f64, f64) {
        (self.0.reference_position(), self.0.evaluable_travel().1)
    }

    fn point(&self, position: f64) -> Result<PathPoint, AnalysisError> {
        let a = self.0;
        let s = a.split(position)?;
        let phi = s.holding_voltage().unwrap_or(0.0);
        let critical = a.critical_voltages_of(&s.active)?;
        Ok(PathPoint {
            voltage: phi,
            loss_of_tension: critical.loss_of_tension,
            breakdown: critical.breakdown,
            stiffness: s.stiffness(phi),
            places: None,
        })
    }
}

/// The three margins, each positive while the film holds and each relative:
/// (Φ_LT − Φ)/Φ_LT, (Φ_EB − Φ)/Φ_EB, and the stiffness over the stiffness at the start.
fn margins(p: &PathPoint, k0: f64) -> [f64; 3] {
    let rel = |crit: f64| {
        if crit > 0.0 {
            (crit - p.voltage) / crit
        } else {
            -1.0
        }
    };
    [rel(p.loss_of_tension), rel(p.breakdown), p.stiffness / k0]
}

const MODES: [FailureMode; 3] = [
    FailureMode::LossOfTension,
    FailureMode::ElectricalBreakdown,
    FailureMode::PullIn,
];

/// The first failure of an actuator on its static path.
///
/// # Example
/// ```
/// use dea_analysis::failure::{failure, FailureMode, FailureOptions};
/// use dea_dynamics::Actuator;
/// let f = failure(&Actuator::paper(), &FailureOptions::default())?;
/// // The paper's actuator breaks down at about 12.5 kV, about 2 mm above D0.
/// assert_eq!(f.mode, FailureMode::ElectricalBreakdown);
/// assert!(f.voltage > 10e3 && f.voltage < 14e3);
/// assert!(f.displacement > 1e-3 && f.displacement < 3e-3);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn failure(actuator: &Actuator, options: &FailureOptions) -> Result<Failure, AnalysisError> {
    first_failure(&ActuatorPath(actuator), options)
}

/// The first failure on any static path.
///
/// # Example
/// ```
/// use dea_analysis::failure::{first_failure, FailureMode, FailureOptions, PathPoint, StaticPath};
/// use dea_analysis::AnalysisError;
/// // A path whose holding voltage Φ = 1 kV × D/mm meets a breakdown voltage of 2.5 kV.
/// struct Line;
/// impl StaticPath for Line {
///     fn span(&self) -> (f64, f64) { (0.0, 0.01) }
///     fn point(&self, d: f64) -> Result<PathPoint, AnalysisError> {
///         Ok(PathPoint { voltage: 1e6 * d, loss_of_tension: 1e9, breakdown: 2.5e3, stiffness: 1.0, places: None })
///     }
/// }
/// let f = first_failure(&Line, &FailureOptions::default())?;
/// assert_eq!(f.mode, FailureMode::ElectricalBreakdown);
/// assert!((f.position - 2.5e-3).abs() < 1e-11);
/// # Ok::<(), AnalysisError>(())
/// ```
pub fn first_failure(
    path: &impl StaticPath,
    options: &FailureOptions,
) -> Result<Failure, AnalysisError> {
    Ok(walk(path, options, false)?.first)
}

/// The first failure on any static path and each mode's own first crossing: the walk of
/// [`first_failure`] goes on to the end of the path. A point that cannot be evaluated after
/// the first failure ends it there, the modes not yet met left as none.
///
/// # Example
/// ```
/// use dea_analysis::failure::{failure_report, FailureMode, FailureOptions, ActuatorPath};
/// use dea_dynamics::Actuator;
/// let r = failure_report(&ActuatorPath(&Actuator::paper()), &FailureOptions::default())?;
/// // The paper's film breaks down first; it would lose tension later on the same path.
/// assert_eq!(r.first.mode, FailureMode::ElectricalBreakdown);
/// assert_eq!(r.breakdown, Some(r.first));
/// assert!(r.loss_of_tension.is_none_or(|l| l.position > r.first.position));
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn failure_report(
    path: &impl StaticPath,
    options: &FailureOptions,
) -> Result<FailureReport, AnalysisError> {
    walk(path, options, true)
}

/// The walk of [`first_failure`] (to the first failure) and [`failure_report`] (`all`: to the
/// end of the path).
fn walk(
    path: &impl StaticPath,
    options: &FailureOptions,
    all: bool,
) -> Result<FailureReport, AnalysisError> {
    options.validate()?;
    let (start, end) = path.span();
    let steps = options.steps;
    let tol = options.tolerance * (end - start).abs().max(f64::MIN_POSITIVE);
    let p0 = path.point(start)?;
    // The stiffness at the start sets the scale of the fold margin; a path that starts
    // unstable has pulled in already.
    let k0 = if p0.stiffness > 0.0 {
        p0.stiffness
    } else {
        1.0
    };
    // At the crossing the holding voltage equals the critical one. The critical voltage varies
    // slowly with D where the holding voltage may not (it rises as √(D − D0) near D0), so it
    // is the better-conditioned value to report.
    let failed_at = |position: f64, j: usize, p: &PathPoint| Failure {
        mode: MODES[j],
        voltage: match MODES[j] {
            FailureMode::LossOfTension => p.loss_of_tension,
            FailureMode::ElectricalBreakdown => p.breakdown,
            _ => p.voltage,
        },
        position,
        displacement: position - start,
        location: p.places.and_then(|at| match MODES[j] {
            FailureMode::LossOfTension => Some(at.loss_of_tension),
            FailureMode::ElectricalBreakdown => Some(at.breakdown),
            _ => None,
        }),
    };
    let mut found: [Option<Failure>; 3] = [None; 3];
    let m0 = margins(&p0, k0);
    for (j, &m) in m0.iter().enumerate() {
        if m <= 0.0 {
            found[j] = Some(failed_at(start, j, &p0));
        }
    }
    let mut prev = (start, m0);
    for i in 1..=steps {
        if found.iter().any(Option::is_some) && !all {
            break;
        }
        let d = crate::statics::along(start, end, i, steps);
        // Locate each mode's first crossing in this step.
        let mut step = || -> Result<[f64; 3], AnalysisError> {
            let m = margins(&path.point(d)?, k0);
            for (j, &mj) in m.iter().enumerate() {
                if mj <= 0.0 && found[j].is_none() {
                    let at = locate(path, k0, j, (prev.0, d), (tol, options.margin_tolerance))?;
                    found[j] = Some(failed_at(at, j, &path.point(at)?));
                }
            }
            Ok(m)
        };
        match step() {
            Ok(m) => prev = (d, m),
            // Past the first failure, a path that can no longer be followed ends the walk.
            Err(_) if found.iter().any(Option::is_some) => break,
            Err(e) => return Err(e),
        }
    }
    let first = match found
        .iter()
        .flatten()
        .min_by(|a, b| a.position.total_cmp(&b.position))
    {
        Some(f) => *f,
        None => {
            let p = path.point(end)?;
            Failure {
                mode: FailureMode::None,
                voltage: p.voltage,
                position: end,
                displacement: end - start,
                location: None,
            }
        }
    };
    let [loss_of_tension, breakdown, pull_in] = found;
    Ok(FailureReport {
        first,
        loss_of_tension,
        breakdown,
        pull_in,
    })
}

/// The position in [lo, hi] where margin j falls to zero, the margin positive at lo and
/// non-positive at hi: bisection until the bracket is within `tol` in D and the margin at its
/// lower end within `margin_tol` of zero, or the bracket cannot be split further. Returns the
/// lower end, where the film still holds.
fn locate(
    path: &impl StaticPath,
    k0: f64,
    j: usize,
    (lo, hi): (f64, f64),
    (tol, margin_tol): (f64, f64),
) -> Result<f64, AnalysisError> {
    let margin = |d: f64| Ok::<_, AnalysisError>(margins(&path.point(d)?, k0)[j]);
    let m_lo = margin(lo)?;
    Ok(bisect(margin, (lo, hi), m_lo, tol, margin_tol)?.0)
}

/// Fails with `PastFailure` if a voltage of magnitude `voltage` (V) lies at or past the first
/// failure of the static path.
///
/// # Example
/// ```
/// use dea_analysis::failure::{check_below_failure, FailureOptions};
/// use dea_analysis::AnalysisError;
/// use dea_dynamics::Actuator;
/// let (a, o) = (Actuator::paper(), FailureOptions::default());
/// let f = check_below_failure(&a, 1e3, &o)?;
/// assert!(matches!(check_below_failure(&a, -f.voltage, &o), Err(AnalysisError::PastFailure { .. })));
/// # Ok::<(), AnalysisError>(())
/// ```
pub fn check_below_failure(
    actuator: &Actuator,
    voltage: f64,
    options: &FailureOptions,
) -> Result<Failure, AnalysisError> {
    let f = failure(actuator, options)?;
    f.admit(voltage)?;
    Ok(f)
}
