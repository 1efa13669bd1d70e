//! Newton's method on the two shooting unknowns, and the equilibrium it lands on.

use dea_material::StrainEnergy;

use super::meridian::{Shot, nominal};
use super::{MembraneEquilibrium, MembraneError, MembraneFilm, MembraneOptions, Slack, Start};

impl MembraneFilm {
    /// Newton's method on the two shooting unknowns from `start`: with its Jacobian where it
    /// carries one (a neighbour's), else with one by forward differences, renewed where a
    /// step does not reduce the residual.
    pub(super) fn newton(
        &self,
        deflection: f64,
        voltage: f64,
        options: &MembraneOptions,
        start: Start,
    ) -> Result<MembraneEquilibrium, MembraneError> {
        let tol = options.tolerance;
        let norm = |r: [f64; 2]| r[0].abs().max(r[1].abs());
        let shoot = |u: Start| self.shoot(deflection, voltage, u, tol);
        let mut u = start;
        let mut shot = shoot(u)?;
        if norm(shot.residual) <= tol {
            return self.equilibrium(deflection, voltage, u, &shot, 0);
        }
        // Differences well above the integrator's own noise (its tolerance), well below the
        // unknowns' scale.
        let h = tol.sqrt().max(1e-7);
        let mut jacobian = u.jacobian;
        for iteration in 1..=options.max_iterations {
            let j = match jacobian {
                Some(j) => j,
                None => {
                    let d1 = h * u.meridional_stretch;
                    let a = shoot(u.moved(d1, 0.0))?.residual;
                    let b = shoot(u.moved(0.0, h))?.residual;
                    let r = shot.residual;
                    [
                        [(a[0] - r[0]) / d1, (b[0] - r[0]) / h],
                        [(a[1] - r[1]) / d1, (b[1] - r[1]) / h],
                    ]
                }
            };
            let fresh = jacobian.is_none();
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if !(det.is_finite() && det != 0.0) {
                break;
            }
            let r = shot.residual;
            let du = [
                (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                (j[0][0] * r[1] - j[1][0] * r[0]) / det,
            ];
            // Damped: halve the step until the residual falls (at most 8 times); a carried
            // Jacobian that does not reduce it at the full step is renewed instead.
            let mut step = 1.0;
            let mut accepted = None;
            for _ in 0..if fresh { 8 } else { 1 } {
                let mut trial = u.moved(-step * du[0], -step * du[1]);
                trial.jacobian = Some(j);
                if let Ok(s) = shoot(trial)
                    && norm(s.residual) < norm(r)
                {
                    accepted = Some((trial, s));
                    break;
                }
                step *= 0.5;
            }
            let Some((next, s)) = accepted else {
                if fresh {
                    break;
                }
                jacobian = None;
                continue;
            };
            u = next;
            shot = s;
            jacobian = Some(j);
            // Converged where the next correction, from the same Jacobian, would move the
            // unknowns by less than the tolerance (relative in λ1, in rad for φ).
            let r = shot.residual;
            let next = [
                (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                (j[0][0] * r[1] - j[1][0] * r[0]) / det,
            ];
            if norm(r) <= tol || (next[0].abs() / u.meridional_stretch).max(next[1].abs()) <= tol {
                return self.equilibrium(deflection, voltage, u, &shot, iteration);
            }
        }
        Err(MembraneError::NotConverged {
            deflection,
            voltage,
            iterations: options.max_iterations,
            residual: norm(shot.residual),
        })
    }

    fn equilibrium(
        &self,
        deflection: f64,
        voltage: f64,
        u: Start,
        shot: &Shot,
        iterations: usize,
    ) -> Result<MembraneEquilibrium, MembraneError> {
        let maxwell = self.maxwell(voltage);
        // The shot from u evaluated W̃ at the rim already: it cannot fail here.
        let s1 = nominal(
            &self.elastic,
            maxwell,
            u.meridional_stretch,
            self.prestretch,
        )
        .map_err(|e| MembraneError::NoTautMembrane {
            deflection,
            voltage,
            reason: Slack::Material(e),
        })?
        .s1;
        let rb = self.reference_outer();
        let tau = std::f64::consts::TAU;
        Ok(MembraneEquilibrium {
            deflection,
            voltage,
            // F = 2π H0 R s1 sin φ at R = A/λ, any R giving the same.
            force: tau * self.thickness * (self.inner / self.prestretch) * s1 * u.slope.sin(),
            energy: tau * self.thickness * self.elastic.shear_modulus() * rb * rb * shot.energy,
            start: u,
            iterations,
        })
    }
}
