//! What the binary's test files share.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::{Command, Output};

/// The paper's scene, as shipped.
#[allow(dead_code)]
pub const PAPER: &str = include_str!("../../../../scenes/paper.toml");

/// Runs the `dea` binary with `args`.
pub fn dea(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dea"))
        .args(args)
        .output()
        .expect("run dea")
}
