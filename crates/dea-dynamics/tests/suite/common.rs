//! What the crate's test files share.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use dea_dynamics::{Method, SimulationOptions, SolverOptions};

/// The default options with the solver's method and tolerances set.
pub fn options(method: Method, rtol: f64, atol: f64) -> SimulationOptions {
    SimulationOptions {
        solver: SolverOptions {
            method,
            rtol,
            atol,
            ..SolverOptions::default()
        },
        ..SimulationOptions::default()
    }
}
