//! A Pareto front of an objective against the critical voltage: the designs of a box that no
//! other design of the box beats on both at once (a softer film strokes more at a voltage and
//! fails sooner, for instance).
//!
//! **How.** By ε-constraint on the critical voltage, with the optimiser of [`crate::optimise`]:
//! the two ends are the best design for the objective (whose first failure voltage V_lo must
//! only exceed the operating voltage) and the design of the largest first failure voltage
//! V_hi (by the `critical-voltage` objective); between them, at each floor V of `points`
//! spread evenly over [V_lo, V_hi] (or at the floors given), the best design for the
//! objective whose first failure is at least V. Each such optimum is weakly Pareto-optimal; a
//! point that another point of the front beats on both counts (an optimiser that stopped
//! short) is flagged `dominated`. Where V_hi ≤ V_lo the best design is also the most robust
//! and the front is that one design.

use rayon::prelude::*;

use crate::optimise::{
    NoDesign, Objective, OptimiseError, Optimum, Vary, check_box, judged, search,
};
use crate::{Scene, SceneError};

/// The most points a front may have.
pub const MAX_POINTS: usize = 200;

/// One point of a front.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoPoint {
    /// The floor on the first failure voltage, in V.
    pub floor: f64,
    /// The best design above the floor, or why there is none.
    pub optimum: Result<Optimum, NoDesign>,
    /// Whether another point of the front is at least as good on both counts and better on
    /// one.
    pub dominated: bool,
}

/// Where the floors of a front come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Floors {
    /// This many floors spread evenly between the ends (at least 2).
    Spread(usize),
    /// These floors, in V.
    Given(Vec<f64>),
}

/// The Pareto front of `objective` (one that is maximised: a stroke or an amplitude) against
/// the first static failure voltage over the box `vary`, `starts` COBYLA runs a point.
/// Errors: a bad box, an objective that is not maximised, a bad floor; no feasible design at
/// either end.
pub fn pareto_front(
    scene: &Scene,
    vary: &[Vary],
    objective: Objective,
    floors: &Floors,
    starts: usize,
) -> Result<Vec<ParetoPoint>, OptimiseError> {
    check_box(scene, vary)?;
    check(objective, floors)?;
    let base = objective.operating_voltage();
    let infeasible = |end: &'static str| {
        move |starts| OptimiseError::Infeasible(NoDesign::NoEnd { end, starts })
    };
    let at = |floor: f64| base.map_or(floor, |b| floor.max(b));
    let searched = |floor: f64| ParetoPoint {
        floor,
        optimum: search(scene, vary, objective, Some(at(floor)), starts)
            .map_err(|starts| NoDesign::BelowFloor { starts, floor }),
        dominated: false,
    };
    let mut points: Vec<ParetoPoint> = match floors {
        Floors::Given(v) => v.par_iter().map(|&f| searched(f)).collect(),
        Floors::Spread(n) => {
            let best = search(scene, vary, objective, base, starts)
                .map_err(infeasible("the best design for the objective"))?;
            let robust = search(scene, vary, Objective::CriticalVoltage, base, starts)
                .map_err(infeasible("the design of the largest critical voltage"))?;
            let (lo, hi) = (best.critical_voltage, robust.critical_voltage);
            // The ends are the two designs found: the floor at either end is met by one
            // design alone, which an optimiser from other starts rarely lands on exactly.
            let top = judged(scene, vary, objective, Some(at(hi)), &robust);
            let low_end = ParetoPoint {
                floor: lo,
                optimum: Ok(best),
                dominated: false,
            };
            if hi <= lo * (1.0 + 1e-9) {
                vec![low_end]
            } else {
                #[allow(clippy::cast_precision_loss)]
                let last = (n - 1) as f64;
                let inner: Vec<ParetoPoint> = (1..n - 1)
                    .into_par_iter()
                    .map(|i| {
                        #[allow(clippy::cast_precision_loss)]
                        let u = i as f64 / last;
                        searched(lo + (hi - lo) * u)
                    })
                    .collect();
                std::iter::once(low_end)
                    .chain(inner)
                    .chain(std::iter::once(ParetoPoint {
                        floor: hi,
                        optimum: top.ok_or(NoDesign::NoObjective {
                            critical_voltage: hi,
                        }),
                        dominated: false,
                    }))
                    .collect()
            }
        }
    };
    let found: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.optimum.as_ref().ok())
        .map(|o| (o.objective, o.critical_voltage))
        .collect();
    for p in &mut points {
        if let Ok(o) = &p.optimum {
            let (a, v) = (o.objective, o.critical_voltage);
            // Beaten on both counts by more than the optimiser's own tolerance.
            p.dominated = found.iter().any(|&(b, w)| {
                b >= a && w >= v && (b - a > 1e-6 * a.abs() || w - v > 1e-6 * v.abs())
            });
        }
    }
    Ok(points)
}

/// Checks a front's objective (one that is maximised) and floors (from 2 to [`MAX_POINTS`]
/// spread, or 1 to [`MAX_POINTS`] given voltages, finite and positive).
pub fn check(objective: Objective, floors: &Floors) -> Result<(), SceneError> {
    check_objective(objective)?;
    check_floors(floors)
}

fn check_objective(objective: Objective) -> Result<(), SceneError> {
    match objective {
        Objective::NaturalFrequency { .. } | Objective::CriticalVoltage => {
            Err(SceneError::invalid(
                "objective",
                if matches!(objective, Objective::CriticalVoltage) {
                    "critical-voltage"
                } else {
                    "natural-frequency"
                },
                "an objective that is maximised against the critical voltage: static-stroke, stroke-before-failure or resonant-amplitude",
            ))
        }
        _ => Ok(()),
    }
}

fn check_floors(floors: &Floors) -> Result<(), SceneError> {
    match floors {
        Floors::Spread(n) if (2..=MAX_POINTS).contains(n) => Ok(()),
        Floors::Spread(n) => Err(SceneError::invalid(
            "points",
            n,
            format!("from 2 to {MAX_POINTS}"),
        )),
        Floors::Given(v) if v.is_empty() || v.len() > MAX_POINTS => Err(SceneError::invalid(
            "floors",
            format!("({} values)", v.len()),
            format!("from 1 to {MAX_POINTS} voltages"),
        )),
        Floors::Given(v) => match v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
            Some(x) => Err(SceneError::invalid(
                "floors",
                x,
                "voltages, finite and positive",
            )),
            None => Ok(()),
        },
    }
}
