//! The crate's integration tests, one module a subject, built as one test binary: each file
//! was a binary of its own, and every one of them linked the whole dependency tree again (the
//! largest part of CI's test stage; docs/architecture.md, CI).

mod branch;
mod circuit;
mod cli;
mod common;
mod files;
mod fit;
mod optimise;
mod run;
mod tolerance;
mod viscous;
