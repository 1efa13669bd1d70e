//! The residuals of viscous harmonic balance at the samples of a period, their Fourier
//! coefficients, the exact Jacobian by projection, and Newton's linear solve by the
//! Jacobian's structure (each branch's pair of internal states eliminated first).

use std::f64::consts::TAU;

use dea_dynamics::ViscousModel;
use faer::Mat;
use faer::linalg::solvers::Solve;
use rustfft::num_complex::Complex;

use crate::AnalysisError;
use crate::failure::{FailureOptions, check_below_failure};
use crate::forcing::SineForcing;
use crate::harmonic::{Basis, HarmonicWorkspace, project};

/// The balance of one forcing: the scales and linear coefficients of its rows.
pub(super) struct Balance<'v> {
    viscous: &'v ViscousModel,
    pub(super) drive: dea_dynamics::Drive,
    period: f64,
    mass: f64,
    damping: f64,
    /// τβ of each internal state's branch.
    times: Vec<f64>,
}

/// The residual signals at each sample and their derivatives: what one evaluation leaves.
pub(super) struct Samples {
    /// Force residual, then each flow residual: (1 + nz) × N.
    pub(super) residual: Vec<Vec<f64>>,
    /// ∂force/∂D (the spring and the branches; M and ζ are added per harmonic).
    force_d: Vec<f64>,
    /// ∂force/∂z_i.
    pub(super) force_z: Vec<Vec<f64>>,
    /// −τ ∂r_i/∂D.
    flow_d: Vec<Vec<f64>>,
    /// −τ ∂r_i/∂z of the film's pair (first, second).
    flow_z: Vec<[Vec<f64>; 2]>,
}

impl Samples {
    pub(super) fn new(nz: usize, n: usize) -> Self {
        Self {
            residual: vec![vec![0.0; n]; 1 + nz],
            force_d: vec![0.0; n],
            force_z: vec![vec![0.0; n]; nz],
            flow_d: vec![vec![0.0; n]; nz],
            flow_z: (0..nz).map(|_| [vec![0.0; n], vec![0.0; n]]).collect(),
        }
    }
}

impl Balance<'_> {
    /// The residuals and derivatives of the coefficients `c` at the samples of `grid` (N of
    /// them) into `out`.
    pub(super) fn evaluate(
        &self,
        grid: &Basis,
        c: &[f64],
        out: &mut Samples,
    ) -> Result<(), dea_dynamics::DynamicsError> {
        let a = self.viscous.model().actuator();
        let nz = self.times.len();
        let dim = 2 * grid.h + 1;
        let omega = TAU / self.period;
        #[allow(clippy::cast_precision_loss)]
        let nf = grid.n as f64;
        let mut z = vec![0.0; nz];
        let mut zdot = vec![0.0; nz];
        for j in 0..grid.n {
            let [d, v, acc] = grid.state(&c[..dim], omega, j);
            for (i, (zi, vi)) in z.iter_mut().zip(zdot.iter_mut()).enumerate() {
                [*zi, *vi, _] = grid.state(&c[(1 + i) * dim..(2 + i) * dim], omega, j);
            }
            #[allow(clippy::cast_precision_loss)]
            let phi = self.drive.voltage(self.period * j as f64 / nf);
            let s = a.split(d)?;
            let b = self.viscous.branch_forces(d, &z)?;
            out.residual[0][j] =
                self.mass * acc + self.damping * v + s.restoring_force(phi) + b.force;
            out.force_d[j] = s.stiffness(phi) + b.d_position;
            for (i, (&t, &zd)) in self.times.iter().zip(&zdot).enumerate() {
                out.residual[1 + i][j] = t * (zd - b.rates[i]);
                out.force_z[i][j] = b.d_internal[i];
                out.flow_d[i][j] = -t * b.rates_d_position[i];
                out.flow_z[i][0][j] = -t * b.rates_d_internal[i][0];
                out.flow_z[i][1][j] = -t * b.rates_d_internal[i][1];
            }
        }
        Ok(())
    }

    /// The Jacobian of the residual coefficients in the state coefficients, from the
    /// derivatives `s` of the last evaluation.
    pub(super) fn jacobian(&self, ws: &mut HarmonicWorkspace, s: &Samples) -> Mat<f64> {
        let h = ws.harmonics();
        let nz = self.times.len();
        let dim = 2 * h + 1;
        let mut jac = Mat::<f64>::zeros((1 + nz) * dim, (1 + nz) * dim);
        project(ws, &s.force_d, &mut jac, (0, 0), 1.0);
        for i in 0..nz {
            let first = i - i % 2;
            project(ws, &s.force_z[i], &mut jac, (0, (1 + i) * dim), 1.0);
            project(ws, &s.flow_d[i], &mut jac, ((1 + i) * dim, 0), 1.0);
            for (p, g) in s.flow_z[i].iter().enumerate() {
                project(ws, g, &mut jac, ((1 + i) * dim, (1 + first + p) * dim), 1.0);
            }
        }
        let omega = TAU / self.period;
        for k in 1..=h {
            #[allow(clippy::cast_precision_loss)]
            let kw = k as f64 * omega;
            let (ia, ib) = (2 * k - 1, 2 * k);
            jac[(ia, ia)] -= self.mass * kw * kw;
            jac[(ib, ib)] -= self.mass * kw * kw;
            jac[(ia, ib)] += self.damping * kw;
            jac[(ib, ia)] -= self.damping * kw;
            for (i, t) in self.times.iter().enumerate() {
                let o = (1 + i) * dim;
                jac[(o + ia, o + ib)] += t * kw;
                jac[(o + ib, o + ia)] -= t * kw;
            }
        }
        jac
    }
}

/// The first 2H + 1 Fourier coefficients of each residual signal, into `res` in blocks.
pub(super) fn coefficients_of(ws: &mut HarmonicWorkspace, signals: &[Vec<f64>], res: &mut [f64]) {
    let (n, h) = (ws.coarse.n, ws.coarse.h);
    let dim = 2 * h + 1;
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    for (p, r) in signals.iter().enumerate() {
        for (b, &x) in ws.buf.iter_mut().zip(r) {
            *b = Complex::new(x, 0.0);
        }
        ws.fft.process(&mut ws.buf);
        let out = &mut res[p * dim..(p + 1) * dim];
        out[0] = ws.buf[0].re / nf;
        for k in 1..=h {
            out[2 * k - 1] = 2.0 * ws.buf[k].re / nf;
            out[2 * k] = -2.0 * ws.buf[k].im / nf;
        }
    }
}

/// The balance of `viscous` under `forcing` (checked below failure).
pub(super) fn balance_of<'v>(
    viscous: &'v ViscousModel,
    forcing: &SineForcing,
) -> Result<Balance<'v>, AnalysisError> {
    let model = viscous.model();
    check_below_failure(
        model.actuator(),
        forcing.drive().peak_voltage(),
        &FailureOptions::default(),
    )?;
    Ok(Balance {
        viscous,
        drive: forcing.to_drive(),
        period: forcing.period(),
        mass: model.mass(),
        damping: model.damping().at_frequency(forcing.frequency()),
        times: viscous
            .branches()
            .iter()
            .flat_map(|b| [b.relaxation_time(); 4])
            .collect(),
    })
}

/// The solution of `jac` x = `rhs` for the balance's structure: D's block (`dim` unknowns)
/// couples to every internal state, and each film's pair of internal states of a branch (2 dim
/// unknowns) only to D and to itself. Each pair's block is factored alone and eliminated, which
/// leaves D's Schur complement: O(nβ dim³) instead of the dense O((nβ dim)³).
pub(super) fn solve_by_pairs(jac: &Mat<f64>, rhs: &Mat<f64>, dim: usize) -> Mat<f64> {
    let size = jac.nrows();
    let pairs = (size / dim - 1) / 2;
    let w = 2 * dim;
    let j = jac.as_ref();
    let mut schur = j.submatrix(0, 0, dim, dim).to_owned();
    let mut reduced = rhs.as_ref().submatrix(0, 0, dim, 1).to_owned();
    // Per pair: E⁻¹ C and E⁻¹ r, then S = A − Σ B E⁻¹ C and r_D − Σ B E⁻¹ r.
    let mut eliminated = Vec::with_capacity(pairs);
    for p in 0..pairs {
        let o = dim + p * w;
        let lu = j.submatrix(o, o, w, w).to_owned().partial_piv_lu();
        let x = lu.solve(j.submatrix(o, 0, w, dim));
        let y = lu.solve(rhs.as_ref().submatrix(o, 0, w, 1));
        let b = j.submatrix(0, o, dim, w);
        schur -= b * &x;
        reduced -= b * &y;
        eliminated.push((x, y));
    }
    let d = schur.partial_piv_lu().solve(&reduced);
    let mut out = Mat::<f64>::zeros(size, 1);
    out.as_mut().submatrix_mut(0, 0, dim, 1).copy_from(&d);
    for (p, (x, y)) in eliminated.iter().enumerate() {
        let z = y - x * &d;
        out.as_mut()
            .submatrix_mut(dim + p * w, 0, w, 1)
            .copy_from(&z);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forcing::Sine;
    use crate::harmonic::Harmonics;

    /// The elimination by pairs solves the balance's Jacobian as the dense LU does.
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
        let mut s = Samples::new(12, ws.coarse.n);
        p.evaluate(&ws.coarse, &c, &mut s).unwrap();
        let jac = p.jacobian(&mut ws, &s);
        #[allow(clippy::cast_precision_loss)]
        let rhs = Mat::<f64>::from_fn(size, 1, |i, _| ((i * 13 % 17) as f64 - 8.0) * 1e-3);
        let dense = jac.partial_piv_lu().solve(&rhs);
        let pairs = solve_by_pairs(&jac, &rhs, dim);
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

    /// The projection from g's Fourier coefficients equals the direct sums over the grid.
    #[test]
    fn projection_equals_the_direct_sums() {
        let mut ws = HarmonicWorkspace::new(Harmonics::new(5).unwrap()).unwrap();
        let n = ws.coarse.n;
        #[allow(clippy::cast_precision_loss)]
        let g: Vec<f64> = (0..n)
            .map(|j| {
                let x = TAU * j as f64 / n as f64;
                1.3 + (2.0 * x).cos() - 0.7 * (3.0 * x).sin()
                    + 0.2 * (9.0 * x).cos()
                    + 0.01 * (j % 3) as f64
            })
            .collect();
        let dim = 11;
        let mut jac = Mat::<f64>::zeros(dim + 2, dim + 3);
        project(&mut ws, &g, &mut jac, (2, 3), 2.0);
        let basis = |j: usize, i: usize| -> f64 {
            if i == 0 {
                1.0
            } else {
                let k = i.div_ceil(2);
                if i % 2 == 1 {
                    ws.coarse.cos[j * 5 + k - 1]
                } else {
                    ws.coarse.sin[j * 5 + k - 1]
                }
            }
        };
        #[allow(clippy::cast_precision_loss)]
        for r in 0..dim {
            let w = if r == 0 { 1.0 } else { 2.0 } / n as f64;
            for c in 0..dim {
                let direct: f64 = (0..n).map(|j| basis(j, r) * g[j] * basis(j, c)).sum();
                let got = jac[(2 + r, 3 + c)];
                assert!(
                    (got - 2.0 * w * direct).abs() < 1e-13,
                    "({r}, {c}): {got} against {}",
                    2.0 * w * direct
                );
            }
        }
    }
}
