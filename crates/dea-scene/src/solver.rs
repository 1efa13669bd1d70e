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
}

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
