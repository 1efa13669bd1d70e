//! `cargo xtask soak [CASES]`: the whole test suite with every property test at CASES cases
//! (10⁴ by default) from a fresh seed, which it prints. CI's runs use a fixed seed
//! (`PROPTEST_RNG_SEED` in `.ci/run`), so that a green run stays green; the soak is where new
//! cases are drawn. A failing case is kept by proptest in the crate's `proptest-regressions/`
//! and replayed first by every later run: commit it with its fix.

use std::path::Path;
use std::process::Command;
use std::time::{SystemTime, UNIX_EPOCH};

/// The cases of each property test when none are given.
pub const DEFAULT_CASES: u32 = 10_000;

pub fn soak(root: &Path, cases: u32) -> Result<(), String> {
    let seed = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_err(|e| e.to_string())?
        .as_nanos()
        % u128::from(u64::MAX);
    eprintln!(
        "soak: PROPTEST_CASES={cases} PROPTEST_RNG_SEED={seed} cargo test --workspace --no-fail-fast \
         (repeat a failure with the same two variables)"
    );
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        // Every test binary, so that one soak finds every failing property (cargo test stops
        // at the first failing binary otherwise).
        .args(["test", "--workspace", "--no-fail-fast"])
        .current_dir(root)
        .env("PROPTEST_CASES", cases.to_string())
        .env("PROPTEST_RNG_SEED", seed.to_string())
        .status()
        .map_err(|e| format!("cannot run cargo test: {e}"))?;
    if status.success() {
        eprintln!("soak: every test passed at {cases} cases (seed {seed})");
        Ok(())
    } else {
        Err(format!(
            "the soak failed (seed {seed}); proptest kept each failing case in proptest-regressions/"
        ))
    }
}
