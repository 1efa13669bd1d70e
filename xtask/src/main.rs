//! Project automation, run as `cargo xtask <command>` (an alias in .cargo/config.toml).
//!
//! - `reproduce-figures`: recomputes the paper's model figures and writes their SVG charts,
//!   CSV data and the report docs/figures.md.
//! - `reproduce-figures --check`: recomputes everything and compares it with the committed
//!   CSV data, failing where a number differs by more than the stated tolerance.
//! - `work-precision` (run it on the release build: `cargo run --release -p xtask --
//!   work-precision`): measures the speed–accuracy trade and writes docs/performance.md.

mod figures;
mod perf;
mod plot;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use figures::{Cell, Figure, Table};

/// Relative tolerance of `--check`, against the larger of the two numbers; plus an absolute
/// floor of this fraction of the column's largest magnitude, for values that cross zero.
const CHECK_RELATIVE: f64 = 1e-6;

fn root() -> PathBuf {
    // xtask lives one level below the repository root.
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

fn main() -> ExitCode {
    if let Err(e) = dea_cli::files::remove_temporaries_on_signal() {
        eprintln!("xtask: cannot install the signal handler: {e}");
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match words.as_slice() {
        ["reproduce-figures"] => reproduce(false),
        ["reproduce-figures", "--check"] => reproduce(true),
        ["work-precision"] => perf::work_precision(&root()),
        _ => {
            eprintln!("usage: cargo xtask reproduce-figures [--check] | work-precision");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

fn reproduce(check: bool) -> Result<(), String> {
    let start = Instant::now();
    let mut all = Vec::new();
    let mut timings = Vec::new();
    for (name, compute) in figures::groups() {
        eprint!("{name} ... ");
        let t = Instant::now();
        let figs = compute().map_err(|e| format!("{name}: {e}"))?;
        let secs = t.elapsed().as_secs_f64();
        eprintln!("done in {secs:.2} s");
        timings.push((name, figs.len(), secs));
        all.extend(figs);
    }
    let compute_secs = start.elapsed().as_secs_f64();
    let dir = root().join("docs").join("figures");
    if check {
        let mut problems = Vec::new();
        for f in &all {
            for t in &f.tables {
                problems.extend(compare(t, &dir.join(format!("{}.csv", t.name))));
            }
        }
        print_summary(&timings, compute_secs);
        if problems.is_empty() {
            eprintln!(
                "check: every table matches the committed data (relative tolerance {CHECK_RELATIVE:e})"
            );
            return Ok(());
        }
        for p in &problems {
            eprintln!("check: {p}");
        }
        return Err(format!(
            "{} differences from the committed figure data",
            problems.len()
        ));
    }
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for f in &all {
        write(&dir.join(format!("fig{}.svg", f.id)), f.svg.as_bytes())?;
        for t in &f.tables {
            write(&dir.join(format!("{}.csv", t.name)), t.csv().as_bytes())?;
        }
    }
    let total = start.elapsed().as_secs_f64();
    write(
        &root().join("docs").join("figures.md"),
        report(&all, &timings, compute_secs, total).as_bytes(),
    )?;
    print_summary(&timings, total);
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
    dea_cli::write_atomically(path, bytes)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn print_summary(timings: &[(&str, usize, f64)], total: f64) {
    eprintln!("\n{:<10} {:>8} {:>10}", "group", "figures", "time (s)");
    for (name, count, secs) in timings {
        eprintln!("{name:<10} {count:>8} {secs:>10.2}");
    }
    eprintln!(
        "{:<10} {:>8} {total:>10.2}",
        "total",
        timings.iter().map(|t| t.1).sum::<usize>()
    );
}

/// Changes to the committed figure data that a commit made on purpose, newest first.
const CHANGES: &str = "\n## Changes to the figure data\n\n\
- 2026-12-13: the reference position D0 is found by the workspace's one bracketed Newton \
(`dea_numerics::roots::newton_bracketed`) instead of a variant of its own, whose stopping test \
differed. D0 moves by at most 3e-16 m, within its tolerance of 1e-14 L0; 32 cells of \
fig4a, fig4b and the two Fig. 5 tables change in their last digits (at most 3.4e-12 \
relative, 2.5e-16 m). The paper's design and every other table are unchanged.\n";

fn report(all: &[Figure], timings: &[(&str, usize, f64)], compute: f64, total: f64) -> String {
    let mut s = String::from(
        "# The paper's figures, reproduced\n\n\
         Generated by `cargo xtask reproduce-figures` from `scenes/paper.toml`; do not edit by hand.\n\
         Each figure's data is in `docs/figures/*.csv` (units in the column names), and\n\
         `cargo xtask reproduce-figures --check` (run by CI) recomputes it and compares.\n\
         Where the model and the paper disagree, the model's number is reported and the\n\
         difference explained; see also [errata.md](errata.md).\n\n",
    );
    s.push_str(&format!(
        "The whole reproduction took {total:.2} s on this machine ({compute:.2} s of computation, the rest writing files), \
         with the dev profile of the workspace (dependencies and the workspace's numerical crates optimised).\n\n\
         | group | figures | time (s) |\n|---|---|---|\n"
    ));
    for (name, count, secs) in timings {
        s.push_str(&format!("| {name} | {count} | {secs:.2} |\n"));
    }
    s.push_str(CHANGES);
    for f in all {
        s.push_str(&format!(
            "\n## {}\n\n![Fig. {}](figures/fig{}.svg)\n\n",
            f.title, f.id, f.id
        ));
        if !f.paper.is_empty() {
            s.push_str(&format!("- **Paper:** {}\n", f.paper));
        }
        if !f.model.is_empty() {
            s.push_str(&format!("- **Model:** {}\n", f.model));
        }
        let names: Vec<String> = f
            .tables
            .iter()
            .map(|t| format!("[{0}.csv](figures/{0}.csv)", t.name))
            .collect();
        if !names.is_empty() {
            s.push_str(&format!("- **Data:** {}\n", names.join(", ")));
        }
    }
    s
}

/// Compares a recomputed table with its committed CSV file.
fn compare(table: &Table, path: &Path) -> Vec<String> {
    let name = path.display();
    let Ok(text) = std::fs::read_to_string(path) else {
        return vec![format!(
            "{name}: missing (run cargo xtask reproduce-figures)"
        )];
    };
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    if header != table.header.join(",") {
        return vec![format!(
            "{name}: header {header:?} differs from {:?}",
            table.header.join(",")
        )];
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    if rows.len() != table.rows.len() {
        return vec![format!(
            "{name}: {} rows committed, {} computed",
            rows.len(),
            table.rows.len()
        )];
    }
    let cols = table.header.len();
    let scale: Vec<f64> = (0..cols)
        .map(|c| {
            table.rows.iter().fold(0.0_f64, |m, r| match &r[c] {
                Cell::Num(x) => m.max(x.abs()),
                Cell::Text(_) => m,
            })
        })
        .collect();
    let mut problems = Vec::new();
    for (i, (committed, computed)) in rows.iter().zip(&table.rows).enumerate() {
        if committed.len() != cols {
            problems.push(format!(
                "{name}: row {} has {} cells",
                i + 2,
                committed.len()
            ));
            continue;
        }
        for (c, (a, b)) in committed.iter().zip(computed).enumerate() {
            let ok = match b {
                Cell::Text(t) => a == t,
                Cell::Num(x) => a.parse::<f64>().is_ok_and(|y| {
                    (x - y).abs() <= CHECK_RELATIVE * (x.abs().max(y.abs()) + scale[c])
                        || (x.is_nan() && y.is_nan())
                }),
            };
            if !ok {
                problems.push(format!(
                    "{name}: row {}, column {}: committed {a}, computed {b:?}",
                    i + 2,
                    table.header[c]
                ));
            }
        }
    }
    problems.truncate(20);
    problems
}
