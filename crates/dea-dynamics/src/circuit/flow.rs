//! The flow map of a circuit's motion and voltage over a span, with its Jacobian in the start
//! (the monodromy matrix over a period), for shooting: [`circuit_flow_map`].

use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::circuit::system::{CircuitField, CircuitVariational, VARIATIONAL_STATES};
use crate::circuit::{Circuit, CurrentMode, ElectricalFilms, VOLTAGE_UNIT, check_solver};
use crate::ode::check_run;
use crate::ode::own::integrate_own;
use crate::system::ForceField;
use crate::{Drive, DynamicsError, Events, Model, RunStats, SimulationOptions, SolverOptions};

/// The result of [`circuit_flow_map`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CircuitFlowMap {
    /// (D, Ḋ, v) at the end, in m, m/s and V.
    pub state: [f64; 3],
    /// ∂x(end)/∂x(start), row-major, in the same units.
    pub jacobian: [[f64; 3]; 3],
    /// The run's cost.
    pub stats: RunStats,
}

/// The state (D, Ḋ, v) of `model` through `circuit` after `duration` (s) from `start` at
/// `start_time`, and its Jacobian in the start, from the variational equations. Events are not
/// checked. A circuit with a current limit is refused: across its switches the flow is not
/// smooth, and its Jacobian would need the switches' saltation.
///
/// # Errors
/// As [`crate::flow_map`]; a current limit ([`DynamicsError::Circuit`]); a method other than
/// dea-ode's ([`DynamicsError::CircuitMethod`]).
pub fn circuit_flow_map<F: ElectricalFilms + Clone>(
    model: &Model<F>,
    circuit: &Circuit,
    drive: &Drive,
    start_time: f64,
    start: [f64; 3],
    duration: f64,
    solver: &SolverOptions,
) -> Result<CircuitFlowMap, DynamicsError> {
    circuit.validate()?;
    circuit.without_limit(
        "absent for a flow map (shooting, periodic orbits): the flow is not smooth across the \
         limit's switches",
    )?;
    check_solver(solver.method)?;
    check::positive("duration", duration)?;
    check_run(model, drive, solver, start_time, start_time + duration)?;
    for (name, v) in [
        ("initial position", start[0]),
        ("initial velocity", start[1]),
        ("initial film voltage", start[2]),
    ] {
        check::finite(name, v)?;
    }
    let field = ForceField::new(model, drive);
    let base = CircuitField {
        field: &field,
        circuit,
        mode: CurrentMode::Free,
        // The variational system carries no energies.
        energy_unit: 1.0,
    };
    let sys = CircuitVariational(&base);
    let mut x0 = [0.0; VARIATIONAL_STATES];
    x0[0] = start[0] - field.origin;
    x0[1] = start[1];
    x0[2] = start[2] / VOLTAGE_UNIT;
    for c in 0..3 {
        x0[3 * (c + 1) + c] = 1.0;
    }
    let options = SimulationOptions {
        solver: *solver,
        initial: None,
        events: Events {
            frames: false,
            failure: false,
        },
    };
    let t_end = start_time + duration;
    let mut last = x0;
    let (_, stats) = integrate_own(
        &sys,
        &options,
        x0,
        start_time,
        t_end,
        &mut |upto, interp| {
            if upto >= t_end {
                last = interp(t_end);
            }
        },
    )?;
    // The scaled states back in SI units: x = S s with S = diag(1, 1, V), so ∂x/∂x0 = S ∂s/∂s0 S⁻¹.
    let scale = [1.0, 1.0, VOLTAGE_UNIT];
    let mut jacobian = [[0.0; 3]; 3];
    for (r, row) in jacobian.iter_mut().enumerate() {
        for (c, entry) in row.iter_mut().enumerate() {
            *entry = last[3 * (c + 1) + r] * scale[r] / scale[c];
        }
    }
    Ok(CircuitFlowMap {
        state: [field.origin + last[0], last[1], last[2] * VOLTAGE_UNIT],
        jacobian,
        stats,
    })
}
