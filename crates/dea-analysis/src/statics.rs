//! Static actuation (Fig. 3b, Fig. 4): equilibria, the static curve and displacement maps.
//!
//! The restoring force is affine in Φ², R = r0(D) + Φ² r1(D) with r1 < 0, so the voltage that
//! holds the block at D is exactly Φ(D) = √(−r0/r1) (`Actuator::static_voltage`). The static
//! curve is traced by stepping D from D0 to the end of the travel, with no root finding and no
//! time stepping. The displacement at a given voltage is the first root of R(D, Φ) above D0,
//! bracketed by a scan of the path and polished by a safeguarded Newton iteration; an
//! equilibrium is stable where ∂R/∂D > 0.

use dea_dynamics::{Actuator, ForceSplit};
use serde::{Deserialize, Serialize};

use dea_numerics::check;
use dea_numerics::roots::newton_bracketed;

use crate::error::AnalysisError;

/// One equilibrium of the block.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Equilibrium {
    /// Φ, in V.
    pub voltage: f64,
    /// D, in m.
    pub position: f64,
    /// D − D0, in m.
    pub displacement: f64,
    /// λa(r), the active film's radial stretch.
    pub active_radial_stretch: f64,
    /// λp(r), the passive film's radial stretch.
    pub passive_radial_stretch: f64,
    /// ∂R/∂D at (D, Φ), in N/m.
    pub stiffness: f64,
    /// Whether the equilibrium is stable (stiffness > 0).
    pub stable: bool,
}

impl Equilibrium {
    fn new(a: &Actuator, s: &ForceSplit, position: f64, voltage: f64) -> Self {
        let k = s.stiffness(voltage);
        Self {
            voltage,
            position,
            displacement: position - a.reference_position(),
            active_radial_stretch: s.active.radial_stretch,
            passive_radial_stretch: s.passive.radial_stretch,
            stiffness: k,
            stable: k > 0.0,
        }
    }
}

/// Options of the equilibrium search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EquilibriumOptions {
    /// Segments of the path scanned for the first sign change of R (a fold could hide a root
    /// from a coarser scan; this model has none, see docs/numerics.md).
    pub scan_segments: usize,
    /// Tolerance on D as a fraction of L0.
    pub tolerance: f64,
}

impl EquilibriumOptions {
    /// Checks every option: at least one scan segment and a positive tolerance.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        check::at_least_one("scan_segments", self.scan_segments)?;
        check::positive("tolerance", self.tolerance)?;
        Ok(())
    }
}

impl Default for EquilibriumOptions {
    fn default() -> Self {
        Self {
            scan_segments: 16,
            tolerance: 1e-13,
        }
    }
}

/// The equilibrium at voltage Φ (`voltage`, V) on the branch that starts at D0: the first
/// position above D0 where the restoring force vanishes. Φ and −Φ give the same equilibrium.
///
/// # Example
/// ```
/// use dea_analysis::statics::{equilibrium, EquilibriumOptions};
/// use dea_dynamics::Actuator;
/// use approx::assert_relative_eq;
/// let a = Actuator::paper();
/// let eq = equilibrium(&a, 3e3, &EquilibriumOptions::default())?;
/// // The static inverse of the position gives the voltage back.
/// assert_relative_eq!(a.static_voltage(eq.position)?, 3e3, max_relative = 1e-9);
/// assert!(eq.stable && eq.displacement > 0.0);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn equilibrium(
    actuator: &Actuator,
    voltage: f64,
    options: &EquilibriumOptions,
) -> Result<Equilibrium, AnalysisError> {
    let phi = check::finite("voltage", voltage)?;
    options.validate()?;
    let d0 = actuator.reference_position();
    let s0 = actuator.split(d0)?;
    if phi == 0.0 {
        return Ok(Equilibrium::new(actuator, &s0, d0, phi));
    }
    let (_, end) = actuator.evaluable_travel();
    let l0 = actuator.geometry().support_length();
    let tol = options.tolerance * l0;
    // Scan for the first bracket [a, b] with R(a) < 0 ≤ R(b).
    let n = options.scan_segments;
    let mut a = d0;
    let mut b = None;
    for i in 1..=n {
        let d = along(d0, end, i, n);
        let s = actuator.split(d)?;
        if s.restoring_force(phi) >= 0.0 {
            b = Some(d);
            break;
        }
        a = d;
    }
    let Some(b) = b else {
        return Err(AnalysisError::NoEquilibrium {
            voltage: phi,
            max_voltage: actuator.static_voltage(end)?,
            end_position: end,
        });
    };
    // Newton on R(D, Φ), safeguarded by the bracket; 100 iterations bisect any bracket below
    // the tolerance.
    let d = newton_bracketed(
        |d| {
            let s = actuator.split(d)?;
            Ok::<_, AnalysisError>((s.restoring_force(phi), s.stiffness(phi)))
        },
        (a, b),
        tol,
        100,
    )?;
    let s = actuator.split(d)?;
    Ok(Equilibrium::new(actuator, &s, d, phi))
}

/// The static curve, exactly: `points` equilibria at positions spaced evenly from D0 to the end
/// of the travel, each with the voltage Φ(D) that holds it. `points` ≥ 2.
///
/// # Example
/// ```
/// use dea_analysis::statics::static_curve;
/// use dea_dynamics::Actuator;
/// let curve = static_curve(&Actuator::paper(), 1000)?;
/// assert_eq!(curve.len(), 1000);
/// assert_eq!(curve[0].voltage, 0.0);
/// // Voltage rises along the path (no fold in this model).
/// assert!(curve.windows(2).all(|w| w[1].voltage > w[0].voltage));
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn static_curve(actuator: &Actuator, points: usize) -> Result<Vec<Equilibrium>, AnalysisError> {
    let (_, end) = actuator.evaluable_travel();
    static_curve_between(actuator, actuator.reference_position(), end, points)
}

/// The static curve from D0 up to the equilibrium at `max_voltage` (V), `points` ≥ 2
/// equilibria evenly spaced in D.
///
/// # Example
/// ```
/// use dea_analysis::statics::static_curve_to_voltage;
/// use dea_dynamics::Actuator;
/// let c = static_curve_to_voltage(&Actuator::paper(), 5e3, 50)?;
/// assert!((c[49].voltage / 5e3 - 1.0).abs() < 1e-9);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn static_curve_to_voltage(
    actuator: &Actuator,
    max_voltage: f64,
    points: usize,
) -> Result<Vec<Equilibrium>, AnalysisError> {
    let top = equilibrium(actuator, max_voltage, &EquilibriumOptions::default())?;
    static_curve_between(
        actuator,
        actuator.reference_position(),
        top.position,
        points,
    )
}

fn static_curve_between(
    actuator: &Actuator,
    from: f64,
    to: f64,
    points: usize,
) -> Result<Vec<Equilibrium>, AnalysisError> {
    check::count("points", points, 2, usize::MAX, "at least 2")?;
    (0..points)
        .map(|i| {
            let d = along(from, to, i, points - 1);
            let s = actuator.split(d)?;
            // The first point is D0 itself, where the holding voltage is zero.
            let phi = if i == 0 {
                Some(0.0)
            } else {
                s.holding_voltage()
            };
            let phi = phi.ok_or(AnalysisError::Dynamics(
                dea_dynamics::DynamicsError::NoStaticVoltage {
                    position: d,
                    mechanical: s.mechanical,
                },
            ))?;
            Ok(Equilibrium::new(actuator, &s, d, phi))
        })
        .collect()
}

/// The point i/n of the way from `from` to `to`, landing on `to` exactly at i = n whatever the
/// rounding (a position just past the end of the travel is not a position of the model).
pub(crate) fn along(from: f64, to: f64, i: usize, n: usize) -> f64 {
    if i >= n {
        to
    } else {
        #[allow(clippy::cast_precision_loss)]
        let t = i as f64 / n as f64;
        from + (to - from) * t
    }
}
