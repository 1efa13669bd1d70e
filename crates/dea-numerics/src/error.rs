//! The parameter-error payload.

use serde::Serialize;
use thiserror::Error;

/// A parameter that breaks a requirement: what every layer reports for bad input.
///
/// `name` is the parameter's name as its owner spells it (`shear_modulus`, `rtol`,
/// `harmonics`); an upper layer that knows more (a scene file's key path) may prefix it.
/// `value` is the number given; for a count or a list's length it is that count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Error)]
#[error("invalid parameter {name} = {value}: must be {requirement}")]
pub struct ParameterError {
    /// The parameter's name.
    pub name: &'static str,
    /// The value given (a count for a count or a list's length).
    pub value: f64,
    /// The requirement it breaks, in words ("finite and greater than zero").
    pub requirement: &'static str,
}

impl ParameterError {
    /// An error for `name` = `value` that breaks `requirement`.
    #[must_use]
    pub fn new(name: &'static str, value: f64, requirement: &'static str) -> Self {
        Self {
            name,
            value,
            requirement,
        }
    }

    /// An error for a count (of harmonics, samples, steps, list entries), reported as a number.
    #[must_use]
    pub fn count(name: &'static str, count: usize, requirement: &'static str) -> Self {
        #[allow(clippy::cast_precision_loss)]
        Self::new(name, count as f64, requirement)
    }
}
