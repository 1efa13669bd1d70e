//! # dea-analysis
//!
//! The questions of Sun, Zhao & Zhang (Polymers 2023, 15, 1037) as function calls, each using
//! only the parts of the model it needs:
//!
//! - [`statics`]: equilibria and the exact static curve (Fig. 3b, Fig. 4); no mass, no ODE.
//! - [`failure`]: the first of loss of tension, breakdown and pull-in on the static path
//!   (Fig. 5); no mass, no ODE.
//! - [`maps`]: grids of designs analysed in parallel (Fig. 4, Fig. 5), as a [`maps::Grid`].
//! - [`forcing`]: the sine drive as a validated type, with or without its frequency.
//! - [`linear`]: the small-signal model: natural frequency at a DC bias (Fig. 7d) and the
//!   linearised steady response; no ODE.
//! - [`floquet`]: Floquet multipliers and stability of a periodic orbit.
//! - [`shooting`]: periodic steady states by shooting with their multipliers (Fig. 6, 7b).
//! - [`harmonic`]: periodic steady states by harmonic balance (AFT, FFT, Newton with a dense
//!   LU) in a reusable workspace, with an error estimate; the fast steady-state method.
//! - [`response`]: frequency responses by continuation with the resonance refined between grid
//!   points (Fig. 7b, Fig. 8). No long transient: each orbit is solved for directly.
//! - [`identify`]: the damping coefficient from a measured amplitude (Eq. 12).
//! - [`poincare`]: the phase portrait of a transient from rest and its stroboscopic Poincaré
//!   section (Fig. 6b–c).
//! - [`spectrum`]: the swept-sine response, its time of peak and its FFT (Fig. 7c–d).
//! - [`settle`]: the steady amplitude of a transient integrated period by period, the
//!   brute-force reference.
//! - [`extremes`]: the extremes of a sampled trajectory between samples.
//! - [`accuracy`]: transients to a target error in D, measured by a tighter run.
//!
//! **dea-analysis depends on dea-dynamics and the crates below it, never on a program.**
//!
//! ```
//! use dea_analysis::forcing::{Sine, SineForcing};
//! use dea_analysis::harmonic::{harmonic_balance, HarmonicOptions};
//! use dea_analysis::linear::natural_frequency;
//! use dea_dynamics::Model;
//! let m = Model::paper();
//! let fr = natural_frequency(&m.oscillator(), 0.0)?.frequency;
//! // Without bias the response is at twice the drive frequency: the peak is near fr / 2.
//! let near = harmonic_balance(&m, &SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 0.5 * fr })?, None, &HarmonicOptions::default())?;
//! let far = harmonic_balance(&m, &SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 0.2 * fr })?, None, &HarmonicOptions::default())?;
//! assert!(near.amplitude > 3.0 * far.amplitude);
//! # Ok::<(), dea_analysis::AnalysisError>(())
//! ```
//!
//! ## Features
//! None.

pub mod accuracy;
pub mod bifurcation;
pub mod characterise;
pub mod circuit;
pub mod continuation;
pub mod envelope;
mod error;
pub mod extremes;
pub mod failure;
pub mod films;
pub mod floquet;
pub mod forcing;
pub mod harmonic;
pub mod hill;
pub mod identify;
pub mod linear;
pub mod maps;
pub mod margins;
pub mod periodic;
pub mod poincare;
pub mod reasons;
pub mod response;
pub mod settle;
pub mod shooting;
pub mod spectrum;
pub mod statics;
mod stopping;
pub mod traced;
pub mod viscous;

pub use error::AnalysisError;

/// The README's Rust examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeExamples;

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
