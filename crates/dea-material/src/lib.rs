//! # dea-material
//!
//! The constitutive laws of a dielectric elastomer film, as used by Sun, Zhao & Zhang, "Design
//! Analysis and Actuation Performance of a Push-Pull Dielectric Elastomer Actuator", Polymers
//! 2023, 15, 1037 (called "the paper" below):
//!
//! - [`energy`]: the Gent strain energy (Eq. 4) and its neo-Hookean limit behind one trait,
//!   [`StrainEnergy`], with first and second derivatives in closed form;
//! - [`material`]: the Cauchy stresses with the Maxwell term (Eq. 3, A3, A4), the
//!   loss-of-tension voltage (Eq. 9) and the stretch-dependent breakdown law (Eq. 10), and the
//!   presets [`Material::oppo_band_8003`] (the paper's film) and [`Material::vhb_4910`];
//! - [`viscous`]: Maxwell branches (a spring in series with a dashpot) beside the equilibrium
//!   spring, their stresses, evolution law and dissipation, for viscoelastic films.
//!
//! The paper's A3a, A3b and A5a print the last term of the invariant in the Gent denominator
//! wrongly; this crate uses I = λ1² + λ2² + λ1⁻²λ2⁻² − 3 throughout, as in Eq. 4 (see
//! docs/errata.md of the repository).
//!
//! **This crate knows nothing of cones, actuators, time or ODE solvers.** Every quantity is a
//! plain `f64` in SI base units. Invalid parameters, non-physical stretches and stretches at or
//! past the Gent lock-up are [`MaterialError`]s that carry the offending numbers: no function
//! returns NaN or an infinity.
//!
//! ```
//! use dea_material::{Material, StrainEnergy};
//! use approx::assert_relative_eq;
//! let film = Material::oppo_band_8003();
//! // The radial Cauchy stress is λ1 ∂W/∂λ1 without voltage.
//! let [w1, _] = film.elastic().gradient(1.8, 1.5)?;
//! assert_relative_eq!(film.cauchy_stresses(1.8, 1.5, 0.0)?[0], 1.8 * w1);
//! # Ok::<(), dea_material::MaterialError>(())
//! ```
//!
//! ## Features
//! - `proptest`: exports the module `strategies`, proptest strategies that draw
//!   valid materials, for property tests in dependent crates.

pub mod energy;
mod error;
pub mod material;
#[cfg(feature = "proptest")]
pub mod strategies;
pub mod viscous;

pub use energy::{ElasticModel, EnergyDerivatives, Gent, NeoHookean, StrainEnergy, invariant};
pub use error::MaterialError;
pub use material::{BreakdownLaw, Material, VACUUM_PERMITTIVITY};
pub use viscous::{BranchState, MaxwellBranch};

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
