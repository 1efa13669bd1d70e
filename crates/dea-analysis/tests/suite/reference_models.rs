//! Film models that are not films, with closed-form answers, run through the same code as the
//! elastic and viscous films: the Newton iteration on the period map
//! ([`dea_analysis::periodic`], integrated by dea-ode's DOP853 with the variational equations)
//! and harmonic balance ([`dea_analysis::harmonic::problem`]).
//!
//! - A linear oscillator x″ + 2ζω x′ + ω² x = g Φ(t)², forced like the actuator by the square
//!   of the drive's voltage: its steady state is known in closed form.
//! - A Duffing oscillator x″ + c x′ + k x + k3 x³ = Φ(t) − Φdc = P sin Ωt: harmonic balance
//!   with one harmonic must satisfy the classical frequency–amplitude relation on every
//!   branch, with many it must meet shooting's orbit, and the continuation of the actuator's
//!   shooting problem ([`dea_analysis::continuation::shooting::ShootingBranch`]) must find its
//!   folds where the closed form puts them.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::f64::consts::TAU;
use std::ops::Range;

use dea_analysis::AnalysisError;
use dea_analysis::continuation::harmonic::HarmonicBranch;
use dea_analysis::continuation::shooting::{DriveFamily, DriveParameter, ShootingBranch};
use dea_analysis::continuation::{
    BranchEnd, ContinuationOptions, SpecialKind, Start, continue_branch,
};
use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::forcing::{SineDrive, SineVoltages};
use dea_analysis::harmonic::{
    Block, HarmonicModel, HarmonicOptions, HarmonicProblem, HarmonicWorkspace, Harmonics, Rates,
    harmonic_balance_of,
};
use dea_analysis::periodic::{NewtonOptions, PeriodMap, PeriodicModel, fixed_point};
use dea_dynamics::{Drive, DynamicsError, RunStats, SolverOptions};
use dea_ode::{Ode, Settings, rk8};

/// x″ + c x′ + k x + k3 x³ = load(t): an oscillator that shoots and balances.
trait Oscillator {
    /// c.
    fn damping(&self) -> f64;
    /// k x + k3 x³ and its derivative.
    fn spring(&self, x: f64) -> [f64; 2];
    /// The load at t under the drive.
    fn load(&self, drive: &Drive, t: f64) -> f64;
    /// The size of x's orbit, for the shooting's scales.
    fn size(&self) -> f64;
}

/// x″ + 2ζω x′ + ω² x = g Φ(t)².
struct Linear {
    omega: f64,
    zeta: f64,
    gain: f64,
}

impl Oscillator for Linear {
    fn damping(&self) -> f64 {
        2.0 * self.zeta * self.omega
    }
    fn spring(&self, x: f64) -> [f64; 2] {
        let k = self.omega * self.omega;
        [k * x, k]
    }
    fn load(&self, drive: &Drive, t: f64) -> f64 {
        self.gain * drive.voltage(t).powi(2)
    }
    fn size(&self) -> f64 {
        1e-3
    }
}

/// x″ + c x′ + k x + k3 x³ = Φ(t) − Φdc.
struct Duffing {
    c: f64,
    k: f64,
    k3: f64,
}

impl Oscillator for Duffing {
    fn damping(&self) -> f64 {
        self.c
    }
    fn spring(&self, x: f64) -> [f64; 2] {
        [
            self.k * x + self.k3 * x.powi(3),
            self.k + 3.0 * self.k3 * x * x,
        ]
    }
    /// Φ − Φdc: the drive's bias only makes its period 1/f.
    fn load(&self, drive: &Drive, t: f64) -> f64 {
        let bias = match drive {
            Drive::Sine { bias, .. } => *bias,
            _ => 0.0,
        };
        drive.voltage(t) - bias
    }
    fn size(&self) -> f64 {
        1.0
    }
}

/// The oscillator's state (x, v) and the two columns of ∂(x, v)/∂(x0, v0): six states.
struct Variational<'a, O> {
    model: &'a O,
    drive: &'a Drive,
}

impl<O: Oscillator> Ode<6> for Variational<'_, O> {
    fn derivative(&self, t: f64, x: &[f64; 6], dx: &mut [f64; 6]) {
        let [f, k] = self.model.spring(x[0]);
        let c = self.model.damping();
        dx[0] = x[1];
        dx[1] = self.model.load(self.drive, t) - f - c * x[1];
        for col in 1..3 {
            let (p, q) = (x[2 * col], x[2 * col + 1]);
            dx[2 * col] = q;
            dx[2 * col + 1] = -k * p - c * q;
        }
    }
    fn roots(&self, _t: f64, _x: &[f64; 6], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
}

/// (x, v) and its two variational columns after `duration` from `x` at t = 0.
fn run<O: Oscillator>(
    model: &O,
    drive: &Drive,
    x: &[f64],
    duration: f64,
    solver: &SolverOptions,
) -> ([f64; 6], RunStats) {
    let ode = Variational { model, drive };
    let settings = Settings {
        rtol: solver.rtol,
        atol: solver.atol,
        ..Settings::default()
    };
    let mut end = [0.0; 6];
    let (_, counts) = rk8::integrate(
        &ode,
        &settings,
        [x[0], x[1], 1.0, 0.0, 0.0, 1.0],
        0.0,
        duration,
        &mut |t, at| end = at(t),
    )
    .expect("an oscillator integrates");
    let stats = RunStats {
        steps: counts.accepted,
        ..RunStats::default()
    };
    (end, stats)
}

/// The oscillator as the period map sees it.
struct Shot<O>(O);

impl<O: Oscillator> PeriodicModel for Shot<O> {
    fn states(&self) -> usize {
        2
    }
    fn scale(&self, i: usize, period: f64) -> f64 {
        let size = self.0.size();
        if i == 0 { size } else { size * TAU / period }
    }
    fn travel(&self) -> (f64, f64) {
        (-1e3 * self.0.size(), 1e3 * self.0.size())
    }
    fn period_map(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<PeriodMap, AnalysisError> {
        let (end, stats) = run(&self.0, drive, x, duration, solver);
        Ok(PeriodMap {
            state: vec![end[0], end[1]],
            // Column c of the monodromy matrix is states 2 + 2c, 3 + 2c.
            jacobian: vec![vec![end[2], end[4]], vec![end[3], end[5]]],
            stats,
        })
    }
    fn advance(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<(Vec<f64>, RunStats), AnalysisError> {
        let (end, stats) = run(&self.0, drive, x, duration, solver);
        Ok((vec![end[0], end[1]], stats))
    }
    fn decay_time(&self, _frequency: f64) -> f64 {
        2.0 / self.0.damping()
    }
}

/// The oscillator under one drive as harmonic balance sees it: x is "D", no internal states.
struct Balanced<'a, O> {
    model: &'a O,
    drive: Drive,
    frequency: f64,
    period: f64,
}

impl<O: Oscillator> HarmonicProblem for Balanced<'_, O> {
    /// Newton's steps are not damped on the scale of these orbits.
    fn block(&self) -> Block {
        Block {
            frequency: self.frequency,
            period: self.period,
            mass: 1.0,
            damping: self.model.damping(),
            stiffness: self.model.spring(1.0)[1],
            length_scale: 100.0 * self.model.size(),
        }
    }
    fn flow_scales(&self) -> &[f64] {
        &[]
    }
    fn groups(&self) -> &[Range<usize>] {
        &[]
    }
    fn evaluate(
        &self,
        tau: f64,
        d: f64,
        _: &[f64],
        _: &mut Rates<'_>,
    ) -> Result<[f64; 2], DynamicsError> {
        let [f, k] = self.model.spring(d);
        Ok([f - self.model.load(&self.drive, tau), k])
    }
    fn stiffness_near(&self, mean: f64) -> f64 {
        self.model.spring(mean)[1].abs().max(f64::MIN_POSITIVE)
    }
}

/// The Duffing oscillator as a film model that poses a problem at each forcing.
impl HarmonicModel for Duffing {
    type Problem<'a> = Balanced<'a, Duffing>;
    fn problem(
        &self,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<Balanced<'_, Duffing>, AnalysisError> {
        Ok(Balanced {
            model: self,
            drive: forcing.to_drive(),
            frequency: forcing.frequency(),
            period,
        })
    }
    fn check_forcing(&self, _: &SineForcing) -> Result<(), AnalysisError> {
        Ok(())
    }
    fn first_guess(&self, _: &SineForcing, harmonics: usize) -> Result<Vec<f64>, AnalysisError> {
        Ok(vec![0.0; 2 * harmonics + 1])
    }
}

impl Linear {
    /// The closed-form steady state (x, v) at t = 0 under Φ = B + A sin Ωt: with
    /// Φ² = B² + A²/2 + 2AB sin Ωt − (A²/2) cos 2Ωt and H(ν) = ω² − ν² + 2iζων,
    /// x = g [(B² + A²/2)/ω² + 2AB Im(e^{iΩt}/H(Ω)) − (A²/2) Re(e^{2iΩt}/H(2Ω))].
    fn steady_start(&self, bias: f64, amplitude: f64, frequency: f64) -> [f64; 2] {
        let (b, a, w) = (bias, amplitude, TAU * frequency);
        let inverse = |nu: f64| {
            let (re, im) = (
                self.omega * self.omega - nu * nu,
                2.0 * self.zeta * self.omega * nu,
            );
            let d = re * re + im * im;
            (re / d, -im / d)
        };
        let (r1, i1) = inverse(w);
        let (r2, i2) = inverse(2.0 * w);
        let x0 =
            (b * b + 0.5 * a * a) / (self.omega * self.omega) + 2.0 * a * b * i1 - 0.5 * a * a * r2;
        let v0 = 2.0 * a * b * w * r1 + a * a * w * i2;
        [self.gain * x0, self.gain * v0]
    }
}

fn options() -> NewtonOptions {
    NewtonOptions {
        solver: SolverOptions {
            rtol: 1e-11,
            atol: 1e-16,
            ..SolverOptions::default()
        },
        tolerance: 1e-10,
        max_iterations: 10,
    }
}

/// Below, at and above resonance, with and without a bias (period 1/f and 1/(2f)), lightly
/// and heavily damped: the fixed point is the closed-form steady state, and the monodromy
/// matrix's determinant is Liouville's exp(−2ζωT).
#[test]
fn a_linear_oscillator_lands_on_its_closed_form_orbit() {
    for (zeta, bias, frequency) in [
        (0.02, 0.0, 3.0),
        (0.02, 0.0, 5.0),
        (0.02, 500.0, 10.0),
        (0.3, 800.0, 14.0),
        (0.3, 0.0, 30.0),
    ] {
        let model = Shot(Linear {
            omega: TAU * 10.0,
            zeta,
            gain: 1e-6,
        });
        let amplitude = 1000.0;
        let forcing = SineForcing::new(Sine {
            bias,
            amplitude,
            frequency,
        })
        .unwrap();
        let mut stats = RunStats::default();
        let found = fixed_point(
            &model,
            &forcing.to_drive(),
            frequency,
            forcing.period(),
            vec![0.0, 0.0],
            &options(),
            &mut stats,
        )
        .unwrap();
        let exact = model.0.steady_start(bias, amplitude, frequency);
        // The orbit's size: its static part g (B² + A²/2)/ω², in m.
        let size =
            model.0.gain * (bias * bias + 0.5 * amplitude * amplitude) / model.0.omega.powi(2);
        let off = [
            (found.start[0] - exact[0]).abs() / size,
            (found.start[1] - exact[1]).abs() / (size * model.0.omega),
        ];
        assert!(
            off[0] < 1e-8 && off[1] < 1e-8,
            "ζ {zeta}, bias {bias}, {frequency} Hz: {:?} against {exact:?}, off by {off:?}",
            found.start
        );
        // A linear map: one Newton step lands on the fixed point, the next confirms it.
        assert!(found.iterations <= 3, "{} iterations", found.iterations);
        let j = &found.monodromy;
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let liouville = (-2.0 * zeta * model.0.omega * forcing.period()).exp();
        assert!(
            (det / liouville - 1.0).abs() < 1e-8,
            "{det} against {liouville}"
        );
    }
}

/// A round held to one iteration steps onto the fixed point of a linear map but cannot
/// confirm it; the search then runs five decay times from there and shoots again, and that
/// round confirms it at once. Held to a tolerance below the map's round-off as well, the
/// second round cannot confirm it either, and the answer is `NoPeriodicOrbit` with the
/// residual it stopped at, not an orbit.
#[test]
fn a_round_that_cannot_converge_settles_and_shoots_again() {
    let model = Shot(Linear {
        omega: TAU * 10.0,
        zeta: 0.05,
        gain: 1e-6,
    });
    let (bias, amplitude, frequency) = (0.0, 1000.0, 4.0);
    let forcing = SineForcing::new(Sine {
        bias,
        amplitude,
        frequency,
    })
    .unwrap();
    let drive = forcing.to_drive();
    let one = NewtonOptions {
        max_iterations: 1,
        ..options()
    };
    let mut stats = RunStats::default();
    let found = fixed_point(
        &model,
        &drive,
        frequency,
        forcing.period(),
        vec![0.0, 0.0],
        &one,
        &mut stats,
    )
    .unwrap();
    assert_eq!(found.iterations, 1);
    let exact = model.0.steady_start(bias, amplitude, frequency);
    assert!(
        (found.start[0] / exact[0] - 1.0).abs() < 1e-8,
        "{:?} against {exact:?}",
        found.start
    );
    // With two iterations a round, the first round steps onto the orbit and confirms it.
    let maps_only = fixed_point(
        &model,
        &drive,
        frequency,
        forcing.period(),
        vec![0.0, 0.0],
        &options(),
        &mut RunStats::default(),
    )
    .unwrap();
    assert_eq!(maps_only.iterations, 2);
    let unreachable = NewtonOptions {
        tolerance: 1e-300,
        ..one
    };
    match fixed_point(
        &model,
        &drive,
        frequency,
        forcing.period(),
        vec![0.0, 0.0],
        &unreachable,
        &mut stats,
    ) {
        Err(AnalysisError::NoPeriodicOrbit {
            iterations,
            residual,
            ..
        }) => {
            assert_eq!(iterations, 1);
            assert!(residual > 0.0 && residual < 1e-9, "{residual}");
        }
        other => panic!("{other:?}"),
    }
}

/// Harmonic balance of `model` under `drive` with `h` harmonics over `period`, from `guess`.
fn balance<O: Oscillator>(
    model: &O,
    drive: &Drive,
    frequency: f64,
    period: f64,
    h: usize,
    guess: Vec<f64>,
) -> Result<dea_analysis::harmonic::HarmonicSolution, AnalysisError> {
    let options = HarmonicOptions {
        harmonics: Harmonics::new(h).unwrap(),
        ..HarmonicOptions::default()
    };
    let mut ws = HarmonicWorkspace::new(options.harmonics).unwrap();
    let problem = Balanced {
        model,
        drive: drive.clone(),
        frequency,
        period,
    };
    harmonic_balance_of(&mut ws, &problem, guess, &options)
}

/// The same linear oscillator by harmonic balance: its load has harmonics 0 to 2 of the drive
/// (0 and 1 of the orbit's period 1/(2f) without a bias), so four harmonics hold the exact
/// orbit, and the balance must land on the closed form.
#[test]
fn harmonic_balance_lands_on_the_linear_closed_form() {
    for (zeta, bias, frequency) in [(0.02, 0.0, 5.0), (0.02, 500.0, 10.0), (0.3, 800.0, 14.0)] {
        let model = Linear {
            omega: TAU * 10.0,
            zeta,
            gain: 1e-6,
        };
        let amplitude = 1000.0;
        let forcing = SineForcing::new(Sine {
            bias,
            amplitude,
            frequency,
        })
        .unwrap();
        let o = balance(
            &model,
            &forcing.to_drive(),
            frequency,
            forcing.period(),
            4,
            vec![0.0; 9],
        )
        .unwrap();
        let exact = model.steady_start(bias, amplitude, frequency);
        let size = model.gain * (bias * bias + 0.5 * amplitude * amplitude) / model.omega.powi(2);
        let off = [
            (o.start[0] - exact[0]).abs() / size,
            (o.start[1] - exact[1]).abs() / (size * model.omega),
        ];
        assert!(
            off[0] < 1e-10 && off[1] < 1e-10,
            "ζ {zeta}, bias {bias}, {frequency} Hz: {:?} against {exact:?}",
            o.start
        );
        assert!(o.error_estimate < 1e-10 * size, "{}", o.error_estimate);
        assert!(o.unevaluated.is_none());
    }
}

/// The Duffing oscillator of these tests: k = 1, c = 0.1, k3 = 0.2, driven by Φ = 0.3 sin Ωt
/// (Ω in rad/s; a period 1/f with f = Ω/2π).
fn duffing() -> (Duffing, f64) {
    (
        Duffing {
            c: 0.1,
            k: 1.0,
            k3: 0.2,
        },
        0.3,
    )
}

/// The drive P sin Ωt as the toolkit's drive: Φ = 1 + P sin 2πft, whose bias the Duffing
/// oscillator's load leaves out.
fn sine(amplitude: f64, omega: f64) -> (Drive, f64) {
    let frequency = omega / TAU;
    (
        Drive::Sine {
            bias: 1.0,
            amplitude,
            frequency,
        },
        frequency,
    )
}

/// The amplitudes A of the first-harmonic Duffing relation
/// A² [(k − Ω² + ¾ k3 A²)² + (cΩ)²] = P², every positive root, by bisection on a fine scan.
fn first_harmonic_amplitudes(model: &Duffing, p: f64, omega: f64) -> Vec<f64> {
    let g = |y: f64| {
        let b = model.k - omega * omega + 0.75 * model.k3 * y;
        y * (b * b + (model.c * omega).powi(2)) - p * p
    };
    let mut roots = Vec::new();
    let n = 20_000;
    for i in 0..n {
        #[allow(clippy::cast_precision_loss)]
        let (mut lo, mut hi) = (i as f64 * 1e-3, (i + 1) as f64 * 1e-3);
        if g(lo) * g(hi) > 0.0 {
            continue;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if g(lo) * g(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        roots.push((0.5 * (lo + hi)).sqrt());
    }
    roots
}

/// With one harmonic, harmonic balance solves the classical frequency–amplitude relation of
/// the Duffing oscillator exactly (the cube of a first harmonic has harmonics 1 and 3, both
/// resolved on the 16 samples): below resonance, above it, and at Ω = 1.2 where the
/// hardening curve has three branches, found from a small and a large guess.
#[test]
fn one_harmonic_of_duffing_is_the_classical_relation_on_every_branch() {
    let (model, p) = duffing();
    // Guesses (a1, b1) of x = a1 cos Ωt + b1 sin Ωt: in phase with the load below resonance,
    // in antiphase above it on the lower branch, lagging by about π/2 on the upper one.
    for (omega, guesses) in [
        (0.8, vec![[0.0, 0.5]]),
        (1.6, vec![[0.0, -0.2]]),
        (1.2, vec![[0.0, -0.8], [-1.9, 0.0]]),
    ] {
        let exact = first_harmonic_amplitudes(&model, p, omega);
        let (drive, frequency) = sine(p, omega);
        let mut found = Vec::new();
        for [a1, b1] in guesses {
            let o = balance(
                &model,
                &drive,
                frequency,
                1.0 / frequency,
                1,
                vec![0.0, a1, b1],
            )
            .unwrap();
            let amplitude = o.coefficients[1].hypot(o.coefficients[2]);
            assert!(o.coefficients[0].abs() < 1e-14, "{:?}", o.coefficients);
            let nearest = exact
                .iter()
                .map(|e| (amplitude - e).abs())
                .fold(f64::MAX, f64::min);
            assert!(
                nearest < 1e-9 * amplitude,
                "Ω {omega}: A {amplitude} against {exact:?}"
            );
            found.push(amplitude);
        }
        if found.len() == 2 {
            assert_eq!(exact.len(), 3, "{exact:?}");
            assert!(
                (found[0] - exact[0]).abs() < 1e-9 && (found[1] - exact[2]).abs() < 1e-9,
                "the lower and upper branches: {found:?} against {exact:?}"
            );
        }
    }
}

/// With 24 harmonics, harmonic balance and shooting (two algorithms, one model) find the same
/// Duffing orbit on each branch, and harmonic balance's error estimate is small where they
/// agree.
#[test]
fn many_harmonics_of_duffing_meet_shooting() {
    let (model, p) = duffing();
    let shot = Shot(Duffing { ..model });
    // The guesses of `one_harmonic_of_duffing_is_the_classical_relation_on_every_branch`.
    for (omega, [a1, b1]) in [
        (0.8, [0.0, 0.7]),
        (1.2, [0.0, -0.85]),
        (1.2, [-1.9, 0.0]),
        (1.6, [0.0, -0.2]),
    ] {
        let (drive, frequency) = sine(p, omega);
        let mut c = vec![0.0; 49];
        c[1] = a1;
        c[2] = b1;
        let o = balance(&shot.0, &drive, frequency, 1.0 / frequency, 24, c).unwrap();
        let found = fixed_point(
            &shot,
            &drive,
            frequency,
            1.0 / frequency,
            o.start.clone(),
            &options(),
            &mut RunStats::default(),
        )
        .unwrap();
        let off = (o.start[0] - found.start[0])
            .abs()
            .max((o.start[1] - found.start[1]).abs() / omega);
        assert!(
            off < 1e-8 * o.amplitude,
            "Ω {omega}, A {}: harmonic balance {:?}, shooting {:?}",
            o.amplitude,
            o.start,
            found.start
        );
        assert!(
            o.error_estimate < 1e-8 * o.amplitude,
            "{}",
            o.error_estimate
        );
        // The branch the guess is on: the first harmonic's amplitude within a tenth.
        let a = a1.hypot(b1);
        assert!(
            (o.amplitude - a).abs() < 0.1 * a,
            "{} from {a}",
            o.amplitude
        );
    }
}

/// The folds of the Duffing oscillator x″ + c x′ + x + k3 x³ = P sin Ωt (k = 1) by the
/// actuator's shooting problem and the continuation, against the first-harmonic closed form:
/// on y₊, the right root of y² − (2(1 + κ) − c²) y + (1 + κ)² − P²/a² = 0 (κ = ¾ k3 a², y =
/// Ω²), the extremes of Ω(a). Weakly nonlinear (ζ = 0.02, k3 = 0.1, P = 0.05), the third
/// harmonic moves them by well under 2e-3.
/// The Duffing oscillator of the fold tests: weakly nonlinear (c = 0.04, k3 = 0.1, P = 0.05),
/// its drive family in Ω (rad/s) from 0.8, and the first-harmonic closed form's folds in the
/// order a branch from Ω = 0.8 upwards meets them (the upper one, the jump down, first).
fn weak_duffing() -> (Duffing, DriveFamily, Vec<f64>) {
    let (c, k3, p) = (0.04, 0.1, 0.05);
    let family = DriveFamily {
        drive: SineDrive::new(SineVoltages {
            bias: 1.0,
            amplitude: p,
        })
        .unwrap(),
        frequency: 0.8 / TAU,
        parameter: DriveParameter::Frequency,
        // p is Ω, in rad/s.
        scale: 1.0 / TAU,
    };
    let omega = |a: f64| {
        let kappa = 0.75 * k3 * a * a;
        let b = 2.0 * (1.0 + kappa) - c * c;
        let disc = b * b - 4.0 * ((1.0 + kappa).powi(2) - (p / a).powi(2));
        (disc >= 0.0).then(|| (0.5 * (b + disc.sqrt())).sqrt())
    };
    let scan: Vec<f64> = (1..200_000)
        .filter_map(|i| omega(1e-5 * f64::from(i)))
        .collect();
    let mut extremes: Vec<f64> = scan
        .windows(3)
        .filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0)
        .map(|w| w[1])
        .collect();
    extremes.reverse();
    (Duffing { c, k: 1.0, k3 }, family, extremes)
}

/// The folds of a branch from Ω = 0.8 to 1.3 against the closed form's, to 2e-3 (the third
/// harmonic moves them by well under that), with a multiplier at +1 at each.
fn check_folds(b: &dea_analysis::continuation::Branch, exact: &[f64]) {
    assert_eq!(b.end, BranchEnd::Bound { parameter: 1.3 });
    let folds: Vec<_> = b
        .special
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .collect();
    assert_eq!(
        (folds.len(), exact.len()),
        (2, 2),
        "{:?} {exact:?}",
        b.special
    );
    for (fold, exact) in folds.iter().zip(exact) {
        let found = fold.point.parameter;
        assert!(
            (found / exact - 1.0).abs() < 2e-3,
            "fold at Ω = {found}, closed form {exact}"
        );
        assert!(
            (fold.point.multipliers[0].re - 1.0).abs() < 1e-4,
            "{:?}",
            fold.point.multipliers
        );
    }
}

/// Short steps, so that the folds are bracketed closely.
fn short_steps() -> ContinuationOptions {
    ContinuationOptions {
        initial_step: 0.005,
        max_step: 0.005,
        ..ContinuationOptions::default()
    }
}

/// The folds of the Duffing oscillator x″ + c x′ + x + k3 x³ = P sin Ωt (k = 1) by the
/// actuator's shooting problem and the continuation, against the first-harmonic closed form:
/// on y₊, the right root of y² − (2(1 + κ) − c²) y + (1 + κ)² − P²/a² = 0 (κ = ¾ k3 a², y =
/// Ω²), the extremes of Ω(a). Liouville's product exp(−c T) holds at every point.
#[test]
fn the_shooting_branch_finds_the_duffing_folds() {
    let (duffing, family, exact) = weak_duffing();
    let c = duffing.c;
    let shot = Shot(duffing);
    let mut problem = ShootingBranch::new(&shot, family, options().solver).unwrap();
    let (drive, frequency) = sine(family.drive.amplitude(), 0.8);
    let first = fixed_point(
        &shot,
        &drive,
        frequency,
        1.0 / frequency,
        vec![0.0, 0.0],
        &options(),
        &mut RunStats::default(),
    )
    .unwrap();
    let start = Start {
        state: problem.unknowns(&first.start),
        parameter: 0.8,
        increasing: true,
    };
    let b = continue_branch(&mut problem, &start, (0.8, 1.3), &short_steps()).unwrap();
    check_folds(&b, &exact);
    for q in &b.points {
        let det = q.multipliers[0].modulus() * q.multipliers[1].modulus();
        let liouville = (-c * TAU / q.parameter).exp();
        assert!(
            (det / liouville - 1.0).abs() < 1e-6,
            "{det} against {liouville}"
        );
    }
}

/// The same folds by the actuator's harmonic-balance problem (8 harmonics, Hill's
/// multipliers) and the same continuation.
#[test]
fn the_harmonic_branch_finds_the_duffing_folds() {
    let (duffing, family, exact) = weak_duffing();
    let mut problem = HarmonicBranch::new(&duffing, family, Harmonics::new(8).unwrap()).unwrap();
    let (drive, frequency) = sine(family.drive.amplitude(), 0.8);
    let first = balance(
        &duffing,
        &drive,
        frequency,
        1.0 / frequency,
        8,
        vec![0.0; 17],
    )
    .unwrap();
    let start = Start {
        state: problem.unknowns(&first.coefficients),
        parameter: 0.8,
        increasing: true,
    };
    let b = continue_branch(&mut problem, &start, (0.8, 1.3), &short_steps()).unwrap();
    check_folds(&b, &exact);
}
