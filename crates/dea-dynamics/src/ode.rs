//! The equation of motion (Eq. 7, Eq. 11) integrated by dea-ode's DOP853 ([`dea_ode::rk8`]),
//! BDF ([`dea_ode::bdf`]) or its switch between the two ([`dea_ode::switch`]), or by diffsol
//! (Tsit45, ESDIRK34, TR-BDF2).
//!
//! With the state x = (D, Ḋ), the restoring force R = M G of [`crate::actuator`], a damping law
//! ζ and a drive Φ(t),
//!
//! ```text
//! dD/dt = Ḋ
//! dḊ/dt = −(R(D, Φ(t)) + ζ(t) Ḋ) / M                     (Eq. 7: D̈ + (ζ/M) Ḋ + G(D, Φ) = 0)
//! J     = [[0, 1], [−(∂R/∂D)/M, −ζ/M]]                   (analytic, for the implicit solvers)
//! ```
//!
//! The run stops, and says so, when the block reaches a frame (D = 0 or D = L0) or when the
//! active film reaches loss of tension (Eq. 9) or electrical breakdown (Eq. 10); these are
//! root functions that the integrator locates between steps. Beyond the admissible travel
//! (which only trial stages of a step that crosses a frame can reach) the force is continued
//! linearly from the nearest admissible position; no sample is ever taken there, because the
//! run stops at the crossing.
//!
//! Samples come from the integrator's dense output between steps, so the sample rate does not limit
//! the step size; the step cap is raised to [`SolverOptions::max_steps`] so that long runs
//! complete. The cost of every run is returned in [`RunStats`].

use dea_numerics::{ParameterError, check};
use diffsol::{
    NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations, OdeSolverMethod,
    OdeSolverProblem, OdeSolverStopReason, Vector,
};
use serde::{Deserialize, Serialize};

pub(crate) mod own;

use crate::events::ROOTS;
use crate::films::Films;
use crate::system::{ForceField, System, Variational};
use crate::trajectory::Sampler;
use crate::{
    Drive, DynamicsError, Event, Events, Method, Model, RunStats, Sampling, SimulationOptions,
    SolverOptions, Trajectory,
};

type Mat = NalgebraMat<f64>;
type Lu = NalgebraLU<f64>;
type Vec64 = NalgebraVec<f64>;

/// Integrates a model under a drive and samples the trajectory.
///
/// # Example
/// ```
/// use dea_dynamics::{simulate, Drive, Model, Sampling, SimulationOptions};
/// // The paper's Fig. 6: 2 kV at 24.1 Hz, ζ = 0.181 N s/m, sampled at 1 kHz for 0.5 s.
/// let run = simulate(
///     &Model::paper(),
///     &Drive::Sine { bias: 0.0, amplitude: 2e3, frequency: 24.1 },
///     &Sampling::Rate { rate: 1e3, duration: 0.5 },
///     &SimulationOptions::default(),
/// )?;
/// assert_eq!(run.time.len(), 501);
/// assert!(run.event.is_none());
/// // The block moves up from D0 = 14 mm, by a fraction of a millimetre.
/// let top = run.position.iter().cloned().fold(f64::MIN, f64::max);
/// assert!(top > 0.014 && top < 0.015);
/// # Ok::<(), dea_dynamics::DynamicsError>(())
/// ```
pub fn simulate(
    model: &Model,
    drive: &Drive,
    sampling: &Sampling,
    options: &SimulationOptions,
) -> Result<Trajectory, DynamicsError> {
    // The cone's run is compiled here, with the crate's own inlining, rather than in each
    // caller's crate: 11 % faster on the Fig. 6 transient (docs/performance.md).
    simulate_films(model, drive, sampling, options)
}

/// [`simulate`] for any film model: the paper's cones, or a membrane actuator's films
/// (`crate::membrane::MembraneFilms`), through the same integrators.
///
/// # Errors
/// As [`simulate`].
pub fn simulate_films<F: Films + Clone>(
    model: &Model<F>,
    drive: &Drive,
    sampling: &Sampling,
    options: &SimulationOptions,
) -> Result<Trajectory, DynamicsError> {
    let times = sampling.times()?;
    let t_end = times.last().copied().unwrap_or(0.0);
    let [d_start, v_start] = initial_state(model, options.initial)?;
    check_run(model, drive, &options.solver, 0.0, t_end)?;
    let field = ForceField::new(model, drive);
    let origin = field.origin;
    let x0 = [d_start - origin, v_start];
    let mut traj = Trajectory {
        time: Vec::with_capacity(times.len()),
        position: Vec::with_capacity(times.len()),
        velocity: Vec::with_capacity(times.len()),
        event: None,
        stats: RunStats::default(),
    };
    let mut next = 0;
    let mut record = |t: f64, x: &[f64]| {
        traj.time.push(t);
        traj.position.push(origin + x[0]);
        traj.velocity.push(x[1]);
    };
    let (end, stats) = run(
        &field,
        options,
        x0,
        0.0,
        t_end,
        &mut |upto, interp: &mut dyn FnMut(f64) -> [f64; 2]| {
            while next < times.len() && times[next] <= upto {
                let t = times[next];
                record(t, &interp(t));
                next += 1;
            }
        },
    )?;
    traj.event = end;
    traj.stats = stats;
    Ok(traj)
}

/// The state at the end of a run from (t0, x0) over `duration`, the Jacobian of that state
/// with respect to x0 (the monodromy matrix when `duration` is the drive's period), and the
/// run's cost. Used by shooting for periodic orbits. Events are not checked.
pub fn flow_map(
    model: &Model,
    drive: &Drive,
    start_time: f64,
    start: [f64; 2],
    duration: f64,
    solver: &SolverOptions,
) -> Result<FlowMap, DynamicsError> {
    flow_map_films(model, drive, start_time, start, duration, solver)
}

/// [`flow_map`] for any film model.
///
/// # Errors
/// As [`flow_map`].
pub fn flow_map_films<F: Films + Clone>(
    model: &Model<F>,
    drive: &Drive,
    start_time: f64,
    start: [f64; 2],
    duration: f64,
    solver: &SolverOptions,
) -> Result<FlowMap, DynamicsError> {
    check::positive("duration", duration)?;
    check_run(model, drive, solver, start_time, start_time + duration)?;
    check::finite("initial position", start[0])?;
    check::finite("initial velocity", start[1])?;
    let field = ForceField::new(model, drive);
    let variational = Variational(&field);
    let x0 = [start[0] - field.origin, start[1], 1.0, 0.0, 0.0, 1.0];
    let opts = SimulationOptions {
        solver: *solver,
        initial: None,
        events: Events {
            frames: false,
            failure: false,
        },
    };
    let mut last = [0.0; 6];
    let t_end = start_time + duration;
    let (_, stats) = run(
        &variational,
        &opts,
        x0,
        start_time,
        t_end,
        &mut |upto, interp| {
            if upto >= t_end {
                last = interp(t_end);
            }
        },
    )?;
    Ok(FlowMap {
        state: [field.origin + last[0], last[1]],
        jacobian: [[last[2], last[4]], [last[3], last[5]]],
        stats,
    })
}

/// The result of [`flow_map`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlowMap {
    /// (D, Ḋ) at the end.
    pub state: [f64; 2],
    /// ∂x(end)/∂x(start), row-major.
    pub jacobian: [[f64; 2]; 2],
    /// The run's cost.
    pub stats: RunStats,
}

pub(crate) fn initial_state<F: Films + Clone>(
    model: &Model<F>,
    initial: Option<[f64; 2]>,
) -> Result<[f64; 2], DynamicsError> {
    let a = model.films();
    match initial {
        None => Ok([a.reference_position(), 0.0]),
        Some([d, v]) => {
            // The position must be one where the force balance holds.
            a.force_and_stiffness(d, 0.0)?;
            check::finite("initial velocity", v)?;
            Ok([d, v])
        }
    }
}

/// Validates a run: drive, solver options, and a damping law that the drive can feed and that
/// stays non-negative over the run.
pub(crate) fn check_run<F: Films + Clone>(
    model: &Model<F>,
    drive: &Drive,
    solver: &SolverOptions,
    t0: f64,
    t1: f64,
) -> Result<(), DynamicsError> {
    drive.validate()?;
    solver.validate()?;
    if model.damping().depends_on_frequency() {
        let (Some(f0), Some(f1)) = (drive.frequency(t0), drive.frequency(t1)) else {
            return Err(DynamicsError::DampingNeedsFrequency);
        };
        let zmin = model.damping().minimum_over(f0.min(f1), f0.max(f1));
        if zmin.is_nan() || zmin < 0.0 {
            return Err(DynamicsError::Damping(ParameterError::new(
                "polynomial",
                zmin,
                "a law whose smallest value over the run's drive frequencies is at least zero",
            )));
        }
    }
    Ok(())
}

/// Integrates `sys` from (t0, x0) to t_end with the chosen method (DOP853, BDF and the switch
/// by dea-ode's integrators in [`own::run_own`], the others by building the diffsol problem) and hands each step to `sampler`. Returns the event that stopped the
/// run, if any.
pub(crate) fn run<S: System, const N: usize>(
    sys: &S,
    options: &SimulationOptions,
    x0: [f64; N],
    t0: f64,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(Option<Event>, RunStats), DynamicsError> {
    debug_assert_eq!(S::N, N);
    let events = options.events;
    let so = options.solver;
    let field = sys.field();
    if matches!(so.method, Method::Dop853 | Method::Auto | Method::Bdf) {
        return own::run_own(sys, options, x0, t0, t_end, sampler);
    }
    let build = OdeBuilder::<Mat>::new()
        .t0(t0)
        .rtol(so.rtol)
        .atol([so.atol; N])
        .rhs_implicit(
            |x: &[f64], _p: &[f64], t: f64, y: &mut [f64]| sys.rhs(x, t, y),
            |x: &[f64], _p: &[f64], t: f64, v: &[f64], y: &mut [f64]| sys.jacobian(x, t, v, y),
        )
        .init(
            move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&x0),
            N,
        )
        .root(
            |x: &[f64], _p: &[f64], t: f64, g: &mut [f64]| sys.roots(x, t, events, g),
            ROOTS.len(),
        )
        .build();
    let mut problem = build.map_err(|e| solver_error(so.method, t0, &e))?;
    problem.ode_options.max_number_timesteps = so.max_steps;
    let result = match so.method {
        Method::Tsit45 => {
            let s = problem
                .tsit45()
                .map_err(|e| solver_error(so.method, t0, &e))?;
            step_through(s, &problem, so.method, sys, events, t_end, sampler)
        }
        Method::Esdirk34 => {
            let s = problem
                .esdirk34::<Lu>()
                .map_err(|e| solver_error(so.method, t0, &e))?;
            step_through(s, &problem, so.method, sys, events, t_end, sampler)
        }
        Method::TrBdf2 => {
            let s = problem
                .tr_bdf2::<Lu>()
                .map_err(|e| solver_error(so.method, t0, &e))?;
            step_through(s, &problem, so.method, sys, events, t_end, sampler)
        }
        Method::Dop853 | Method::Auto | Method::Bdf => unreachable!("integrated by run_own above"),
    };
    if let Some(e) = field.failure.take() {
        return Err(e);
    }
    result
}

fn solver_error(method: Method, time: f64, e: &diffsol::DiffsolError) -> DynamicsError {
    DynamicsError::Solver {
        solver: method.name(),
        time,
        message: e.to_string(),
    }
}

fn to_array<const N: usize>(v: &Vec64) -> [f64; N] {
    let mut out = [0.0; N];
    for (i, o) in out.iter_mut().enumerate() {
        *o = v.get_index(i);
    }
    out
}

/// The stepping loop shared by every method.
fn step_through<'p, Eqn, Solver, S: System, const N: usize>(
    mut solver: Solver,
    _problem: &'p OdeSolverProblem<Eqn>,
    method: Method,
    sys: &S,
    events: Events,
    t_end: f64,
    sampler: &mut Sampler<'_, N>,
) -> Result<(Option<Event>, RunStats), DynamicsError>
where
    Eqn: OdeEquations<T = f64, V = Vec64> + 'p,
    Solver: OdeSolverMethod<'p, Eqn>,
{
    let field = sys.field();
    let t0 = solver.state().t;
    let x0: [f64; N] = to_array(solver.state().y);
    sampler(t0, &mut |_| x0);
    let stats = |solver: &Solver| {
        let s = solver.get_statistics();
        RunStats {
            steps: s.number_of_steps,
            rejected_steps: s.number_of_error_test_failures,
            force_evaluations: field.evaluations.get(),
            jacobian_evaluations: field.jacobians.get(),
            newton_iterations: s.number_of_nonlinear_solver_iterations,
            factorisations: s.number_of_linear_solver_setups,
        }
    };
    if t_end <= t0 {
        return Ok((None, stats(&solver)));
    }
    if let Some(ev) = event_at_start(sys, events, t0, &x0) {
        return Ok((Some(ev), stats(&solver)));
    }
    solver
        .set_stop_time(t_end)
        .map_err(|e| solver_error(method, t0, &e))?;
    let mut buf = solver.state().y.clone();
    loop {
        let reason = solver.step();
        if let Some(e) = field.failure.take() {
            return Err(e);
        }
        let t = solver.state().t;
        let reason = reason.map_err(|e| solver_error(method, t, &e))?;
        let mut interp = |tau: f64| -> [f64; N] {
            if tau >= t {
                to_array(solver.state().y)
            } else {
                match solver.interpolate_inplace(tau, &mut buf) {
                    Ok(()) => to_array(&buf),
                    Err(_) => to_array(solver.state().y),
                }
            }
        };
        match reason {
            OdeSolverStopReason::InternalTimestep => sampler(t, &mut interp),
            OdeSolverStopReason::TstopReached => {
                sampler(t_end, &mut interp);
                return Ok((None, stats(&solver)));
            }
            OdeSolverStopReason::RootFound(t_root, index) => {
                let x = interp(t_root);
                sampler(t_root, &mut interp);
                let ev = event(field, index, t_root, x[0], x[1]);
                return Ok((Some(ev), stats(&solver)));
            }
        }
    }
}

/// An event that already holds at the start of a run.
fn event_at_start<S: System>(sys: &S, events: Events, t0: f64, x0: &[f64]) -> Option<Event> {
    let mut g = [0.0; ROOTS.len()];
    sys.roots(x0, t0, events, &mut g);
    g.iter()
        .position(|&v| v <= 0.0)
        .map(|i| event(sys.field(), i, t0, x0[0], x0[1]))
}

/// The event `index` at time t with the ODE state (D − D0, Ḋ).
fn event<F: Films + ?Sized>(
    field: &ForceField<'_, F>,
    index: usize,
    time: f64,
    displacement: f64,
    velocity: f64,
) -> Event {
    let position = field.origin + displacement;
    Event {
        kind: ROOTS[index],
        time,
        position,
        velocity,
        voltage: field.drive.voltage(time),
    }
}
