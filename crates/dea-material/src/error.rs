//! The error type of this crate.

use dea_numerics::ParameterError;
use thiserror::Error;

/// What can go wrong in a material evaluation or when building a material.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MaterialError {
    /// A material parameter is not finite or lies outside its valid range.
    /// Its name is as in the scene files' `[material]` table (`shear_modulus`, ...).
    #[error(transparent)]
    InvalidParameter(#[from] ParameterError),
    /// A stretch or field handed to a material law is not finite or not positive.
    #[error("invalid {name} = {value}: must be finite and positive")]
    InvalidState {
        /// Which state variable (`stretch_1`, `stretch_2`, `thickness`, ...).
        name: &'static str,
        /// The value that was given.
        value: f64,
    },
    /// The stretches reach or pass the Gent limit: the invariant I = λ1² + λ2² + λ1⁻²λ2⁻² − 3
    /// is at or above J_lim, where the Gent energy is undefined (the chains are fully extended).
    #[error("Gent lock-up: invariant I = {invariant} reaches the limit J_lim = {limit}")]
    LockUp {
        /// The first invariant minus three, I.
        invariant: f64,
        /// The limiting-stretch constant J_lim.
        limit: f64,
    },
}
