//! The crate's integration tests, one module a subject, built as one test binary: each file
//! was a binary of its own, and every one of them linked the whole dependency tree again (the
//! largest part of CI's test stage; docs/architecture.md, CI).

mod branch;
mod characterisation;
mod circuit_studies;
mod design_studies;
mod engine;
mod fit;
mod fit_viscous;
mod optimise;
mod pareto;
mod shape_comparison;
mod viscous_studies;
