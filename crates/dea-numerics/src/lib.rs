//! # dea-numerics
//!
//! The numerics core that every crate of the toolkit shares, so that each rule is written once:
//!
//! - [`ParameterError`]: the one payload of an invalid parameter (its name, its value, the
//!   requirement it breaks), which every layer's error enum wraps, and the checks that build it
//!   ([`check::positive`], [`check::finite`], [`check::increasing_positive`], ...).
//! - [`roots`]: scalar searches on a bracket: bisection to a root, Newton's method safeguarded
//!   by its bracket, and golden-section search for a maximum.
//! - [`chebyshev`]: Chebyshev series on an interval and a rectangle, interpolated at the
//!   Lobatto points and evaluated with their derivative (the membrane force's surrogate).
//! - [`turns`]: the sine of an angle in turns, sin(2π p), reduced exactly in turns (a drive's
//!   phase at every force evaluation).
//!
//! **dea-numerics knows nothing of films, cones, time or ODE solvers; it is the bottom of the
//! ladder and depends on no other crate of the workspace.**
//!
//! ```
//! use dea_numerics::{check, roots};
//! use approx::assert_relative_eq;
//! assert!(check::positive("mass", -1.0).is_err());
//! // √2 by Newton's method on x² − 2, inside the bracket [1, 2].
//! let r = roots::newton_bracketed(|x| Ok::<_, ()>((x * x - 2.0, 2.0 * x)), (1.0, 2.0), 1e-15, 100)?;
//! assert_relative_eq!(r, 2f64.sqrt(), max_relative = 1e-14);
//! # Ok::<(), ()>(())
//! ```
//!
//! ## Features
//! None.

pub mod chebyshev;
pub mod check;
mod error;
pub mod roots;
pub mod turns;

pub use error::ParameterError;

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
