//! The options of a run: the ODE method and its tolerances, and which events stop it.

use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::DynamicsError;

/// The ODE methods this crate offers: dea-ode's (DOP853, BDF and the switch between them) and
/// diffsol's (Tsit45, ESDIRK34, TR-BDF2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Tsitouras 5(4), explicit (diffsol's); cheaper than DOP853 at loose tolerances.
    Tsit45,
    /// Dormand–Prince 8(5,3) with its seventh-order dense output, explicit, written in this
    /// crate (diffsol's explicit solver takes at most 8 stages). The default: the actuator's
    /// ODE is not stiff at the paper's damping, an explicit method needs no Jacobian or linear
    /// solve, and at the default rtol 1e-8 this pair takes a sixth of Tsit45's steps and a
    /// third of its force evaluations (docs/performance.md has the measured trade).
    #[default]
    Dop853,
    /// Variable-order NDF/BDF of orders 1 to 6, implicit (dea-ode's, [`dea_ode::bdf`]), for
    /// stiff cases (large ζ/M, fast viscous branches). It replaced diffsol's BDF: on the
    /// standard stiff problems it takes 13–42 % fewer steps, and on T1 it is 2–3× faster
    /// (docs/performance.md, "One BDF").
    Bdf,
    /// DOP853 and this crate's own variable-order BDF by turns, each stretch of the run by
    /// whichever has lately cost less (measured on the run), BDF tried only where the run is
    /// stiff: for runs that are stiff in parts, such as a sweep under a damping law that
    /// overdamps the film at some frequencies (Eq. 12 at both ends of Fig. 7c).
    Auto,
    /// ESDIRK3(4), implicit, L-stable.
    Esdirk34,
    /// TR-BDF2, implicit, L-stable, second order.
    #[serde(rename = "tr-bdf2")]
    TrBdf2,
}

impl Method {
    /// Every method, in a fixed order.
    pub const ALL: [Method; 6] = [
        Method::Tsit45,
        Method::Dop853,
        Method::Bdf,
        Method::Auto,
        Method::Esdirk34,
        Method::TrBdf2,
    ];

    /// The name used in scene files and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Method::Tsit45 => "tsit45",
            Method::Dop853 => "dop853",
            Method::Bdf => "bdf",
            Method::Auto => "auto",
            Method::Esdirk34 => "esdirk34",
            Method::TrBdf2 => "tr-bdf2",
        }
    }
}

/// Solver settings: method, tolerances, step cap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverOptions {
    /// The method.
    pub method: Method,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance, in the state's units (m and m/s).
    pub atol: f64,
    /// The largest number of steps one run may take before it stops with an error.
    pub max_steps: usize,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-8,
            atol: 1e-12,
            max_steps: 20_000_000,
        }
    }
}

impl SolverOptions {
    /// The default options with another method.
    #[must_use]
    pub fn with_method(method: Method) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }

    /// Checks the options: rtol in (0, 1), atol finite and positive, at least one step.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        check::fraction("rtol", self.rtol)?;
        check::positive("atol", self.atol)?;
        check::at_least_one("max_steps", self.max_steps)?;
        Ok(())
    }
}

/// Which events stop a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Events {
    /// Stop when the block reaches a frame (D = 0 or D = L0).
    pub frames: bool,
    /// Stop when the active film reaches loss of tension or breakdown.
    pub failure: bool,
}

impl Default for Events {
    fn default() -> Self {
        Self {
            frames: true,
            failure: true,
        }
    }
}

/// How a run is set up, besides the model and the drive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationOptions {
    /// Solver settings.
    pub solver: SolverOptions,
    /// The initial state (D in m, Ḋ in m/s) at t = 0; by default the reference position at
    /// rest.
    pub initial: Option<[f64; 2]>,
    /// Which events stop the run.
    pub events: Events,
}
