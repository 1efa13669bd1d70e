//! The crate's integration tests, one module a subject, built as one test binary: each file
//! was a binary of its own, and every one of them linked the whole dependency tree again (the
//! largest part of CI's test stage; docs/architecture.md, CI).

mod capacitance;
mod circuit;
mod common;
mod fit;
mod force_balance;
mod membrane;
mod motion;
mod switch;
mod viscous;
