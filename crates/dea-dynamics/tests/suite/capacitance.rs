//! The active film's capacitance against the force balance it must be consistent with: the
//! electrostatic part of the restoring force is −½ Φ² dC/dD, and the potential's electrostatic
//! energy is ½ C Φ², over the whole valid design space; and a flat film's closed form. The
//! membrane's: the flat annulus is a plate capacitor, and its force and capacitance obey the
//! reciprocity of its free energy, ∂F/∂(Φ²) = −½ ∂C/∂D.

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

/// The paper's active film as a membrane.
fn membrane_film() -> dea_dynamics::membrane::MembraneFilm {
    dea_dynamics::membrane::MembraneFilm::new(
        &dea_material::Material::oppo_band_8003(),
        0.224e-3,
        1.5,
        0.015,
        0.035,
    )
    .unwrap()
}

/// A flat membrane (D = 0) is the full annulus's plate capacitor: area π(B² − A²), thickness
/// H0/λ², C = ε π (B² − A²) λ² / H0; and the rule has converged at a deflected equilibrium.
#[test]
fn a_flat_membrane_is_the_full_annulus_plate_capacitor() {
    use dea_dynamics::membrane::MembraneOptions;
    let film = membrane_film();
    let o = MembraneOptions::default();
    let eps = dea_material::Material::oppo_band_8003().permittivity();
    let flat = film.solve(0.0, 2000.0, &o, None).unwrap();
    let c = film.capacitance(&flat, o.tolerance).unwrap();
    let expected =
        eps * std::f64::consts::PI * (0.035_f64.powi(2) - 0.015_f64.powi(2)) * 2.25 / 0.224e-3;
    assert!((c / expected - 1.0).abs() < 1e-12, "{c} vs {expected}");
    let e = film.solve(0.014, 2000.0, &o, None).unwrap();
    let fine = film.capacitance_with(&e, o.tolerance, 1025).unwrap();
    let c = film.capacitance(&e, o.tolerance).unwrap();
    assert!((c / fine - 1.0).abs() < 1e-9, "{c} vs {fine}");
    // Deflected, the film is stretched thinner: more capacitance than flat.
    assert!(c > expected);
}

/// The film's free energy G(D, Φ) has ∂G/∂D = F and ∂G/∂(Φ²) = −½ C, so ∂F/∂(Φ²) = −½ ∂C/∂D:
/// the pull's change with the voltage squared against the capacitance's with the deflection,
/// both by central differences, at deflections and voltages across the paper's travel.
#[test]
fn the_membranes_force_and_capacitance_are_reciprocal() {
    use dea_dynamics::membrane::MembraneOptions;
    let film = membrane_film();
    let o = MembraneOptions {
        tolerance: 1e-12,
        ..MembraneOptions::default()
    };
    for (d, phi) in [(0.010, 1000.0), (0.014, 3000.0), (0.018, 5000.0)] {
        let u = phi * phi;
        let du = 0.02 * u;
        let pull = |u: f64| film.solve(d, u.sqrt(), &o, None).unwrap().force;
        let df_du = (pull(u + du) - pull(u - du)) / (2.0 * du);
        let h = 1e-5;
        let cap = |d: f64| {
            let e = film.solve(d, phi, &o, None).unwrap();
            film.capacitance(&e, o.tolerance).unwrap()
        };
        let dc_dd = (cap(d + h) - cap(d - h)) / (2.0 * h);
        assert!(
            (df_du / (-0.5 * dc_dd) - 1.0).abs() < 1e-5,
            "D {d}, {phi} V: dF/dPhi^2 {df_du} vs -dC/dD/2 {}",
            -0.5 * dc_dd
        );
    }
}
