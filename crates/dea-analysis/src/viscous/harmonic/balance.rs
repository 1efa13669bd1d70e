//! The viscous film's harmonic-balance problem: D's balance with the branches' force, and
//! each internal state's flow scaled by its branch's relaxation time ([`crate::harmonic::problem`]
//! solves it; each branch's film pair is a group of its Jacobian).

use std::ops::Range;

use dea_dynamics::{DynamicsError, ViscousModel};

use crate::AnalysisError;
use crate::failure::{FailureOptions, check_below_failure};
use crate::forcing::SineForcing;
use crate::harmonic::{Block, HarmonicModel, HarmonicProblem, Rates, film_block};
use crate::statics::{EquilibriumOptions, equilibrium};

/// A viscous actuator under one sine forcing: its [`HarmonicProblem`].
pub struct ViscousProblem<'v> {
    viscous: &'v ViscousModel,
    pub(super) drive: dea_dynamics::Drive,
    bias: f64,
    block: Block,
    /// τβ of each internal state's branch.
    times: Vec<f64>,
    /// Each (branch, film) pair of internal states.
    pairs: Vec<Range<usize>>,
}

impl HarmonicProblem for ViscousProblem<'_> {
    fn block(&self) -> Block {
        self.block
    }
    fn flow_scales(&self) -> &[f64] {
        &self.times
    }
    fn groups(&self) -> &[Range<usize>] {
        &self.pairs
    }
    fn evaluate(
        &self,
        tau: f64,
        d: f64,
        z: &[f64],
        rates: &mut Rates<'_>,
    ) -> Result<[f64; 2], DynamicsError> {
        let phi = self.drive.voltage(tau);
        let s = self.viscous.model().actuator().split(d)?;
        let b = self.viscous.branch_forces(d, z)?;
        let nz = z.len();
        for i in 0..nz {
            rates.force_d_internal[i] = b.d_internal[i];
            rates.rate[i] = b.rates[i];
            rates.rate_d_position[i] = b.rates_d_position[i];
            let first = i - i % 2;
            rates.rate_d_internal[i * nz + first] = b.rates_d_internal[i][0];
            rates.rate_d_internal[i * nz + first + 1] = b.rates_d_internal[i][1];
        }
        Ok([
            s.restoring_force(phi) + b.force,
            s.stiffness(phi) + b.d_position,
        ])
    }
    /// The equilibrium spring's stiffness (the branches only stiffen the film, so the error
    /// estimate over it over-estimates).
    fn stiffness_near(&self, mean: f64) -> f64 {
        let a = self.viscous.model().actuator();
        let (lo, hi) = a.evaluable_travel();
        a.stiffness(mean.clamp(lo, hi), self.bias)
            .map_or(f64::MIN_POSITIVE, f64::abs)
            .max(f64::MIN_POSITIVE)
    }
}

impl HarmonicModel for ViscousModel {
    type Problem<'a> = ViscousProblem<'a>;

    fn problem(
        &self,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<ViscousProblem<'_>, AnalysisError> {
        problem_of(self, forcing, period)
    }

    fn check_forcing(&self, forcing: &SineForcing) -> Result<(), AnalysisError> {
        check_below_failure(
            self.model().actuator(),
            forcing.drive().peak_voltage(),
            &FailureOptions::default(),
        )?;
        Ok(())
    }

    /// The relaxed equilibrium under the root-mean-square voltage with the branches relaxed
    /// there.
    fn first_guess(
        &self,
        forcing: &SineForcing,
        harmonics: usize,
    ) -> Result<Vec<f64>, AnalysisError> {
        let dim = 2 * harmonics + 1;
        let a = self.model().actuator();
        let rms = forcing.drive().rms_voltage();
        let d = equilibrium(a, rms, &EquilibriumOptions::default())?.position;
        let mut c = vec![0.0; (1 + self.internal_states()) * dim];
        c[0] = d;
        for (i, zi) in self.relaxed_at(d)?.into_iter().enumerate() {
            c[(1 + i) * dim] = zi;
        }
        Ok(c)
    }
}

/// The problem of `viscous` under `forcing` (checked below failure).
pub(super) fn balance_of<'v>(
    viscous: &'v ViscousModel,
    forcing: &SineForcing,
) -> Result<ViscousProblem<'v>, AnalysisError> {
    HarmonicModel::check_forcing(viscous, forcing)?;
    problem_of(viscous, forcing, forcing.period())
}

/// The problem of `viscous` under `forcing` over orbits of `period`.
fn problem_of<'v>(
    viscous: &'v ViscousModel,
    forcing: &SineForcing,
    period: f64,
) -> Result<ViscousProblem<'v>, AnalysisError> {
    let nz = viscous.internal_states();
    Ok(ViscousProblem {
        viscous,
        drive: forcing.to_drive(),
        bias: forcing.bias(),
        block: film_block(viscous.model(), forcing, period)?,
        times: viscous
            .branches()
            .iter()
            .flat_map(|b| [b.relaxation_time(); 4])
            .collect(),
        pairs: (0..nz).step_by(2).map(|i| i..i + 2).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forcing::Sine;
    use crate::harmonic::HarmonicWorkspace;
    use crate::harmonic::Harmonics;
    use crate::harmonic::problem::{residual_and_jacobian, solve_by_groups};
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    /// The elimination by groups (the branches' pairs) solves the balance's Jacobian as the dense LU does.
    #[test]
    fn elimination_by_pairs_equals_the_dense_solve() {
        use dea_dynamics::Model;
        let v =
            ViscousModel::new(Model::paper(), dea_material::viscous::vhb_4910_branches()).unwrap();
        let forcing = SineForcing::new(Sine {
            bias: 500.0,
            amplitude: 2000.0,
            frequency: 30.0,
        })
        .unwrap();
        let mut ws = HarmonicWorkspace::new(Harmonics::new(4).unwrap()).unwrap();
        let p = balance_of(&v, &forcing).unwrap();
        let dim = 9;
        let size = 13 * dim;
        #[allow(clippy::cast_precision_loss)]
        let c: Vec<f64> = (0..size)
            .map(|i| match i {
                0 => Model::paper().actuator().reference_position() + 1e-4,
                i if i < dim => 1e-5 / (i as f64),
                i => 1e-3 * ((i * 7 % 11) as f64 - 5.0) / (1.0 + (i % dim) as f64),
            })
            .collect();
        let (_, jac, _) = residual_and_jacobian(&mut ws, &p, &c).unwrap();
        #[allow(clippy::cast_precision_loss)]
        let rhs = Mat::<f64>::from_fn(size, 1, |i, _| ((i * 13 % 17) as f64 - 8.0) * 1e-3);
        let dense = jac.partial_piv_lu().solve(&rhs);
        let pairs = solve_by_groups(&jac, &rhs, dim, p.groups());
        let scale = (0..size).fold(0.0_f64, |m, i| m.max(dense[(i, 0)].abs()));
        for i in 0..size {
            assert!(
                (dense[(i, 0)] - pairs[(i, 0)]).abs() < 1e-9 * scale,
                "{i}: {} against {}",
                dense[(i, 0)],
                pairs[(i, 0)]
            );
        }
    }
}
