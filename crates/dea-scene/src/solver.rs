//! The `[solver]` table of a scene: the library's `SolverOptions` field by field, or a
//! `tolerance` in place of rtol and atol.

use dea_dynamics::SolverOptions;
use serde::{Deserialize, Serialize};

use crate::{Scene, SceneError};

/// The `[solver]` table: the ODE method and step cap, and either the tolerances rtol and atol
/// of [`SolverOptions`] or a `tolerance`, the error wanted, relative: for steady states of
/// their amplitude and mean (the library's `SteadyMethod::Tolerance`), for transients of L0 in
/// D. Each omitted field is at its default.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverTable {
    /// The ODE method.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<dea_dynamics::Method>,
    /// Relative tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Absolute tolerance, in m and m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// The largest number of steps of one run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<usize>,
    /// The error wanted, relative, instead of rtol and atol.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// A membrane scene's force surrogate in dynamics: its error wanted, relative to the
    /// largest pull on its domain (1e-12 to 1e-2; by default 1e-8, where it reaches the direct
    /// solves' own accuracy).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surrogate_tolerance: Option<f64>,
}

/// The membrane surrogate's tolerance where a scene does not give one.
pub(crate) const SURROGATE_TOLERANCE: f64 = 1e-8;

impl SolverTable {
    /// The solver options: the table's fields over the defaults.
    #[must_use]
    pub fn options(&self) -> SolverOptions {
        let d = SolverOptions::default();
        SolverOptions {
            method: self.method.unwrap_or(d.method),
            rtol: self.rtol.unwrap_or(d.rtol),
            atol: self.atol.unwrap_or(d.atol),
            max_steps: self.max_steps.unwrap_or(d.max_steps),
        }
    }
}

impl Scene {
    /// `solver.surrogate_tolerance`, or 1e-8 where not given: from 1e-12 to 1e-2.
    pub fn surrogate_tolerance(&self) -> Result<f64, SceneError> {
        let t = self
            .solver
            .and_then(|s| s.surrogate_tolerance)
            .unwrap_or(SURROGATE_TOLERANCE);
        if (1e-12..=1e-2).contains(&t) {
            Ok(t)
        } else {
            Err(SceneError::invalid(
                "solver.surrogate_tolerance",
                t,
                "a relative error from 1e-12 to 1e-2",
            ))
        }
    }

    /// `solver.tolerance`, if given: finite, positive, below 1, and not beside rtol or atol.
    pub fn tolerance(&self) -> Result<Option<f64>, SceneError> {
        let table = self.solver.unwrap_or_default();
        let Some(t) = table.tolerance else {
            return Ok(None);
        };
        if let Some((key, _)) = [("solver.rtol", table.rtol), ("solver.atol", table.atol)]
            .into_iter()
            .find(|(_, v)| v.is_some())
        {
            return Err(SceneError::invalid(
                key,
                "given",
                "absent beside solver.tolerance, which sets the tolerances itself",
            ));
        }
        if !(t.is_finite() && t > 0.0 && t < 1.0) {
            return Err(SceneError::invalid(
                "solver.tolerance",
                t,
                "a relative error, finite, positive and below 1",
            ));
        }
        Ok(Some(t))
    }
}
