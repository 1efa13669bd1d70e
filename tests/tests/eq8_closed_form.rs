//! The corrected Eq. 8 of the paper, written out literally in its closed Gent form (and its
//! neo-Hookean limit, J → ∞), against the workspace's general force balance (material trait +
//! cone kinematics), over the design space.

#![allow(
    clippy::unwrap_used,
    clippy::float_cmp,
    clippy::panic,
    clippy::field_reassign_with_default,
    missing_docs
)]

use dea_dynamics::strategies::actuator;
use dea_material::{ElasticModel, StrainEnergy};
use proptest::prelude::*;

/// f(λr, λc) of Eq. 8, corrected (see docs/errata.md, E2).
fn f(lr: f64, lc: f64, j: f64) -> f64 {
    (lr / lc - lr.powi(-3) * lc.powi(-3))
        / (1.0 - (lr * lr + lc * lc + lr.powi(-2) * lc.powi(-2) - 3.0) / j)
}

proptest! {
    #[test]
    fn general_force_balance_is_eq8(a in actuator(), u in 0.05..0.95_f64, v in 0.0..1.0_f64) {
        // Eq. 8 is Gent's; a neo-Hookean film is its limit J → ∞, where the Gent factor is 1.
        let (mu, j) = match *a.material().elastic() {
            ElasticModel::Gent(gent) => (gent.shear_modulus(), gent.limiting_stretch()),
            ElasticModel::NeoHookean(n) => (n.shear_modulus(), f64::INFINITY),
        };
        let g = a.geometry();
        let (lo, hi) = a.travel();
        let d = lo + u * (hi - lo);
        let (big_a, w, l0, h0) = (g.block_radius(), g.film_width(), g.support_length(), g.thickness());
        let (la, lp) = (g.active_prestretch(), g.passive_prestretch());
        let eps = a.material().permittivity();
        let phi = v * h0 * (mu / eps).sqrt();
        // Eqs. 5-6 and 8 exactly as corrected, times M.
        let lar = la * (1.0 + d * d / (w * w)).sqrt();
        let lpr = lp * (1.0 + (l0 - d) * (l0 - d) / (w * w)).sqrt();
        let sa = d / (d * d + w * w).sqrt();
        let sp = (l0 - d) / ((l0 - d) * (l0 - d) + w * w).sqrt();
        let pa = f(lar, la, j) * sa;
        let pp = f(lpr, lp, j) * sp;
        let el = eps * phi * phi / (mu * h0 * h0) * lar * la * sa;
        let mg = 2.0 * std::f64::consts::PI * big_a * h0 * mu * (pa - el - pp);
        let r = a.restoring_force(d, phi).unwrap();
        let scale = 2.0 * std::f64::consts::PI * big_a * h0 * mu * (pa.abs() + pp.abs() + el.abs());
        prop_assert!((r - mg).abs() <= 1e-9 * scale, "R {r} vs Eq. 8 {mg}");
    }
}
