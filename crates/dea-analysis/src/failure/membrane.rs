//! The static path of a membrane actuator (`dea_dynamics::membrane`), for the failure walk.
//!
//! At each position D of the block the holding voltage is the root in u = Φ² of
//! F_a(D, √u) − F_p(L0 − D): the active film's pull falls as the voltage rises, and a film
//! that can no longer be taut at (D, √u) pulls less than any taut one, so it bounds the root
//! from above. The critical voltages are the least over the active film's meridian at its
//! stretches there ([`dea_dynamics::membrane::LocalMargins`]), each with its place, so the walk
//! finds the first place anywhere on the film where a true stress reaches zero or the field
//! reaches the breakdown law.

use std::cell::Cell;

use dea_dynamics::membrane::{
    MembraneActuator, MembraneBalance, MembraneError, MembraneOptions, Start,
};

use super::{ModePlaces, PathPoint, StaticPath};
use crate::AnalysisError;

/// Points of the meridian scanned for the local margins (each extremum refined by a parabola:
/// the margins to about 10⁻⁶, as the membrane tests measure against a 4001-point scan).
const MERIDIAN_POINTS: usize = 65;

/// The static path of a membrane actuator, from its rest position D0 (Φ = 0) to the end of
/// the travel.
///
/// # Example
/// ```
/// use dea_analysis::failure::{first_failure, FailureMode, FailureOptions, MembranePath};
/// use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};
/// use dea_dynamics::Actuator;
/// let paper = Actuator::paper();
/// let a = MembraneActuator::new(paper.geometry(), paper.material())?;
/// let path = MembranePath::new(&a, MembraneOptions::default())?;
/// let f = first_failure(&path, &FailureOptions::default())?;
/// // The membrane breaks down at the block's rim, below the cone's 12.5 kV.
/// assert_eq!(f.mode, FailureMode::ElectricalBreakdown);
/// assert!(f.voltage > 10e3 && f.voltage < 12e3);
/// assert!(f.location.is_some_and(|p| p.radius < 1.01 * paper.geometry().block_radius()));
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
#[derive(Debug)]
pub struct MembranePath<'a> {
    actuator: &'a MembraneActuator,
    options: MembraneOptions,
    reference_position: f64,
    /// The last balance found, to start the next from: the walk moves in small steps of D.
    last: Cell<MembraneBalance>,
}

impl<'a> MembranePath<'a> {
    /// The path of `actuator`, each film solved to `options`.
    ///
    /// # Errors
    /// As `MembraneActuator::equilibrium` at Φ = 0.
    pub fn new(
        actuator: &'a MembraneActuator,
        options: MembraneOptions,
    ) -> Result<Self, AnalysisError> {
        let rest = actuator.equilibrium(0.0, &options)?;
        Ok(Self {
            actuator,
            options,
            reference_position: rest.position,
            last: Cell::new(rest),
        })
    }

    /// D0, the rest position, in m.
    #[must_use]
    pub fn reference_position(&self) -> f64 {
        self.reference_position
    }

    /// The balance at D under its holding voltage.
    ///
    /// # Errors
    /// A film that cannot be solved at D without a voltage (the end of the travel); a root
    /// that cannot be bracketed.
    pub fn holding(&self, position: f64) -> Result<MembraneBalance, AnalysisError> {
        const MAX_ITERATIONS: usize = 100;
        let (a, o) = (self.actuator, &self.options);
        let near = self.last.get();
        let passive = a.passive().solve(
            a.support_length() - position,
            0.0,
            o,
            Some(near.passive.start),
        )?;
        let pull = passive.force;
        let mut start: Start = near.active.start;
        // g(u) = F_a(D, √u) − F_p. A film that cannot be taut there pulls nothing; one that
        // cannot be solved at a voltage is taken as above the root, and the root found is
        // checked below, so that this cannot place it wrongly.
        let mut g =
            |u: f64| -> Result<f64, MembraneError> {
                match a.active().solve(position, u.sqrt(), o, Some(start)) {
                    Ok(e) => {
                        start = e.start;
                        Ok(e.force - pull)
                    }
                    Err(
                        MembraneError::NoTautMembrane { .. } | MembraneError::NotConverged { .. },
                    ) if u > 0.0 => Ok(-pull),
                    Err(e) => Err(e),
                }
            };
        let g0 = g(0.0)?;
        let u = if g0 <= 0.0 {
            // At or below D0 (within the force's tolerance): no voltage holds it.
            0.0
        } else {
            // The root of a near-linear g: Φ² grows about as D − D0 along the path.
            let d0 = self.reference_position;
            let mut hi = if near.voltage > 0.0 && near.position > d0 {
                (near.voltage * near.voltage * (position - d0) / (near.position - d0)).max(1.0)
            } else {
                (0.05 * a.active().flat_breakdown_voltage()?).powi(2)
            };
            let (mut lo, mut g_lo) = (0.0, g0);
            let mut g_hi = g(hi)?;
            let mut doublings = 0;
            while g_hi > 0.0 {
                (lo, g_lo) = (hi, g_hi);
                hi *= 2.0;
                g_hi = g(hi)?;
                doublings += 1;
                if doublings > 60 {
                    return Err(MembraneError::NoEquilibrium { voltage: hi.sqrt() }.into());
                }
            }
            // Regula falsi with the Illinois halving: superlinear on a near-linear g, and the
            // bracket held.
            let tolerance = 10.0 * o.tolerance * pull.abs();
            let mut side = 0;
            let mut u = hi;
            for _ in 0..MAX_ITERATIONS {
                u = hi - g_hi * (hi - lo) / (g_hi - g_lo);
                if !(u > lo && u < hi) {
                    u = 0.5 * (lo + hi);
                }
                let gu = g(u)?;
                if gu.abs() <= tolerance || hi - lo <= 1e-13 * hi {
                    break;
                }
                if gu > 0.0 {
                    (lo, g_lo) = (u, gu);
                    if side == 1 {
                        g_hi *= 0.5;
                    }
                    side = 1;
                } else {
                    (hi, g_hi) = (u, gu);
                    if side == -1 {
                        g_lo *= 0.5;
                    }
                    side = -1;
                }
            }
            u
        };
        let b = a.balance(position, u.sqrt(), o, Some(&near))?;
        if (b.restoring_force).abs() > 1e-6 * pull.abs() {
            return Err(MembraneError::NoEquilibrium { voltage: b.voltage }.into());
        }
        self.last.set(b);
        Ok(b)
    }
}

impl StaticPath for MembranePath<'_> {
    fn span(&self) -> (f64, f64) {
        let l0 = self.actuator.support_length();
        (self.reference_position, l0 * (1.0 - 1e-6))
    }

    fn point(&self, position: f64) -> Result<PathPoint, AnalysisError> {
        let b = self.holding(position)?;
        let m = self.actuator.active().local_margins(
            &b.active,
            MERIDIAN_POINTS,
            self.options.tolerance,
        )?;
        Ok(PathPoint {
            voltage: b.voltage,
            loss_of_tension: m.loss_of_tension_voltage,
            breakdown: m.breakdown_voltage,
            stiffness: b.stiffness,
            places: Some(ModePlaces {
                loss_of_tension: m.loss_of_tension_voltage_at,
                breakdown: m.breakdown_voltage_at,
            }),
        })
    }
}
