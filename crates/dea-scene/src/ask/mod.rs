//! The front door: the questions a scene answers, with typed arguments, each giving the JSON
//! document and the CSV table that the `dea` subcommand of the same name prints. The command
//! line (dea-cli) parses its flags and calls these; the Python package calls them directly.
//! Errors are [`AskError`], which names an argument by its name (`tolerance`), not by a flag.
//!
//! - [`questions`]: the elastic film's point questions (equilibrium, static curve, failure,
//!   natural frequency, response, envelope, bifurcation, sweep, transient);
//! - [`viscous`]: a viscoelastic film's creep, modes and response;
//! - [`characterise`]: the standard characterisation (static figures, and a cycle's);
//! - [`design`]: calibration (`fit`) and optimisation (`optimise`);
//! - [`branch`]: a branch traced by continuation;
//! - [`run`]: every study of a scene, written as one directory;
//! - [`output`]: the answer ([`Output`]: JSON and a deferred CSV) and its helpers.

pub mod branch;
pub mod characterise;
mod circuit;
pub mod design;
mod error;
pub mod output;
pub mod questions;
pub mod run;
pub mod viscous;

pub use error::AskError;
pub use output::{Csv, Output};

use dea_analysis::harmonic::Harmonics;
use dea_analysis::response::{STEADY_TOLERANCE_FLOOR, SteadyMethod};

/// A steady-state method chosen by name, before its harmonics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteadyChoice {
    /// Harmonic balance.
    HarmonicBalance,
    /// Shooting.
    Shooting,
}

/// The steady-state method of a response: `tolerance` (refused beside `method` or
/// `harmonics`), else the method and harmonics given, else the scene's `solver.tolerance`
/// (`scene_tolerance`), else harmonic balance with 8 harmonics.
pub fn steady_method(
    method: Option<SteadyChoice>,
    harmonics: Option<usize>,
    tolerance: Option<f64>,
    scene_tolerance: Option<f64>,
) -> Result<SteadyMethod, AskError> {
    if let Some(t) = tolerance
        && !(t.is_finite() && (STEADY_TOLERANCE_FLOOR..1.0).contains(&t))
    {
        return Err(AskError::invalid(
            "tolerance",
            t,
            format!(
                "must be a relative error of at least {STEADY_TOLERANCE_FLOOR:e} (the floor that \
                 double precision delivers for an amplitude and mean) and below 1"
            ),
        ));
    }
    let chosen = method.is_some() || harmonics.is_some();
    match tolerance.or(scene_tolerance.filter(|_| !chosen)) {
        Some(_) if chosen => Err(AskError::Conflict {
            name: "tolerance",
            others: &["method", "harmonics"],
        }),
        Some(t) => Ok(SteadyMethod::Tolerance(t)),
        None => {
            let h = harmonics.unwrap_or(Harmonics::DEFAULT.get());
            let harmonics = Harmonics::new(h).map_err(|p| {
                AskError::invalid("harmonics", h, format!("must be {}", p.requirement))
            })?;
            Ok(match method.unwrap_or(SteadyChoice::HarmonicBalance) {
                SteadyChoice::HarmonicBalance => SteadyMethod::HarmonicBalance(harmonics),
                SteadyChoice::Shooting => SteadyMethod::Shooting,
            })
        }
    }
}

/// `value` of the argument `name`, where it must be finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, AskError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AskError::invalid(name, value, "must be finite"))
    }
}

/// Makes faer's dense factorisations and eigenvalue problems run on the calling thread, for
/// the whole process. Every dense matrix here is small (a harmonic-balance Jacobian of at most
/// a few hundred rows, a monodromy matrix of at most 26), where handing work to rayon's pool
/// costs more than it saves: measured on 49 frequencies of the VHB 4910 viscous response,
/// 0.23 s with faer's default (rayon, enabled through diffsol) against 0.13 s sequential
/// (docs/performance.md). The sweeps' own parallelism (rayon over points) is unaffected. The
/// `dea` binary and the Python module call it once at start.
pub fn sequential_dense_algebra() {
    faer::set_global_parallelism(faer::Par::Seq);
}
