//! Pseudo-arclength continuation on systems with known answers, through the same code as the
//! actuator's branches: a linear oscillator (no fold, exact amplitude), a Duffing oscillator
//! (folds and backbone against the first-harmonic closed form), a linear Mathieu equation (the
//! first tongue's boundaries as period doublings) and a Mathieu–Duffing oscillator (branch
//! switching onto the period-doubled orbit, against first-order averaging).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::f64::consts::TAU;

use dea_analysis::AnalysisError;
use dea_analysis::continuation::{
    BranchEnd, BranchProblem, ContinuationOptions, Evaluation, PeriodMap, SpecialKind, Start,
    continue_branch, switch_to_doubled,
};
use dea_analysis::floquet::{Multiplier, multipliers};

/// x'' + 2ζx' + (δ + ε cos ωt) x + γx³ = F cos ωt, with p either ω (δ fixed) or δ (ω = 1);
/// its period map by RK4 with the variational equations.
#[derive(Clone)]
struct Oscillator {
    zeta: f64,
    delta: f64,
    eps: f64,
    gamma: f64,
    force: f64,
    /// p is ω (true) or δ (false).
    frequency: bool,
    periods: u32,
    monodromy: Option<[[f64; 2]; 2]>,
}

impl Oscillator {
    fn duffing(zeta: f64, gamma: f64, force: f64) -> Self {
        Self {
            zeta,
            delta: 1.0,
            eps: 0.0,
            gamma,
            force,
            frequency: true,
            periods: 1,
            monodromy: None,
        }
    }

    fn mathieu(zeta: f64, eps: f64, gamma: f64) -> Self {
        Self {
            zeta,
            delta: 0.0,
            eps,
            gamma,
            force: 0.0,
            frequency: false,
            periods: 1,
            monodromy: None,
        }
    }

    fn omega_delta(&self, p: f64) -> (f64, f64) {
        if self.frequency {
            (p, self.delta)
        } else {
            (1.0, p)
        }
    }

    fn period(&self, p: f64) -> f64 {
        TAU / self.omega_delta(p).0 * f64::from(self.periods)
    }

    fn field(&self, t: f64, y: &[f64; 6], p: f64) -> [f64; 6] {
        let (w, d) = self.omega_delta(p);
        let c = (w * t).cos();
        let k = d + self.eps * c;
        let (x, v) = (y[0], y[1]);
        let a = -2.0 * self.zeta * v - k * x - self.gamma * x.powi(3) + self.force * c;
        let ax = -k - 3.0 * self.gamma * x * x;
        let av = -2.0 * self.zeta;
        // Φ' = [[0, 1], [ax, av]] Φ, Φ = [[y2, y3], [y4, y5]].
        [
            v,
            a,
            y[4],
            y[5],
            ax * y[2] + av * y[4],
            ax * y[3] + av * y[5],
        ]
    }

    /// The state and monodromy after one map from u.
    fn flow(&self, u: &[f64], p: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        let (x, m, _) = self.flow_with_extremes(u, p);
        (x, m)
    }

    /// Half the peak-to-peak of x over one map from u (on the RK4 steps).
    fn half_swing(&self, u: &[f64], p: f64) -> f64 {
        let (_, _, (lo, hi)) = self.flow_with_extremes(u, p);
        0.5 * (hi - lo)
    }

    fn flow_with_extremes(&self, u: &[f64], p: f64) -> ([f64; 2], [[f64; 2]; 2], (f64, f64)) {
        let mut extremes = (u[0], u[0]);
        let steps = 2000 * self.periods as usize;
        let period = self.period(p);
        #[allow(clippy::cast_precision_loss)]
        let h = period / steps as f64;
        let mut y = [u[0], u[1], 1.0, 0.0, 0.0, 1.0];
        for i in 0..steps {
            #[allow(clippy::cast_precision_loss)]
            let t = h * i as f64;
            let add = |y: &[f64; 6], k: &[f64; 6], s: f64| {
                let mut z = *y;
                for j in 0..6 {
                    z[j] += s * k[j];
                }
                z
            };
            let k1 = self.field(t, &y, p);
            let k2 = self.field(t + 0.5 * h, &add(&y, &k1, 0.5 * h), p);
            let k3 = self.field(t + 0.5 * h, &add(&y, &k2, 0.5 * h), p);
            let k4 = self.field(t + h, &add(&y, &k3, h), p);
            for j in 0..6 {
                y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
            extremes = (extremes.0.min(y[0]), extremes.1.max(y[0]));
        }
        ([y[0], y[1]], [[y[2], y[3]], [y[4], y[5]]], extremes)
    }
}

impl BranchProblem for Oscillator {
    fn dimension(&self) -> usize {
        2
    }

    fn evaluate(&mut self, u: &[f64], p: f64) -> Result<Evaluation, AnalysisError> {
        let (x, m) = self.flow(u, p);
        self.monodromy = Some(m);
        Ok(Evaluation {
            residual: vec![x[0] - u[0], x[1] - u[1]],
            jacobian: faer::mat![[m[0][0] - 1.0, m[0][1]], [m[1][0], m[1][1] - 1.0]],
        })
    }

    fn multipliers(&mut self, u: &[f64], p: f64) -> Result<Vec<Multiplier>, AnalysisError> {
        let m = match self.monodromy {
            Some(m) => m,
            None => self.flow(u, p).1,
        };
        Ok(multipliers(m).to_vec())
    }
}

impl PeriodMap for Oscillator {
    fn doubled(&self) -> Self {
        Self {
            periods: 2 * self.periods,
            monodromy: None,
            ..self.clone()
        }
    }
}

/// The first-harmonic amplitude of an orbit starting at u = (x0, v0), for a response at ω.
fn amplitude(u: &[f64], omega: f64) -> f64 {
    u[0].hypot(u[1] / omega)
}

#[test]
fn linear_oscillator_has_no_fold_and_the_exact_amplitude() {
    let (zeta, force) = (0.05, 0.1);
    let mut problem = Oscillator::duffing(zeta, 0.0, force);
    let start = Start {
        state: vec![0.0, 0.0],
        parameter: 0.5,
        increasing: true,
    };
    let b = continue_branch(
        &mut problem,
        &start,
        (0.5, 1.5),
        &ContinuationOptions::default(),
    )
    .unwrap();
    assert_eq!(b.end, BranchEnd::Bound { parameter: 1.5 });
    assert!(b.special.is_empty(), "{:?}", b.special);
    assert!(b.points.len() > 20);
    for p in &b.points {
        let w = p.parameter;
        let exact = force / ((1.0 - w * w).powi(2) + (2.0 * zeta * w).powi(2)).sqrt();
        let a = amplitude(&p.state, w);
        assert!(
            (a / exact - 1.0).abs() < 1e-7,
            "ω = {w}: {a} against {exact}"
        );
        assert!(p.stable && p.tangent[2] > 0.0);
        // Liouville: the product of the multipliers is exp(−2ζT).
        let det = p.multipliers[0].modulus() * p.multipliers[1].modulus();
        assert!((det / (-2.0 * zeta * TAU / w).exp() - 1.0).abs() < 1e-8);
    }
}

/// The first-harmonic Duffing curve: Ω² on its right-hand side (the root y₊) at amplitude a.
fn duffing_right_root(zeta: f64, gamma: f64, force: f64, a: f64) -> Option<f64> {
    // y² − (2(1+κ) − 4ζ²) y + (1+κ)² − F²/a² = 0, κ = ¾γa².
    let kappa = 0.75 * gamma * a * a;
    let b = 2.0 * (1.0 + kappa) - 4.0 * zeta * zeta;
    let c = (1.0 + kappa).powi(2) - (force / a).powi(2);
    let disc = b * b - 4.0 * c;
    (disc >= 0.0).then(|| 0.5 * (b + disc.sqrt()))
}

#[test]
fn duffing_folds_and_backbone_match_the_first_harmonic_closed_form() {
    let (zeta, gamma, force) = (0.02, 0.1, 0.05);
    let mut problem = Oscillator::duffing(zeta, gamma, force);
    let start = Start {
        state: vec![0.0, 0.0],
        parameter: 0.8,
        increasing: true,
    };
    // Short steps, so that the largest branch point is the peak to well within the tolerance.
    let options = ContinuationOptions {
        initial_step: 0.005,
        max_step: 0.005,
        ..ContinuationOptions::default()
    };
    let b = continue_branch(&mut problem, &start, (0.8, 1.3), &options).unwrap();
    assert_eq!(b.end, BranchEnd::Bound { parameter: 1.3 });
    let folds: Vec<_> = b
        .special
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", b.special);
    assert!(b.special.iter().all(|s| s.kind == SpecialKind::Fold));
    // The closed form's folds: the extremes of Ω(a) on the right-hand root, by a fine scan.
    let mut scan = Vec::new();
    for i in 1..200_000 {
        let a = 1e-5 * f64::from(i);
        if let Some(y) = duffing_right_root(zeta, gamma, force, a) {
            scan.push((a, y.sqrt()));
        }
    }
    let extremes: Vec<(f64, f64)> = scan
        .windows(3)
        .filter(|w| (w[1].1 - w[0].1) * (w[2].1 - w[1].1) < 0.0)
        .map(|w| w[1])
        .collect();
    // From a → 0: a minimum (jump up, the lower fold) and a maximum (jump down, the upper).
    assert_eq!(extremes.len(), 2, "{extremes:?}");
    let (jump_down, jump_up) = (folds[0], folds[1]);
    for (fold, (a, w)) in [(jump_down, extremes[1]), (jump_up, extremes[0])] {
        let found = fold.point.parameter;
        let a_found = amplitude(&fold.point.state, found);
        assert!(
            (found / w - 1.0).abs() < 2e-3,
            "fold at Ω = {found}, closed form {w}"
        );
        assert!(
            (a_found / a - 1.0).abs() < 2e-2,
            "fold at a = {a_found}, closed form {a}"
        );
        // A multiplier through +1 at the fold.
        assert!(
            (fold.point.multipliers[0].re - 1.0).abs() < 1e-4,
            "{:?}",
            fold.point.multipliers
        );
    }
    // Between the folds the middle branch is unstable, the outer ones stable.
    let between: Vec<_> = b.points[jump_down.after + 1..=jump_up.after]
        .iter()
        .collect();
    assert!(!between.is_empty() && between.iter().all(|p| !p.stable));
    assert!(b.points[..=jump_down.after].iter().all(|p| p.stable));
    assert!(b.points[jump_up.after + 1..].iter().all(|p| p.stable));
    // The peak lies on the backbone Ω² = 1 + ¾γa², where a = F/(2ζΩ); the half swing
    // differs from the first harmonic by the third's a³γ/32 (0.4 % here).
    let swing =
        |p: &dea_analysis::continuation::BranchPoint| problem.half_swing(&p.state, p.parameter);
    let peak = b
        .points
        .iter()
        .max_by(|x, y| swing(x).total_cmp(&swing(y)))
        .unwrap();
    let a = swing(peak);
    let backbone = (1.0 + 0.75 * gamma * a * a).sqrt();
    assert!(
        (peak.parameter / backbone - 1.0).abs() < 2e-3,
        "{} against {backbone}",
        peak.parameter
    );
    let on_peak = force / (2.0 * zeta * peak.parameter);
    assert!((a / on_peak - 1.0).abs() < 1e-2, "{a} against {on_peak}");
    // Inside the fold, the branch's three orbits at one frequency are what shooting at that
    // fixed frequency finds from the two outer branches' neighbourhoods.
    let w = 0.5 * (jump_down.point.parameter + jump_up.point.parameter);
    let on_branch: Vec<f64> = b
        .points
        .windows(2)
        .filter(|s| (s[0].parameter - w) * (s[1].parameter - w) <= 0.0)
        .map(|s| {
            let f = (w - s[0].parameter) / (s[1].parameter - s[0].parameter);
            amplitude(&s[0].state, w) * (1.0 - f) + amplitude(&s[1].state, w) * f
        })
        .collect();
    assert_eq!(on_branch.len(), 3, "{on_branch:?}");
    for guess in [[2.0, 0.0], [0.05, 0.0]] {
        let s = continue_branch(
            &mut problem,
            &Start {
                state: guess.to_vec(),
                parameter: w,
                increasing: true,
            },
            (w, w + 1e-3),
            &ContinuationOptions {
                max_points: 2,
                max_iterations: 40,
                ..ContinuationOptions::default()
            },
        )
        .unwrap();
        let a = amplitude(&s.points[0].state, w);
        assert!(s.points[0].stable);
        assert!(
            on_branch.iter().any(|b| (b / a - 1.0).abs() < 1e-3),
            "{a} not in {on_branch:?}"
        );
    }
}

/// The first tongue of x'' + (δ + ε cos t) x = 0: δ = 1/4 ± ε/2 − ε²/8 ∓ ε³/32 + O(ε⁴)
/// (from the Mathieu characteristic values a₁, b₁ with δ = a/4, ε = q/2).
#[test]
fn mathieu_tongue_boundaries_are_period_doublings() {
    let eps = 0.1;
    let mut problem = Oscillator::mathieu(0.0, eps, 0.0);
    let start = Start {
        state: vec![0.0, 0.0],
        parameter: 0.1,
        increasing: true,
    };
    let b = continue_branch(
        &mut problem,
        &start,
        (0.1, 0.4),
        &ContinuationOptions::default(),
    )
    .unwrap();
    assert_eq!(b.end, BranchEnd::Bound { parameter: 0.4 });
    let pd: Vec<f64> = b
        .special
        .iter()
        .filter(|s| s.kind == SpecialKind::PeriodDoubling)
        .map(|s| s.point.parameter)
        .collect();
    assert_eq!(b.special.len(), 2, "{:?}", b.special);
    let lower = 0.25 - eps / 2.0 - eps * eps / 8.0 + eps.powi(3) / 32.0;
    let upper = 0.25 + eps / 2.0 - eps * eps / 8.0 - eps.powi(3) / 32.0;
    assert!((pd[0] - lower).abs() < 2e-6, "{} against {lower}", pd[0]);
    assert!((pd[1] - upper).abs() < 2e-6, "{} against {upper}", pd[1]);
    // Inside the tongue a multiplier lies below −1.
    for p in b
        .points
        .iter()
        .filter(|p| p.parameter > lower + 1e-3 && p.parameter < upper - 1e-3)
    {
        assert!(!p.stable && p.multipliers[0].re < -1.0);
    }
}

/// The period-doubled branch of the Mathieu–Duffing oscillator from the tongue's upper edge:
/// each of its points stable, of period 4π and not 2π, and the slope of r² against δ₊ − δ
/// there.
fn doubled_branch_slope(eps: f64, zeta: f64, gamma: f64) -> f64 {
    let mut problem = Oscillator::mathieu(zeta, eps, gamma);
    // Steps well inside the tongue's width 2√(ε²/4 − ζ²), so that its two edges do not fall
    // into one step (where the test function's two sign changes would cancel).
    let options = ContinuationOptions {
        initial_step: 0.002,
        max_step: 0.002,
        ..ContinuationOptions::default()
    };
    let start = Start {
        state: vec![0.0, 0.0],
        parameter: 0.1,
        increasing: true,
    };
    let b = continue_branch(&mut problem, &start, (0.1, 0.4), &options).unwrap();
    let pd: Vec<_> = b
        .special
        .iter()
        .filter(|s| s.kind == SpecialKind::PeriodDoubling)
        .collect();
    assert_eq!(pd.len(), 2, "{:?}", b.special);
    // First-order averaging: the tongue is 1/4 ± √(ε²/4 − ζ²), to O(ε²).
    let half_width = (eps * eps / 4.0 - zeta * zeta).sqrt();
    assert!((pd[1].point.parameter - (0.25 + half_width)).abs() < eps * eps);
    let upper = pd[1].point.parameter;
    let doubled = switch_to_doubled(
        &mut problem,
        pd[1],
        (0.1, 0.4),
        &ContinuationOptions {
            max_points: 400,
            ..options
        },
    )
    .unwrap();
    let mut single = problem.clone();
    let slopes: Vec<f64> = doubled
        .points
        .iter()
        .filter(|p| upper - p.parameter > 1e-4 && upper - p.parameter < 2e-3)
        .map(|p| {
            assert!(p.stable, "{p:?}");
            let r = amplitude(&p.state, 0.5);
            // Not an orbit of the single period.
            let g = single.evaluate(&p.state, p.parameter).unwrap().residual;
            assert!(g[0].hypot(g[1]) > 0.5 * r);
            r * r / (upper - p.parameter)
        })
        .collect();
    assert!(slopes.len() >= 3, "{doubled:?}");
    slopes[0]
}

/// Near the tongue's upper edge the doubled orbit's amplitude follows ¾γr² = δ₊ − δ (first-
/// order averaging, hardening: the orbits lie inside the tongue); the averaging error is O(ε),
/// so halving ε halves the difference.
#[test]
fn mathieu_duffing_switches_onto_the_period_doubled_orbit() {
    let gamma = 1.0;
    let averaged = 4.0 / (3.0 * gamma);
    let coarse = doubled_branch_slope(0.05, 0.005, gamma) / averaged - 1.0;
    let fine = doubled_branch_slope(0.025, 0.0025, gamma) / averaged - 1.0;
    assert!(coarse.abs() < 0.15, "{coarse}");
    assert!(fine.abs() < 0.6 * coarse.abs(), "{fine} against {coarse}");
}
