//! The crate's integration tests, one module a subject, built as one test binary: each file
//! was a binary of its own, and every one of them linked the whole dependency tree again (the
//! largest part of CI's test stage; docs/architecture.md, CI).

mod accuracy;
mod analysis;
mod characterise;
mod circuit;
mod circuit_harmonic;
mod continuation;
mod extremes;
mod failure;
mod large_drives;
mod membrane_steady;
mod options;
mod reference_models;
mod steady_accuracy;
mod traced;
mod viscous;
mod viscous_harmonic;
