//! # dea-scene
//!
//! Scene files for push-pull dielectric elastomer actuators: a design, its film, what its
//! dynamics need, and any number of studies, as TOML data ([`scene`], [`study`]); the engine
//! that runs every study through the library's own calls ([`engine`]); and what a run writes:
//! CSV tables ([`tables`]) and key numbers ([`summary`]), SVG charts ([`charts`]), a Markdown report
//! ([`report`]), and files written whole or not at all ([`files`]).
//!
//! ```
//! use dea_scene::{Scene, engine};
//! let scene = Scene::from_toml(r#"
//! [actuator]
//! block_radius = 0.015
//! frame_radius = 0.035
//! support_length = 0.028
//! thickness = 0.224e-3
//! active_prestretch = 1.5
//! passive_prestretch = 1.5
//! [material]
//! preset = "oppo-band-8003"
//! [[study]]
//! name = "modes"
//! kind = "failure-map"
//! x = { key = "actuator.frame_radius", values = "0.02:0.04:3" }
//! y = { key = "actuator.support_length", values = [0.02, 0.028] }
//! "#)?;
//! let results = engine::run_scene(&scene, None)?;
//! let table = &results[0].tables()[0];
//! assert_eq!(table.header.join(","), "actuator.frame_radius,actuator.support_length,mode,voltage,displacement");
//! assert_eq!(table.rows.len(), 6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Features
//! None.

mod answer;
pub mod ask;
pub mod charts;
pub mod data;
pub mod engine;
mod error;
pub mod files;
pub mod fit;
mod keys;
pub mod optimise;
pub mod pareto;
pub mod plot;
pub mod report;
pub mod scene;
mod solver;
pub mod study;
pub mod summary;
pub mod tables;
pub mod values;
pub mod viscous;

pub use engine::{Outcome, RunError, StudyResult};
pub use error::SceneError;
pub use keys::NUMERIC_KEYS;
pub use scene::{Scene, SolverTable};
pub use study::{Study, StudyKind};

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
