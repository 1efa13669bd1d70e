//! The viscous system diffsol integrates: x = (D − D0, Ḋ, z), with N = 2 + 4 a branch states,
//! its analytic Jacobian, and the failure events with the branches' tension.

use crate::Events;
use crate::events::ROOTS;
use crate::system::{ForceField, System};
use dea_material::StrainEnergy;

use super::ViscousModel;

/// The elastic force field with the branches of `viscous`, for N states.
pub(crate) struct ViscousField<'f, 'a, const N: usize> {
    pub(crate) field: &'f ForceField<'a>,
    pub(crate) viscous: &'f ViscousModel,
}

impl<const N: usize> ViscousField<'_, '_, N> {
    /// The branches' forces at the state x, continued at the nearest evaluable position past
    /// the travel like the elastic force; `None` (the failure kept) where they cannot be
    /// evaluated.
    pub(crate) fn branches(&self, x: &[f64]) -> Option<super::BranchForces> {
        let f = self.field;
        let d = (f.origin + x[0]).clamp(f.inner.0, f.inner.1);
        match self.viscous.branch_forces(d, &x[2..N]) {
            Ok(b) => Some(b),
            Err(e) => {
                f.fail(e);
                None
            }
        }
    }
}

impl<const N: usize> ViscousField<'_, '_, N> {
    /// J v, with the branches `b`, the elastic stiffness k and the damping z where J is taken.
    fn product(&self, b: &super::BranchForces, k: f64, z: f64, v: &[f64], y: &mut [f64]) {
        let coupling: f64 = (0..N - 2).map(|i| b.d_internal[i] * v[2 + i]).sum();
        y[0] = v[1];
        y[1] = -((k + b.d_position) * v[0] + coupling + z * v[1]) / self.viscous.model().mass();
        for i in 0..N - 2 {
            // The pair (i even, i + 1) of one film's branch.
            let first = i - i % 2;
            let [a, c] = b.rates_d_internal[i];
            y[2 + i] = b.rates_d_position[i] * v[0] + a * v[2 + first] + c * v[3 + first];
        }
    }
}

impl<const N: usize> System for ViscousField<'_, '_, N> {
    type Films = crate::Actuator;
    const N: usize = N;

    fn field(&self) -> &ForceField<'_> {
        self.field
    }

    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]) {
        let f = self.field;
        f.evaluations.set(f.evaluations.get() + 1);
        let r = f.force_only(f.origin + x[0], t);
        let Some(b) = self.branches(x) else {
            y.fill(0.0);
            return;
        };
        y[0] = x[1];
        y[1] = -(r + b.force + f.damping(t) * x[1]) / self.viscous.model().mass();
        y[2..N].copy_from_slice(&b.rates[..N - 2]);
    }

    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        let f = self.field;
        f.jacobians.set(f.jacobians.get() + 1);
        let (_, k) = f.force(f.origin + x[0], t);
        let Some(b) = self.branches(x) else {
            y.fill(0.0);
            return;
        };
        self.product(&b, k, f.damping(t), v, y);
    }

    /// The N columns (or the leading ones asked for) from one evaluation of the force and the
    /// branches: J e_c by [`ViscousField::product`], as [`System::jacobian`] gives it.
    fn jacobian_columns(&self, x: &[f64], t: f64, columns: &mut [f64]) -> bool {
        let f = self.field;
        f.jacobians.set(f.jacobians.get() + 1);
        let (_, k) = f.force(f.origin + x[0], t);
        let Some(b) = self.branches(x) else {
            columns.fill(0.0);
            return true;
        };
        let z = f.damping(t);
        for (c, y) in columns.chunks_exact_mut(N).enumerate() {
            let mut e = [0.0; N];
            e[c] = 1.0;
            self.product(&b, k, z, &e, y);
        }
        true
    }

    fn roots(&self, x: &[f64], t: f64, events: Events, g: &mut [f64]) {
        let f = self.field;
        f.roots(x, t, events, g);
        if !events.failure {
            return;
        }
        // Loss of tension with the total hoop tension: the branches' hoop stress adds to the
        // equilibrium spring's.
        let Some(lt) = ROOTS
            .iter()
            .position(|k| *k == crate::EventKind::LossOfTension)
        else {
            return;
        };
        let d = (f.origin + x[0]).clamp(f.inner.0, f.inner.1);
        let phi = f.voltage(t);
        let a = f.films;
        let (Ok(cone), Some(b), Ok(c)) = (
            a.geometry().active_cone(d),
            self.branches(x),
            a.critical_voltages(d),
        ) else {
            return;
        };
        let Ok([_, w2]) = a
            .material()
            .elastic()
            .gradient(cone.radial_stretch, cone.hoop_stretch)
        else {
            return;
        };
        let h = a.geometry().thickness() / (cone.radial_stretch * cone.hoop_stretch);
        let eps = a.material().permittivity();
        // Φ_LT² = (H0/(λr λc))² (σ2,elastic + Σβ σ2β) / ε, σ2,elastic = λc ∂W/∂λc.
        let tension = cone.hoop_stretch * w2 + b.active_hoop_stress;
        let lt2 = h * h * tension / eps;
        let s = c.breakdown * c.breakdown;
        g[lt] = (lt2.max(0.0) - phi * phi) / s;
    }
}
