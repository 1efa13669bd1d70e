//! The integrators on standard problems with published reference solutions
//! ([`problems`]): each solved to a stated accuracy, and the convergence order of each method
//! (and of each order of the BDF) measured on nonlinear problems.

#![allow(
    clippy::panic,
    clippy::expect_used,
    clippy::unwrap_used,
    reason = "tests"
)]

mod problems;

use dea_ode::{Counts, Ode, Sampler, Settings, StepError, bdf, rk8, switch};
use problems::{Problem, relative_error};

/// A method of the crate, as one signature.
#[derive(Debug, Clone, Copy)]
enum Method {
    Dop853,
    Bdf(usize),
    Switch,
}

/// A run of `problem` by `method` with `settings`, each step handed to `sampler`.
fn run<const N: usize, S: Ode<N>>(
    problem: &Problem<N, S>,
    method: Method,
    settings: &Settings,
    sampler: &mut Sampler<'_, N>,
) -> Result<Counts, StepError> {
    let (s, y0, t1) = (&problem.system, problem.start, problem.t_end);
    let (_, counts) = match method {
        Method::Dop853 => rk8::integrate(s, settings, y0, 0.0, t1, sampler)?,
        Method::Bdf(k) => bdf::integrate_up_to(s, settings, k, y0, 0.0, t1, sampler)?,
        Method::Switch => switch::integrate(s, settings, y0, 0.0, t1, sampler)?,
    };
    Ok(counts)
}

/// Settings of rtol `tol` and atol `tol` × `atol_scale`, with a budget no case reaches.
fn settings(tol: f64, atol_scale: f64) -> Settings {
    Settings {
        rtol: tol,
        atol: tol * atol_scale,
        max_steps: 10_000_000,
        ..Settings::default()
    }
}

/// The end state of `problem` by `method` at rtol = `tol`, atol = `tol` × `atol_scale`.
fn solve<const N: usize, S: Ode<N>>(
    problem: &Problem<N, S>,
    method: Method,
    tol: f64,
    atol_scale: f64,
) -> Result<([f64; N], Counts), StepError> {
    let mut end = problem.start;
    let mut sampler = |t: f64, at: &mut dyn FnMut(f64) -> [f64; N]| end = at(t);
    let counts = run(problem, method, &settings(tol, atol_scale), &mut sampler)?;
    Ok((end, counts))
}

/// One case: a problem by a method at rtol `tol` (atol = `tol` × `atol_scale`), and the
/// largest relative error allowed at the end, as a multiple of `tol`.
///
/// The multiples are the global error's amplification of the local tolerance, which is the
/// problem's: about 10–30 for the stiff problems and the Brusselator by DOP853 (measured from
/// 1e-4 to 1e-10), some 150 for the Brusselator by BDF (a non-stiff problem, its oscillation
/// carries the phase error along), and 10⁴ for the Arenstorf orbit, whose two close passes of
/// the Moon amplify a local error by that much over a period (Hairer, Nørsett and Wanner,
/// Sect. II.0). Each bound is a round number above what was measured.
fn check<const N: usize, S: Ode<N>>(
    problem: &Problem<N, S>,
    methods: &[Method],
    (tol, atol_scale): (f64, f64),
    floor: f64,
    multiple: f64,
) {
    for &m in methods {
        let (y, counts) = solve(problem, m, tol, atol_scale)
            .unwrap_or_else(|e| panic!("{} by {m:?}: {e}", problem.name));
        let error = relative_error(&y, &problem.reference, floor);
        assert!(
            error <= multiple * tol,
            "{} by {m:?} at {tol:e}: error {error:e} ({} steps)",
            problem.name,
            counts.accepted
        );
        // And the answer tightens with the tolerance (tolerance proportionality): a hundred
        // times tighter gives an error at least ten times smaller (or below 1e-12).
        let (y, _) = solve(problem, m, tol / 100.0, atol_scale).expect("tighter");
        let tighter = relative_error(&y, &problem.reference, floor);
        assert!(
            tighter <= (0.1 * error).max(1e-12),
            "{} by {m:?}: {error:e} at {tol:e}, {tighter:e} at {:e}",
            problem.name,
            tol / 100.0
        );
    }
}

const STIFF: [Method; 3] = [Method::Bdf(6), Method::Bdf(5), Method::Switch];

#[test]
fn van_der_pol_at_mu_1000() {
    check(&problems::van_der_pol(), &STIFF, (1e-8, 1.0), 1.0, 100.0);
}

#[test]
fn robertson_to_40_and_to_1e11() {
    check(&problems::robertson_40(), &STIFF, (1e-8, 1e-6), 0.0, 100.0);
    // y2 is 8e-14 at the end: atol 1e-18 resolves it.
    check(
        &problems::robertson_1e11(),
        &STIFF,
        (1e-8, 1e-10),
        0.0,
        100.0,
    );
}

#[test]
fn hires() {
    let mut methods = STIFF.to_vec();
    // Mildly stiff: DOP853 solves it too, on its stability cap (some 6500 steps).
    methods.push(Method::Dop853);
    check(&problems::hires(), &methods, (1e-8, 1e-4), 0.0, 100.0);
}

#[test]
fn the_brusselator() {
    let p = problems::brusselator();
    check(
        &p,
        &[Method::Dop853, Method::Switch],
        (1e-8, 1.0),
        0.0,
        100.0,
    );
    check(&p, &[Method::Bdf(5)], (1e-8, 1.0), 0.0, 1000.0);
}

#[test]
fn the_arenstorf_orbit_closes() {
    check(
        &problems::arenstorf(),
        &[Method::Dop853, Method::Switch],
        (1e-8, 1.0),
        1.0,
        1e4,
    );
}

/// The slope of ln(error) against ln(accepted steps), by least squares: the convergence order
/// that a run of adaptive steps shows.
fn order(points: &[(usize, f64)]) -> f64 {
    #[allow(clippy::cast_precision_loss)]
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|&(n, e)| ((n as f64).ln(), e.ln()))
        .collect();
    #[allow(clippy::cast_precision_loss)]
    let n = xy.len() as f64;
    let (mx, my) = xy
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (num, den) = xy.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    -num / den
}

/// The measured order of `method` on the Brusselator over `tols`.
fn measured(method: Method, tols: &[f64]) -> f64 {
    let p = problems::brusselator();
    let points: Vec<(usize, f64)> = tols
        .iter()
        .map(|&tol| {
            let (y, c) = solve(&p, method, tol, 1.0).expect("solves");
            (c.accepted, relative_error(&y, &p.reference, 0.0))
        })
        .collect();
    order(&points)
}

/// Each order of the BDF, held there by `integrate_up_to`, converges at its order on the
/// nonlinear Brusselator: the measured slopes (Brusselator, five tolerances a decade apart,
/// 100 to 3000 steps) were 1.16, 2.42, 3.28, 4.38, 5.27 and 6.41. Adaptive steps show a
/// little more than the order before the asymptotic range; the band [k − 0.25, k + 0.6]
/// holds each order and excludes its neighbours.
#[test]
fn each_bdf_order_converges_at_its_order() {
    // Tolerances where order k takes some 100 to 3000 steps.
    let decades = |from: i32| -> Vec<f64> { (0..5).map(|i| 10f64.powi(from - i)).collect() };
    for (k, tols) in [
        (1_usize, vec![1e-2, 3e-3, 1e-3, 3e-4, 1e-4]),
        (2, decades(-3)),
        (3, decades(-4)),
        (4, decades(-5)),
        (5, decades(-6)),
        (6, decades(-6)),
    ] {
        let slope = measured(Method::Bdf(k), &tols);
        #[allow(clippy::cast_precision_loss)]
        let kf = k as f64;
        assert!(
            slope >= kf - 0.25 && slope <= kf + 0.6,
            "order {k}: slope {slope} over {tols:?}"
        );
    }
}

/// DOP853 converges at order 8 or more on the nonlinear Brusselator: the measured slope from
/// 1e-6 to 1e-12 was 10.9 (53 to 241 steps), above 8 before the asymptotic range as adaptive
/// steps show; an implementation that fell to its fifth-order solution would show some 5 or
/// 6, so the band [7.5, 12] tells them apart.
#[test]
fn dop853_converges_at_order_8() {
    let tols = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
    let slope = measured(Method::Dop853, &tols);
    assert!((7.5..=12.0).contains(&slope), "slope {slope}");
}

#[test]
fn a_bad_order_or_tolerance_is_named() {
    let p = problems::brusselator();
    for (m, tol, name) in [
        (Method::Bdf(0), 1e-6, "max_order"),
        (Method::Bdf(7), 1e-6, "max_order"),
        (Method::Dop853, 0.0, "rtol"),
        (Method::Switch, f64::NAN, "rtol"),
        (Method::Bdf(3), 1.5, "rtol"),
    ] {
        match solve(&p, m, tol, 1.0) {
            Err(StepError::Invalid { name: got, .. }) => assert_eq!(got, name, "{m:?}"),
            other => panic!("{m:?} at {tol}: {other:?}"),
        }
    }
}

/// What a run by `method` gives at `times` (sorted, inside the span) from each step's
/// interpolant, the steps' end times and states, and the largest gap between a step's
/// interpolant at its start and the state the step before ended in.
struct Dense<const N: usize> {
    at_times: Vec<[f64; N]>,
    ends: Vec<(f64, [f64; N])>,
    gap: f64,
}

fn dense_at<const N: usize, S: Ode<N>>(
    problem: &Problem<N, S>,
    method: Method,
    tol: f64,
    times: &[f64],
) -> Dense<N> {
    let mut out = Vec::with_capacity(times.len());
    let mut ends: Vec<(f64, [f64; N])> = Vec::new();
    let mut gap: f64 = 0.0;
    let mut sampler = |t: f64, at: &mut dyn FnMut(f64) -> [f64; N]| {
        if let Some(&(start, end)) = ends.last() {
            gap = gap.max(relative_error(&at(start), &end, 1.0));
        }
        ends.push((t, at(t)));
        while out.len() < times.len() && times[out.len()] <= t {
            out.push(at(times[out.len()]));
        }
    };
    run(problem, method, &settings(tol, 1.0), &mut sampler).expect("solves");
    Dense {
        at_times: out,
        ends,
        gap,
    }
}

/// The largest error of `got` against `reference`, pairwise.
fn worst<const N: usize>(got: &[[f64; N]], reference: &[[f64; N]]) -> f64 {
    assert_eq!(got.len(), reference.len());
    got.iter()
        .zip(reference)
        .map(|(g, r)| relative_error(g, r, 1.0))
        .fold(0.0, f64::max)
}

/// Each method's dense output at 200 pseudo-random times over the Brusselator's span is as
/// accurate as its steps: against DOP853 at rtol 1e-13 at the same times, its error is within
/// twice the largest error at the steps' own ends (plus 10 tol). The steps' error is the run's
/// global error, which for BDF5 peaks mid-run at 1.7e-5 at tol 1e-8 (the oscillation's phase
/// error), above its 1.5e-6 at the end. And each step's interpolant starts at the end values
/// of the step before.
#[test]
fn the_dense_output_is_as_accurate_as_the_steps() {
    let p = problems::brusselator();
    // A linear congruential sequence: the same times on every run.
    let mut seed: u64 = 20_261_221;
    let mut times: Vec<f64> = (0..200)
        .map(|_| {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            #[allow(clippy::cast_precision_loss)]
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            p.t_end * u
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let reference = dense_at(&p, Method::Dop853, 1e-13, &times).at_times;
    assert_eq!(reference.len(), times.len());
    let tol = 1e-8;
    for method in [Method::Dop853, Method::Switch, Method::Bdf(5)] {
        let run = dense_at(&p, method, tol, &times);
        let end_times: Vec<f64> = run.ends.iter().map(|e| e.0).collect();
        let at_ends = dense_at(&p, Method::Dop853, 1e-13, &end_times).at_times;
        let ends: Vec<[f64; 2]> = run.ends.iter().map(|e| e.1).collect();
        let steps = worst(&ends, &at_ends);
        let dense = worst(&run.at_times, &reference);
        assert!(
            dense <= 2.0 * steps + 10.0 * tol,
            "{method:?}: dense output {dense:e}, steps {steps:e}"
        );
        // Each step's interpolant starts where the step before ended, to round-off.
        assert!(
            run.gap <= 1e-13,
            "{method:?}: a gap of {:e} between steps",
            run.gap
        );
    }
}
