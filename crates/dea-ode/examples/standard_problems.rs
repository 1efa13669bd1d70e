//! The crate's integrators on the standard problems of its tests (Van der Pol at μ = 1000,
//! Robertson, HIRES, the Brusselator and the Arenstorf orbit), each at one tolerance, with
//! the cost of each run and its error against the published reference: the table of
//! docs/performance.md beside scipy's (`bench/peer/standard.py`).
//!
//! `cargo run --release -p dea-ode --example standard_problems [RTOL]` (default 1e-8).

#[path = "../tests/problems/mod.rs"]
mod problems;

use std::cell::Cell;

use dea_ode::{End, Ode, Settings, StepError, bdf, rk8, switch};
use problems::{Problem, relative_error};

/// A system with its derivative and Jacobian evaluations counted.
struct Counted<'s, S> {
    system: &'s S,
    evaluations: Cell<usize>,
    jacobians: Cell<usize>,
}

impl<const N: usize, S: Ode<N>> Ode<N> for Counted<'_, S> {
    fn derivative(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]) {
        self.evaluations.set(self.evaluations.get() + 1);
        self.system.derivative(t, x, dx);
    }
    fn roots(&self, t: f64, x: &[f64; N], g: &mut [f64]) {
        self.system.roots(t, x, g);
    }
    fn failed(&self) -> bool {
        self.system.failed()
    }
    fn jacobian(&self, t: f64, x: &[f64; N], j: &mut [[f64; N]]) -> bool {
        self.jacobians.set(self.jacobians.get() + 1);
        self.system.jacobian(t, x, j)
    }
}

fn run<const N: usize, S: Ode<N>>(
    problem: &Problem<N, S>,
    rtol: f64,
    atol: f64,
    floor: f64,
) -> Result<(), StepError> {
    let settings = Settings {
        rtol,
        atol,
        max_steps: 10_000_000,
        ..Settings::default()
    };
    for name in ["dop853", "bdf", "switch"] {
        let counted = Counted {
            system: &problem.system,
            evaluations: Cell::new(0),
            jacobians: Cell::new(0),
        };
        let mut end = problem.start;
        let mut sampler = |t: f64, at: &mut dyn FnMut(f64) -> [f64; N]| end = at(t);
        let (s, y0, t1) = (&counted, problem.start, problem.t_end);
        let result = match name {
            "dop853" => rk8::integrate(s, &settings, y0, 0.0, t1, &mut sampler),
            "bdf" => bdf::integrate(s, &settings, y0, 0.0, t1, &mut sampler),
            _ => switch::integrate(s, &settings, y0, 0.0, t1, &mut sampler),
        };
        match result {
            Ok((End::Failed { .. }, _)) => println!(
                "| {} | {name} | failed: no Jacobian, or a derivative failed | | | | | |",
                problem.name
            ),
            Ok((_, c)) => println!(
                "| {} | {name} | {} | {} | {} | {} | {} | {:.1e} |",
                problem.name,
                c.accepted,
                c.rejected,
                counted.evaluations.get(),
                counted.jacobians.get(),
                c.factorisations,
                relative_error(&end, &problem.reference, floor),
            ),
            Err(e) => println!("| {} | {name} | {e} | | | | | |", problem.name),
        }
    }
    Ok(())
}

fn main() -> Result<(), StepError> {
    let rtol: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1e-8);
    println!("rtol {rtol:e}; atol as in the tests; error relative to max(|reference|, floor)");
    println!("| problem | method | steps | rejected | f evaluations | Jacobians | LU | error |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|");
    run(&problems::van_der_pol(), rtol, rtol, 1.0)?;
    run(&problems::robertson_40(), rtol, rtol * 1e-6, 0.0)?;
    run(&problems::robertson_1e11(), rtol, rtol * 1e-10, 0.0)?;
    run(&problems::hires(), rtol, rtol * 1e-4, 0.0)?;
    run(&problems::brusselator(), rtol, rtol, 0.0)?;
    run(&problems::arenstorf(), rtol, rtol, 1.0)?;
    Ok(())
}
