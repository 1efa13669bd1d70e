//! The parameter-error payload.

use serde::Serialize;

/// A parameter that breaks a requirement: what every layer reports for bad input.
///
/// `name` is the parameter's name as its owner spells it (`shear_modulus`, `rtol`,
/// `harmonics`). An upper layer that knows where the owner sits (a scene file's table, an
/// option struct's field) adds that path with [`ParameterError::within`], so that no layer
/// needs to know the key paths of the layers above it: `coefficient` within `damping` is
/// reported as `damping.coefficient`. `value` is the number given; for a count or a list's
/// length it is that count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterError {
    /// The parameter's name, as its owner spells it.
    pub name: &'static str,
    /// The value given (a count for a count or a list's length).
    pub value: f64,
    /// The requirement it breaks, in words ("finite and greater than zero").
    pub requirement: &'static str,
    /// The path of the owner, outermost first, that upper layers added (`damping`,
    /// `stability_solver`); `None` as the owner reports it.
    pub within: Option<String>,
}

impl std::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "invalid parameter {} = {}: must be {}",
            self.key(),
            self.value,
            self.requirement
        )
    }
}

impl std::error::Error for ParameterError {}

impl ParameterError {
    /// An error for `name` = `value` that breaks `requirement`.
    #[must_use]
    pub fn new(name: &'static str, value: f64, requirement: &'static str) -> Self {
        Self {
            name,
            value,
            requirement,
            within: None,
        }
    }

    /// The same error with `prefix` added outside the path it has: `coefficient` within
    /// `damping` is `damping.coefficient`, and that within `study[2]` is
    /// `study[2].damping.coefficient`.
    ///
    /// # Example
    /// ```
    /// use dea_numerics::ParameterError;
    /// let e = ParameterError::new("rtol", 2.0, "in (0, 1)").within("stability_solver");
    /// assert_eq!(e.key(), "stability_solver.rtol");
    /// assert_eq!(e.name, "rtol");
    /// assert_eq!(e.to_string(), "invalid parameter stability_solver.rtol = 2: must be in (0, 1)");
    /// ```
    #[must_use]
    pub fn within(self, prefix: &str) -> Self {
        let within = Some(match self.within {
            None => prefix.to_string(),
            Some(inner) => format!("{prefix}.{inner}"),
        });
        Self { within, ..self }
    }

    /// The parameter's full key: its path and its name (`damping.coefficient`).
    #[must_use]
    pub fn key(&self) -> String {
        match &self.within {
            None => self.name.to_string(),
            Some(path) => format!("{path}.{}", self.name),
        }
    }

    /// An error for a count (of harmonics, samples, steps, list entries), reported as a number.
    #[must_use]
    pub fn count(name: &'static str, count: usize, requirement: &'static str) -> Self {
        #[allow(clippy::cast_precision_loss)]
        Self::new(name, count as f64, requirement)
    }
}
