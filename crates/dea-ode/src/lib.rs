//! # dea-ode
//!
//! Integrators for small systems of ordinary differential equations x′ = f(t, x) whose size N
//! is known at compile time: states are `[f64; N]` arrays, so a step allocates nothing, and
//! only N × N matrices (Jacobians, iteration matrices) live on the heap.
//!
//! - [`rk8`]: Dormand and Prince's explicit pair of order 8(5,3) (DOP853), with its dense
//!   output of order 7 built only in the steps where it is asked for, and the step held inside
//!   the method's stability region by the Jacobian's spectral radius ([`rk8::stability`]).
//! - [`bdf`]: a variable-order, variable-step NDF/BDF of orders 1 to 6 with a modified Newton
//!   iteration on the system's Jacobian.
//! - [`switch`]: the two by turns, each stretch of a run by whichever has lately cost fewer
//!   derivative evaluations per unit of time.
//! - [`stepper`]: what they share: the [`Ode`] trait, [`Settings`], how a run [`End`]s, its
//!   [`Counts`], the [`Sampler`] protocol, and root functions located on a step's interpolant
//!   (events).
//!
//! The crate was written for the dielectric elastomer actuators of the `dea-*` toolkit (two
//! states for an elastic film, up to 26 with viscous branches, ten times that with the
//! variational equations of a flow map), but it knows nothing of them: it depends on faer (for
//! eigenvalues that always terminate) and on no crate of the toolkit.
//!
//! ```
//! use dea_ode::{Ode, Settings, End, rk8};
//!
//! /// x″ = −x, as x′ = v, v′ = −x.
//! struct Harmonic;
//! impl Ode<2> for Harmonic {
//!     fn derivative(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
//!         *dx = [x[1], -x[0]];
//!     }
//!     fn roots(&self, _t: f64, _x: &[f64; 2], _g: &mut [f64]) {}
//!     fn failed(&self) -> bool {
//!         false
//!     }
//! }
//!
//! let settings = Settings { rtol: 1e-10, atol: 1e-12, ..Settings::default() };
//! let mut last = [0.0; 2];
//! let (end, counts) = rk8::integrate(&Harmonic, &settings, [1.0, 0.0], 0.0, 10.0, &mut |t, at| {
//!     last = at(t);
//! })?;
//! assert_eq!(end, End::Reached);
//! assert!((last[0] - 10f64.cos()).abs() < 1e-9);
//! println!("{} steps", counts.accepted);
//! # Ok::<(), dea_ode::StepError>(())
//! ```

pub mod bdf;
pub mod rk8;
pub mod stepper;
pub mod switch;

pub use stepper::{Counts, End, MAX_ROOTS, Ode, Sampler, Settings, StepError, UNSEEN, columns};

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
