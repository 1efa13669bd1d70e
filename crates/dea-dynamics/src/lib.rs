//! # dea-dynamics
//!
//! The push-pull actuator's force balance and equation of motion (Sun, Zhao & Zhang, Polymers
//! 2023, 15, 1037):
//!
//! - [`actuator`]: the force of the two films on the block (Eqs. 1, 2, 8 corrected), its
//!   stiffness, its potential, the reference position D0 and the exact static inverse Φ(D).
//!   Static work needs only this module: no mass, no damping, no ODE solver.
//! - [`drive`]: voltage drives Φ(t) (constant, sine with bias, linear sweep, any function) and
//!   damping laws (constant, ζ(f) polynomial such as Eq. 12).
//! - [`model`]: the [`Model`], an actuator with its block mass and damping law.
//! - [`options`]: the ODE method the user chooses (Tsit45, DOP853, BDF, ESDIRK34, TR-BDF2),
//!   its tolerances, and which events stop a run.
//! - [`ode`]: the equation of motion (Eq. 7, Eq. 11): [`simulate`] and the flow map with its
//!   Jacobian for shooting ([`flow_map`]), by the integrators of dea-ode (DOP853, BDF and
//!   the switch) or by diffsol's (Tsit45, ESDIRK34, TR-BDF2); the right-hand sides live in a private `system` module.
//! - [`trajectory`]: sample times, the sampled trajectory and the run's cost.
//! - [`events`]: failure of the film or a block that reaches a frame, as root functions.
//! - [`fit`]: the least-squares polynomial fit of ζ against f behind Eq. 12.
//! - [`membrane`]: one film as an axisymmetric membrane, the shape the paper's cone
//!   approximates: its equilibrium at a deflection and voltage by shooting with dea-ode's
//!   DOP853, its force, stiffness, energy and meridian.
//! - [`circuit`]: the driving circuit (series and leakage resistance, a current limit), with
//!   the film's voltage as a state ([`simulate_circuit`]) and the run's energy balance.
//! - [`viscous`]: viscoelastic films, the [`ViscousModel`] with Maxwell branches and its ODE
//!   with the branches' internal stretches ([`simulate_viscous`]); elastic models never meet it.
//!
//! **dea-dynamics knows nothing of failure maps, resonance curves or figures**; it depends only
//! on dea-material and dea-geometry below it, on dea-ode (the integrators it implements
//! [`dea_ode::Ode`] for), and on diffsol and faer.
//!
//! ```
//! use dea_dynamics::{simulate, Drive, Method, Model, Sampling, SimulationOptions, SolverOptions};
//! let options = SimulationOptions {
//!     solver: SolverOptions { method: Method::Bdf, rtol: 1e-6, ..SolverOptions::default() },
//!     ..SimulationOptions::default()
//! };
//! let run = simulate(
//!     &Model::paper(),
//!     &Drive::Constant { voltage: 3e3 },
//!     &Sampling::Times(vec![0.0, 0.1, 0.2]),
//!     &options,
//! )?;
//! println!("{} steps, {} force evaluations", run.stats.steps, run.stats.force_evaluations);
//! # Ok::<(), dea_dynamics::DynamicsError>(())
//! ```
//!
//! ## Features
//! - `proptest`: exports the module `strategies`, proptest strategies that draw valid
//!   actuators (and extreme ones); enables the same feature of dea-material and dea-geometry.

pub mod actuator;
pub mod circuit;
pub mod drive;
mod error;
pub mod events;
pub mod films;
pub mod fit;
pub mod membrane;
pub mod model;
pub mod ode;
pub mod options;
#[cfg(feature = "proptest")]
pub mod strategies;
mod system;
pub mod trajectory;
pub mod viscous;

pub use actuator::{Actuator, Capacitance, CriticalVoltages, ForceSplit};
pub use circuit::{
    Circuit, CircuitFlowMap, CircuitTrajectory, CurrentMode, ElectricalFilms, EnergyBalance,
    circuit_flow_map, simulate_circuit, simulate_circuit_from,
};
pub use drive::{Damping, Drive, SineVoltages};
pub use error::DynamicsError;
pub use events::{Event, EventKind};
pub use films::Films;
pub use fit::{PolynomialFit, fit_polynomial};
pub use model::{Model, Oscillator};
pub use ode::{FlowMap, flow_map, flow_map_films, simulate, simulate_films};
pub use options::{Events, Method, SimulationOptions, SolverOptions};
pub use trajectory::{RunStats, Sampling, Trajectory};
pub use viscous::{
    ViscousActuator, ViscousFlowMap, ViscousModel, ViscousTrajectory, simulate_viscous,
    viscous_flow_map,
};

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
