//! Harmonic balance written once for any film model: the problem a model poses at one
//! periodic forcing ([`HarmonicProblem`]), its residual in Fourier coefficients, the exact
//! Jacobian by projection, Newton's linear solve by the Jacobian's structure, and the residual
//! on the error-estimate grid.
//!
//! The unknowns are the Fourier coefficients of D, then of each internal state z_i, in blocks
//! of 2H + 1. Two kinds of residual are driven to zero in their first 2H + 1 coefficients:
//!
//! ```text
//! force:  M D̈ + ζ Ḋ + F(τ, D, z)            (N)
//! flow:   T_i (ż_i − r_i(τ, D, z))           (as the model scales it)
//! ```
//!
//! An elastic film has no internal states (the balance is D's alone); a viscous film has four
//! a branch, whose flows are scaled by the branch's relaxation time; the tests' reference
//! oscillators pose the same problem with closed-form answers.

use std::f64::consts::TAU;
use std::ops::Range;

use dea_dynamics::DynamicsError;
use dea_numerics::ParameterError;
use faer::Mat;
use faer::linalg::solvers::Solve;
use rustfft::num_complex::Complex;

use super::newton::{Balance, Newton, damped_newton};
use super::{Basis, HarmonicWorkspace, project};
use crate::AnalysisError;

/// One periodic forcing of a film model, as harmonic balance solves it: the block's balance
/// M D̈ + ζ Ḋ + F(τ, D, z) = 0 and each internal state's flow T_i (ż_i − r_i(τ, D, z)) = 0
/// over the orbit's period (module docs).
pub trait HarmonicProblem {
    /// The block's linear terms and the problem's scales.
    fn block(&self) -> Block;
    /// T_i, the scale of each internal state's flow residual: its length is the number of
    /// internal states (none for an elastic film).
    fn flow_scales(&self) -> &[f64];
    /// The internal states in groups, in order and covering them all: the rates of a group's
    /// states depend on D and on the group's own states only (a viscous branch's film pair).
    /// Newton's linear solve eliminates each group alone.
    fn groups(&self) -> &[Range<usize>];
    /// F and ∂F/∂D at time τ of the period (s), position `d` and internal states `z`; fills
    /// `rates` with ∂F/∂z, r, ∂r/∂D and ∂r/∂z within each group. An error where the state
    /// cannot be evaluated (it leaves the travel).
    fn evaluate(
        &self,
        tau: f64,
        d: f64,
        z: &[f64],
        rates: &mut Rates<'_>,
    ) -> Result<[f64; 2], DynamicsError>;
    /// A stiffness near the orbit's mean D, in N/m, positive: the error estimate is the
    /// residual force over it.
    fn stiffness_near(&self, mean: f64) -> f64;
}

/// The block's linear terms at one forcing and the scales of a [`HarmonicProblem`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Block {
    /// The drive's frequency, in Hz (for the errors).
    pub frequency: f64,
    /// The orbit's period T, in s.
    pub period: f64,
    /// M, the block's mass.
    pub mass: f64,
    /// ζ, the viscous damping of the block at this forcing.
    pub damping: f64,
    /// The stiffness scale, in N/m (k0, the film's at D0 without voltage): Newton's tolerance
    /// is a fraction of the force scale, this times the length scale.
    pub stiffness: f64,
    /// The length scale, in m (L0 for a film): a Newton step that moves D's coefficients by
    /// more than a tenth of it is shortened to that.
    pub length_scale: f64,
}

/// What [`HarmonicProblem::evaluate`] fills at one state: slices as long as the internal
/// states (`d_rate_d_internal` their square, row-major, only the entries within a group read).
#[derive(Debug)]
pub struct Rates<'a> {
    /// ∂F/∂z_i, in N over z's unit.
    pub force_d_internal: &'a mut [f64],
    /// r_i, dz_i/dt.
    pub rate: &'a mut [f64],
    /// ∂r_i/∂D.
    pub rate_d_position: &'a mut [f64],
    /// ∂r_i/∂z_j at row i, column j.
    pub rate_d_internal: &'a mut [f64],
}

/// The residual signals at each sample of a grid and their derivatives: what one evaluation
/// leaves for the Jacobian.
pub(crate) struct Samples {
    /// Force residual, then each flow residual: (1 + nz) × N.
    pub(crate) residual: Vec<Vec<f64>>,
    /// ∂force/∂D (M and ζ are added per harmonic).
    force_d: Vec<f64>,
    /// ∂force/∂z_i.
    pub(crate) force_z: Vec<Vec<f64>>,
    /// −T_i ∂r_i/∂D.
    flow_d: Vec<Vec<f64>>,
    /// −T_i ∂r_i/∂z_j, nz × nz signals (only within groups filled).
    flow_z: Vec<Vec<f64>>,
    /// One state's rates, as the problem fills them.
    point: [Vec<f64>; 4],
    /// The first error of a sample left out.
    pub(crate) first_error: Option<DynamicsError>,
}

impl Samples {
    pub(crate) fn new(nz: usize, n: usize) -> Self {
        Self {
            residual: vec![vec![0.0; n]; 1 + nz],
            force_d: vec![0.0; n],
            force_z: vec![vec![0.0; n]; nz],
            flow_d: vec![vec![0.0; n]; nz],
            flow_z: vec![vec![0.0; n]; nz * nz],
            point: [
                vec![0.0; nz],
                vec![0.0; nz],
                vec![0.0; nz],
                vec![0.0; nz * nz],
            ],
            first_error: None,
        }
    }
}

/// Checks that the problem's groups cover its internal states in order.
fn check_groups(p: &impl HarmonicProblem) -> Result<(), AnalysisError> {
    let mut next = 0;
    for g in p.groups() {
        if g.start != next || g.end <= g.start {
            return Err(ParameterError::count(
                "groups",
                g.start,
                "contiguous, non-empty ranges covering the internal states in order",
            )
            .into());
        }
        next = g.end;
    }
    if next != p.flow_scales().len() {
        return Err(
            ParameterError::count("groups", next, "ranges covering every internal state").into(),
        );
    }
    Ok(())
}

/// The residuals and derivatives of the coefficients `c` at the samples of `grid` into `out`.
/// With `skip`, a sample the problem cannot evaluate is left out (its residual zero), counted,
/// and the first such error kept in `out`; without, it is the error.
pub(crate) fn evaluate(
    p: &impl HarmonicProblem,
    grid: &Basis,
    c: &[f64],
    out: &mut Samples,
    skip: bool,
) -> Result<usize, DynamicsError> {
    let times = p.flow_scales();
    let nz = times.len();
    let dim = 2 * grid.h + 1;
    let Block {
        period,
        mass,
        damping,
        ..
    } = p.block();
    let omega = TAU / period;
    #[allow(clippy::cast_precision_loss)]
    let nf = grid.n as f64;
    let mut z = vec![0.0; nz];
    let mut zdot = vec![0.0; nz];
    let mut skipped = 0;
    for j in 0..grid.n {
        let [d, v, acc] = grid.state(&c[..dim], omega, j);
        for (i, (zi, vi)) in z.iter_mut().zip(zdot.iter_mut()).enumerate() {
            [*zi, *vi, _] = grid.state(&c[(1 + i) * dim..(2 + i) * dim], omega, j);
        }
        #[allow(clippy::cast_precision_loss)]
        let tau = period * j as f64 / nf;
        let [fz, rate, rate_d, rate_z] = &mut out.point;
        let mut rates = Rates {
            force_d_internal: fz,
            rate,
            rate_d_position: rate_d,
            rate_d_internal: rate_z,
        };
        let [force, force_d] = match p.evaluate(tau, d, &z, &mut rates) {
            Ok(f) => f,
            Err(e) if skip => {
                skipped += 1;
                out.first_error.get_or_insert(e);
                for r in &mut out.residual {
                    r[j] = 0.0;
                }
                continue;
            }
            Err(e) => return Err(e),
        };
        out.residual[0][j] = mass * acc + damping * v + force;
        out.force_d[j] = force_d;
        let [fz, rate, rate_d, rate_z] = &out.point;
        for (i, (&t, &zd)) in times.iter().zip(&zdot).enumerate() {
            out.residual[1 + i][j] = t * (zd - rate[i]);
            out.force_z[i][j] = fz[i];
            out.flow_d[i][j] = -t * rate_d[i];
        }
        for g in p.groups() {
            for i in g.clone() {
                for k in g.clone() {
                    out.flow_z[i * nz + k][j] = -times[i] * rate_z[i * nz + k];
                }
            }
        }
    }
    Ok(skipped)
}

/// The first 2H + 1 Fourier coefficients of each residual signal, into `res` in blocks.
pub(crate) fn coefficients_of(ws: &mut HarmonicWorkspace, signals: &[Vec<f64>], res: &mut [f64]) {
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

/// The Jacobian of the residual coefficients in the state coefficients, from the derivatives
/// `s` of the last evaluation on the workspace's solution grid.
pub(crate) fn jacobian(
    p: &impl HarmonicProblem,
    ws: &mut HarmonicWorkspace,
    s: &Samples,
) -> Mat<f64> {
    let h = ws.harmonics();
    let times = p.flow_scales();
    let nz = times.len();
    let dim = 2 * h + 1;
    let mut jac = Mat::<f64>::zeros((1 + nz) * dim, (1 + nz) * dim);
    project(ws, &s.force_d, &mut jac, (0, 0), 1.0);
    for g in p.groups() {
        for i in g.clone() {
            project(ws, &s.force_z[i], &mut jac, (0, (1 + i) * dim), 1.0);
            project(ws, &s.flow_d[i], &mut jac, ((1 + i) * dim, 0), 1.0);
            for k in g.clone() {
                project(
                    ws,
                    &s.flow_z[i * nz + k],
                    &mut jac,
                    ((1 + i) * dim, (1 + k) * dim),
                    1.0,
                );
            }
        }
    }
    let Block {
        period,
        mass,
        damping,
        ..
    } = p.block();
    let omega = TAU / period;
    for k in 1..=h {
        #[allow(clippy::cast_precision_loss)]
        let kw = k as f64 * omega;
        let (ia, ib) = (2 * k - 1, 2 * k);
        jac[(ia, ia)] -= mass * kw * kw;
        jac[(ib, ib)] -= mass * kw * kw;
        jac[(ia, ib)] += damping * kw;
        jac[(ib, ia)] -= damping * kw;
        for (i, t) in times.iter().enumerate() {
            let o = (1 + i) * dim;
            jac[(o + ia, o + ib)] += t * kw;
            jac[(o + ib, o + ia)] -= t * kw;
        }
    }
    jac
}

/// The solution of `jac` x = `rhs` for the balance's structure: D's block (`dim` unknowns)
/// couples to every internal state, and each group of internal states only to D and to
/// itself. Each group's block is factored alone and eliminated, which leaves D's Schur
/// complement: O(Σ (g dim)³ + dim³) instead of the dense O(((1 + nz) dim)³).
pub(crate) fn solve_by_groups(
    jac: &Mat<f64>,
    rhs: &Mat<f64>,
    dim: usize,
    groups: &[Range<usize>],
) -> Mat<f64> {
    let size = jac.nrows();
    let j = jac.as_ref();
    let mut schur = j.submatrix(0, 0, dim, dim).to_owned();
    let mut reduced = rhs.as_ref().submatrix(0, 0, dim, 1).to_owned();
    // Per group: E⁻¹ C and E⁻¹ r, then S = A − Σ B E⁻¹ C and r_D − Σ B E⁻¹ r.
    let mut eliminated = Vec::with_capacity(groups.len());
    for g in groups {
        let (o, w) = ((1 + g.start) * dim, g.len() * dim);
        let lu = j.submatrix(o, o, w, w).to_owned().partial_piv_lu();
        let x = lu.solve(j.submatrix(o, 0, w, dim));
        let y = lu.solve(rhs.as_ref().submatrix(o, 0, w, 1));
        let b = j.submatrix(0, o, dim, w);
        schur -= b * &x;
        reduced -= b * &y;
        eliminated.push((o, w, x, y));
    }
    let d = schur.partial_piv_lu().solve(&reduced);
    let mut out = Mat::<f64>::zeros(size, 1);
    out.as_mut().submatrix_mut(0, 0, dim, 1).copy_from(&d);
    for (o, w, x, y) in &eliminated {
        let z = y - x * &d;
        out.as_mut().submatrix_mut(*o, 0, *w, 1).copy_from(&z);
    }
    out
}

/// The residual's coefficients (unscaled) at `c` on the workspace's solution grid, its
/// Jacobian, and the evaluations that took: one step of a continuation's problem.
pub(crate) fn residual_and_jacobian(
    ws: &mut HarmonicWorkspace,
    problem: &impl HarmonicProblem,
    c: &[f64],
) -> Result<(Vec<f64>, Mat<f64>, u64), DynamicsError> {
    let mut samples = Samples::new(problem.flow_scales().len(), ws.coarse.n);
    evaluate(problem, &ws.coarse, c, &mut samples, false)?;
    let mut res = vec![0.0; c.len()];
    coefficients_of(ws, &samples.residual, &mut res);
    let jac = jacobian(problem, ws, &samples);
    Ok((res, jac, ws.coarse.n as u64))
}

/// The problem's residual for Newton's method: D's coefficients in N against the force scale,
/// then each internal state's flow as the problem scales it.
struct Residual<'a, P> {
    problem: &'a P,
    ws: &'a mut HarmonicWorkspace,
    samples: Samples,
    /// The force scale, in N.
    scale: f64,
    /// D's coefficients, 2H + 1.
    position: usize,
}

impl<P: HarmonicProblem> Balance for Residual<'_, P> {
    fn residual(&mut self, c: &[f64], res: &mut [f64]) -> Result<u64, DynamicsError> {
        evaluate(self.problem, &self.ws.coarse, c, &mut self.samples, false)?;
        coefficients_of(self.ws, &self.samples.residual, res);
        Ok(self.ws.coarse.n as u64)
    }
    fn size(&self, res: &[f64]) -> f64 {
        let (force, flow) = res.split_at(self.position);
        force
            .iter()
            .fold(0.0_f64, |w, x| w.max(x.abs() / self.scale))
            .max(flow.iter().fold(0.0_f64, |w, x| w.max(x.abs())))
    }
    fn step(&mut self, res: &[f64]) -> Mat<f64> {
        let jac = jacobian(self.problem, self.ws, &self.samples);
        let rhs = Mat::<f64>::from_fn(res.len(), 1, |i, _| -res[i]);
        solve_by_groups(&jac, &rhs, self.position, self.problem.groups())
    }
}

/// Newton's converged coefficients, before the orbit's extremes and error estimate.
#[derive(Debug, Clone)]
pub(crate) struct Converged {
    /// D's coefficients, then each internal state's: blocks of 2H + 1.
    pub(crate) coefficients: Vec<f64>,
    /// Newton iterations taken.
    pub(crate) iterations: usize,
    /// Evaluations of the force balance.
    pub(crate) force_evaluations: u64,
}

/// Newton's method on `problem` in `ws` from the coefficients `guess` (every state's, blocks
/// of 2H + 1), until the residual's largest coefficient is below `tolerance` (a fraction of
/// the force scale for the force, as it is for the flows), in at most `max_iterations` steps.
pub(crate) fn converge(
    ws: &mut HarmonicWorkspace,
    problem: &impl HarmonicProblem,
    guess: Vec<f64>,
    tolerance: f64,
    max_iterations: usize,
) -> Result<Converged, AnalysisError> {
    check_groups(problem)?;
    let dim = 2 * ws.harmonics() + 1;
    let nz = problem.flow_scales().len();
    if guess.len() != (1 + nz) * dim {
        return Err(ParameterError::count(
            "guess",
            guess.len(),
            "(1 + internal states)(2H + 1) Fourier coefficients, H the options' harmonics",
        )
        .into());
    }
    let samples = Samples::new(nz, ws.coarse.n);
    let block = problem.block();
    let newton = Newton {
        tolerance,
        max_iterations,
        frequency: block.frequency,
        support_length: block.length_scale,
        position: dim,
    };
    let scale = block.stiffness * block.length_scale;
    let (coefficients, iterations, force_evaluations) = damped_newton(
        &mut Residual {
            problem,
            ws,
            samples,
            scale,
            position: dim,
        },
        guess,
        &newton,
    )?;
    Ok(Converged {
        coefficients,
        iterations,
        force_evaluations,
    })
}
