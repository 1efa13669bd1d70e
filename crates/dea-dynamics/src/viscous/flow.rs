//! The period map of a viscous model and its Jacobian: the state (D − D0, Ḋ, z) with the N
//! columns of ∂x/∂x0, each obeying dY/dt = J(x) Y with the dense Jacobian of the viscous
//! system, for shooting.

use crate::ode::{check_run, run};
use crate::system::{ForceField, System};
use crate::{Drive, DynamicsError, Events, RunStats, SimulationOptions, SolverOptions};
use dea_numerics::{ParameterError, check};

use super::system::ViscousField;
use super::{MAX_BRANCHES, ViscousModel};

/// The end of a run of a viscous model and the Jacobian of that end with respect to the
/// start (the monodromy matrix over a period).
#[derive(Debug, Clone, PartialEq)]
pub struct ViscousFlowMap {
    /// (D, Ḋ, z) at the end.
    pub state: Vec<f64>,
    /// ∂x(end)/∂x(start), rows of the N × N matrix.
    pub jacobian: Vec<Vec<f64>>,
    /// The run's cost.
    pub stats: RunStats,
}

/// The viscous system with its N variational columns: NV = N + N² states.
struct ViscousVariational<'f, 'a, const N: usize, const NV: usize>(ViscousField<'f, 'a, N>);

impl<const N: usize, const NV: usize> ViscousVariational<'_, '_, N, NV> {
    /// The dense Jacobian of the viscous system at x (row-major), or `None` (the failure kept).
    fn dense(&self, x: &[f64], t: f64) -> Option<[[f64; N]; N]> {
        let v = &self.0;
        let f = v.field;
        let (_, k) = f.force(f.origin + x[0], t);
        let b = v.branches(x)?;
        let m = v.viscous.model().mass();
        let mut j = [[0.0; N]; N];
        j[0][1] = 1.0;
        j[1][0] = -(k + b.d_position) / m;
        j[1][1] = -f.damping(t) / m;
        for i in 0..N - 2 {
            j[1][2 + i] = -b.d_internal[i] / m;
            j[2 + i][0] = b.rates_d_position[i];
            let first = i - i % 2;
            j[2 + i][2 + first] = b.rates_d_internal[i][0];
            j[2 + i][3 + first] = b.rates_d_internal[i][1];
        }
        Some(j)
    }
}

impl<const N: usize, const NV: usize> System for ViscousVariational<'_, '_, N, NV> {
    type Films = crate::Actuator;
    const N: usize = NV;
    const SPECTRAL_STATES: usize = N;
    fn field(&self) -> &ForceField<'_> {
        self.0.field
    }
    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]) {
        self.0.rhs(&x[..N], t, &mut y[..N]);
        let Some(j) = self.dense(x, t) else {
            y.fill(0.0);
            return;
        };
        for c in 0..N {
            let col = &x[N + c * N..N + (c + 1) * N];
            for (r, row) in j.iter().enumerate() {
                y[N + c * N + r] = row.iter().zip(col).map(|(a, b)| a * b).sum();
            }
        }
    }
    /// The Jacobian without the second-derivative terms that couple the columns back to the
    /// state: an inexact Newton Jacobian for the implicit methods, as for the elastic
    /// variational system.
    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        let f = self.0.field;
        f.jacobians.set(f.jacobians.get() + 1);
        let Some(j) = self.dense(x, t) else {
            y.fill(0.0);
            return;
        };
        for c in 0..=N {
            let (off, col) = if c == 0 {
                (0, &v[..N])
            } else {
                (N + (c - 1) * N, &v[N + (c - 1) * N..N + c * N])
            };
            for (r, row) in j.iter().enumerate() {
                y[off + r] = row.iter().zip(col).map(|(a, b)| a * b).sum();
            }
        }
    }
}

/// The state at the end of a run of `viscous` from (t0, x0) over `duration` (x0 = (D, Ḋ, z)),
/// and its Jacobian with respect to x0. Events are not checked.
pub fn viscous_flow_map(
    viscous: &ViscousModel,
    drive: &Drive,
    start_time: f64,
    start: &[f64],
    duration: f64,
    solver: &SolverOptions,
) -> Result<ViscousFlowMap, DynamicsError> {
    check::positive("duration", duration)?;
    let n = 2 + viscous.internal_states();
    if start.len() != n || start.iter().any(|v| !v.is_finite()) {
        return Err(ParameterError::new(
            "initial state",
            #[allow(clippy::cast_precision_loss)]
            {
                start.len() as f64
            },
            "2 + 4 finite numbers a branch",
        )
        .into());
    }
    macro_rules! by_branches {
        ($($k:literal => ($n:literal, $nv:literal)),*) => {
            match viscous.branches().len() {
                $($k => go::<$n, $nv>(viscous, drive, start_time, start, duration, solver),)*
                _ => unreachable!("a viscous model has 1 to MAX_BRANCHES branches"),
            }
        };
    }
    const _: () = assert!(MAX_BRANCHES == 6);
    by_branches!(1 => (6, 42), 2 => (10, 110), 3 => (14, 210), 4 => (18, 342), 5 => (22, 506), 6 => (26, 702))
}

fn go<const N: usize, const NV: usize>(
    viscous: &ViscousModel,
    drive: &Drive,
    start_time: f64,
    start: &[f64],
    duration: f64,
    solver: &SolverOptions,
) -> Result<ViscousFlowMap, DynamicsError> {
    debug_assert_eq!(NV, N + N * N);
    let model = viscous.model();
    check_run(model, drive, solver, start_time, start_time + duration)?;
    let field = ForceField::new(model, drive);
    let sys = ViscousVariational::<N, NV>(ViscousField {
        field: &field,
        viscous,
    });
    let mut x0 = [0.0; NV];
    x0[..N].copy_from_slice(start);
    x0[0] -= field.origin;
    for c in 0..N {
        x0[N + c * N + c] = 1.0;
    }
    let opts = SimulationOptions {
        solver: *solver,
        initial: None,
        events: Events {
            frames: false,
            failure: false,
        },
    };
    let t_end = start_time + duration;
    let mut last = [0.0; NV];
    let (_, stats) = run(&sys, &opts, x0, start_time, t_end, &mut |upto, interp| {
        if upto >= t_end {
            last = interp(t_end);
        }
    })?;
    let mut state = last[..N].to_vec();
    state[0] += field.origin;
    let jacobian = (0..N)
        .map(|r| (0..N).map(|c| last[N + c * N + r]).collect())
        .collect();
    Ok(ViscousFlowMap {
        state,
        jacobian,
        stats,
    })
}
