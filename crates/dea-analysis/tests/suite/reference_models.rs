//! A film model that is not a film: a linear oscillator x″ + 2ζω x′ + ω² x = g Φ(t)², forced
//! like the actuator by the square of the drive's voltage, whose steady state is known in
//! closed form. It runs through the same Newton iteration on the period map
//! ([`dea_analysis::periodic`]) as the elastic and viscous films, integrated by dea-ode's
//! DOP853 with its variational equations, and must land on that closed form.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::f64::consts::TAU;

use dea_analysis::AnalysisError;
use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::periodic::{NewtonOptions, PeriodMap, PeriodicModel, fixed_point};
use dea_dynamics::{Drive, RunStats, SolverOptions};
use dea_ode::{Ode, Settings, rk8};

/// x″ + 2ζω x′ + ω² x = g Φ(t)².
struct Linear {
    omega: f64,
    zeta: f64,
    gain: f64,
}

/// The oscillator's state (x, v) and the two columns of ∂(x, v)/∂(x0, v0): six states.
struct Variational<'a> {
    model: &'a Linear,
    drive: &'a Drive,
}

impl Variational<'_> {
    /// The system's matrix A of (x, v)′ = A (x, v) + (0, g Φ²).
    fn matrix(&self) -> [[f64; 2]; 2] {
        let Linear { omega, zeta, .. } = *self.model;
        [[0.0, 1.0], [-omega * omega, -2.0 * zeta * omega]]
    }
}

impl Ode<6> for Variational<'_> {
    fn derivative(&self, t: f64, x: &[f64; 6], dx: &mut [f64; 6]) {
        let a = self.matrix();
        let phi = self.drive.voltage(t);
        for c in 0..3 {
            let (p, q) = (x[2 * c], x[2 * c + 1]);
            dx[2 * c] = a[0][0] * p + a[0][1] * q;
            dx[2 * c + 1] = a[1][0] * p + a[1][1] * q;
        }
        dx[1] += self.model.gain * phi * phi;
    }
    fn roots(&self, _t: f64, _x: &[f64; 6], _g: &mut [f64]) {}
    fn failed(&self) -> bool {
        false
    }
}

impl Linear {
    /// (x, v) and its two variational columns after `duration` from `x` at t = 0.
    fn run(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<([f64; 6], RunStats), AnalysisError> {
        let ode = Variational { model: self, drive };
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
        .expect("a linear oscillator integrates");
        let stats = RunStats {
            steps: counts.accepted,
            ..RunStats::default()
        };
        Ok((end, stats))
    }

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

impl PeriodicModel for Linear {
    fn states(&self) -> usize {
        2
    }
    fn scale(&self, i: usize, period: f64) -> f64 {
        if i == 0 { 1e-3 } else { 1e-3 * TAU / period }
    }
    fn travel(&self) -> (f64, f64) {
        (-1.0, 1.0)
    }
    fn period_map(
        &self,
        drive: &Drive,
        x: &[f64],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<PeriodMap, AnalysisError> {
        let (end, stats) = self.run(drive, x, duration, solver)?;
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
        let (end, stats) = self.run(drive, x, duration, solver)?;
        Ok((vec![end[0], end[1]], stats))
    }
    fn decay_time(&self, _frequency: f64) -> f64 {
        1.0 / (self.zeta * self.omega)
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
        let exact = model.steady_start(bias, amplitude, frequency);
        // The orbit's size: its static part g (B² + A²/2)/ω², in m.
        let size = model.gain * (bias * bias + 0.5 * amplitude * amplitude) / model.omega.powi(2);
        let off = [
            (found.start[0] - exact[0]).abs() / size,
            (found.start[1] - exact[1]).abs() / (size * model.omega),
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
        let liouville = (-2.0 * zeta * model.omega * forcing.period()).exp();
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
    let model = Linear {
        omega: TAU * 10.0,
        zeta: 0.05,
        gain: 1e-6,
    };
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
    let exact = model.steady_start(bias, amplitude, frequency);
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
