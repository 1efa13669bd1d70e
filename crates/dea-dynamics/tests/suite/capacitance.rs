//! The active film's capacitance against the force balance it must be consistent with: the
//! electrostatic part of the restoring force is −½ Φ² dC/dD, and the potential's electrostatic
//! energy is ½ C Φ², over the whole valid design space; and a flat film's closed form.

#![allow(clippy::unwrap_used, clippy::float_cmp, missing_docs)]

use dea_dynamics::Actuator;
use dea_dynamics::strategies::actuator;
use proptest::prelude::*;

/// A position inside the admissible travel, a fraction u of the way along it.
fn inside(a: &Actuator, u: f64) -> f64 {
    let (lo, hi) = a.travel();
    lo + u * (hi - lo)
}

proptest! {
    /// r1, the restoring force's part per volt squared, is −½ dC/dD: the force law and the
    /// capacitance are computed apart (the force from the film's tension and inclination,
    /// the capacitance from its volume and stretches).
    #[test]
    fn the_electrostatic_force_is_half_phi_squared_dc_dd(a in actuator(), u in 0.0..1.0_f64) {
        let d = inside(&a, u);
        let (_, r1) = a.force_terms(d).unwrap();
        let c = a.capacitance(d).unwrap();
        prop_assert!((-0.5 * c.slope - r1).abs() <= 1e-12 * r1.abs().max(1e-300),
            "-dC/dD/2 {} vs r1 {r1}", -0.5 * c.slope);
    }

    /// Π(D, Φ) − Π(D, 0) = −½ C Φ², and dC/dD is the derivative of C (a central difference).
    #[test]
    fn the_potentials_electrostatic_energy_is_half_c_phi_squared(
        a in actuator(), u in 0.02..0.98_f64, phi in 1.0..5e3_f64,
    ) {
        let d = inside(&a, u);
        let c = a.capacitance(d).unwrap();
        let (p1, p0) = (a.potential(d, phi).unwrap(), a.potential(d, 0.0).unwrap());
        let energy = 0.5 * c.capacitance * phi * phi;
        let rounding = 8.0 * f64::EPSILON * (p1.abs() + p0.abs());
        prop_assert!((p1 - p0 + energy).abs() <= 1e-12 * energy + rounding,
            "{} vs {}", p0 - p1, energy);
        let (lo, hi) = a.travel();
        let h = 1e-5 * (hi - lo);
        let fd = (a.capacitance(d + h).unwrap().capacitance
            - a.capacitance(d - h).unwrap().capacitance) / (2.0 * h);
        prop_assert!((fd - c.slope).abs() <= 1e-6 * c.slope.abs() + 1e-9 * c.capacitance / (hi - lo),
            "{fd} vs {}", c.slope);
    }
}

/// With the block on the active film's frame (D = 0) the film is flat at its pre-stretch:
/// the cone model's strip of area 2πA w, λp² thinner, C = ε 2πA w λp² / H0, and no slope.
#[test]
fn a_flat_film_is_a_plate_capacitor() {
    let a = Actuator::paper();
    let g = a.geometry();
    let c = a.capacitance(0.0).unwrap();
    let lp = g.active_prestretch();
    let expected = a.material().permittivity()
        * 2.0
        * std::f64::consts::PI
        * g.block_radius()
        * g.film_width()
        * lp
        * lp
        / g.thickness();
    assert!(
        (c.capacitance / expected - 1.0).abs() < 1e-14,
        "{} vs {expected}",
        c.capacitance
    );
    assert_eq!(c.slope, 0.0);
    assert!(a.capacitance(-1e-3).is_err());
}
