//! Project automation, run as `cargo xtask <command>` (an alias in .cargo/config.toml).
//!
//! - `reproduce-figures`: runs the studies of `scenes/paper.toml` through the scene engine and
//!   writes the paper's model figures: SVG charts, CSV data, the report docs/figures.md, and
//!   the synthetic amplitudes of the Fig. 7a round trip (`scenes/paper-amplitudes.csv`).
//! - `reproduce-figures --check`: recomputes everything and compares it with the committed
//!   CSV data, failing where a number differs by more than the stated tolerance.
//! - `work-precision` (run it on the release build: `cargo run --release -p xtask --
//!   work-precision`): measures the speed–accuracy trade and writes docs/performance.md.
//! - `bench-peer`: times the scipy peer (`bench/peer/`) and `dea` on the three tasks of the
//!   comparison as whole processes, checks their answers agree, and writes the ratios into
//!   docs/performance.md.
//! - `cost-growth` (on the release build): how each analysis's cost grows with its work, the
//!   fitted exponent and the two-thread speed-up, into docs/performance.md.
//! - `soak [CASES]`: the test suite with every property test at CASES cases (10⁴ by default)
//!   from a fresh seed (CI's seed is fixed); run it before each stop.

mod figures;
mod growth;
mod peer;
mod perf;
mod soak;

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
    if let Err(e) = dea_scene::files::remove_temporaries_on_signal() {
        eprintln!("xtask: cannot install the signal handler: {e}");
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match words.as_slice() {
        ["reproduce-figures"] => reproduce(&root(), false),
        ["reproduce-figures", "--check"] => reproduce(&root(), true),
        ["work-precision"] => perf::work_precision(&root()),
        ["bench-peer"] => peer::bench_peer(&root()),
        ["cost-growth"] => growth::cost_growth(&root()),
        ["soak"] => soak::soak(&root(), soak::DEFAULT_CASES),
        ["soak", n] if n.parse::<u32>().is_ok_and(|n| n > 0) => {
            soak::soak(&root(), n.parse().unwrap_or(soak::DEFAULT_CASES))
        }
        _ => {
            eprintln!(
                "usage: cargo xtask reproduce-figures [--check] | work-precision | bench-peer | \
                 cost-growth | soak [CASES]"
            );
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

/// The main job, writing into (or with `check`, comparing with) the committed files under
/// `out` (the repository's root, or a copy of its files for a test): `docs/figures/`,
/// `docs/figures.md` and `scenes/paper-amplitudes.csv`.
///
/// A figure's files are written only where one of its tables is missing or differs from the
/// committed data by more than `--check`'s tolerance, and the amplitudes likewise; the report,
/// whose numbers have four significant digits, where its text differs. Another CPU (glibc's
/// libm picks FMA or AVX2 variants of exp, log, pow and sin at load time) moves the last
/// digits of the numbers; with this the main job leaves such a checkout as it was
/// (docs/figures.md, "The same numbers on every machine").
fn reproduce(out: &Path, check: bool) -> Result<(), String> {
    let start = Instant::now();
    let scene = figures::paper_scene().map_err(|e| e.to_string())?;
    let mut all = Vec::new();
    let mut timings = Vec::new();
    for (name, compute) in figures::groups() {
        eprint!("{name} ... ");
        let t = Instant::now();
        let figs = compute(&scene).map_err(|e| format!("{name}: {e}"))?;
        let secs = t.elapsed().as_secs_f64();
        eprintln!("done in {secs:.2} s");
        timings.push((name, figs.len(), secs));
        all.extend(figs);
    }
    let amplitudes = figures::synthetic_amplitudes(&scene).map_err(|e| e.to_string())?;
    let amplitudes_path = out.join("scenes").join("paper-amplitudes.csv");
    let dir = out.join("docs").join("figures");
    if check {
        let mut problems = Vec::new();
        for f in &all {
            for t in &f.tables {
                problems.extend(compare(t, &dir.join(format!("{}.csv", t.name))));
            }
        }
        problems.extend(compare_amplitudes(&amplitudes, &amplitudes_path));
        print_summary(&timings, start.elapsed().as_secs_f64());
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
    let mut written = 0;
    for f in &all {
        let svg = dir.join(format!("fig{}.svg", f.id));
        let agrees = |t: &Table| compare(t, &dir.join(format!("{}.csv", t.name))).is_empty();
        if svg.exists() && f.tables.iter().all(agrees) {
            continue;
        }
        write(&svg, f.svg.as_bytes())?;
        for t in &f.tables {
            write(&dir.join(format!("{}.csv", t.name)), t.csv().as_bytes())?;
        }
        written += 1;
    }
    if !compare_amplitudes(&amplitudes, &amplitudes_path).is_empty() {
        write(&amplitudes_path, amplitudes_csv(&amplitudes).as_bytes())?;
    }
    let report_path = out.join("docs").join("figures.md");
    let text = report(&all);
    if std::fs::read(&report_path).ok().as_deref() != Some(text.as_bytes()) {
        write(&report_path, text.as_bytes())?;
    }
    eprintln!(
        "wrote {written} of {} figures (the others agree with the committed data within \
         {CHECK_RELATIVE:e})",
        all.len()
    );
    // The timings go to the terminal only, so that running the main job leaves the checkout
    // as it was.
    print_summary(&timings, start.elapsed().as_secs_f64());
    Ok(())
}

/// The synthetic measurements of the Fig. 7a round trip, as the scene's data file.
fn amplitudes_csv(points: &[[f64; 2]]) -> String {
    let mut s = String::from(
        "# Synthetic steady amplitudes (m) of the paper's actuator at 2 kV under Eq. 12, at five\n\
         # frequencies (Hz): the model's own, for the round trip of Fig. 7a (the paper's measured\n\
         # amplitudes are not published). Written by cargo xtask reproduce-figures.\n\
         frequency,amplitude\n",
    );
    for [f, a] in points {
        s.push_str(&format!("{f},{a:e}\n"));
    }
    s
}

fn compare_amplitudes(points: &[[f64; 2]], path: &Path) -> Vec<String> {
    let name = path.display();
    let text = std::fs::read_to_string(path).unwrap_or_default();
    match dea_scene::data::parse_amplitudes(&text, &name.to_string()) {
        Ok(committed) if committed.len() == points.len() => committed
            .iter()
            .zip(points)
            .filter(|(a, b)| {
                a.iter()
                    .zip(b.iter())
                    .any(|(x, y)| (x - y).abs() > CHECK_RELATIVE * x.abs().max(y.abs()))
            })
            .map(|(a, b)| format!("{name}: committed {a:?}, computed {b:?}"))
            .collect(),
        Ok(c) => vec![format!(
            "{name}: {} rows committed, {} computed",
            c.len(),
            points.len()
        )],
        Err(e) => vec![format!("{name}: {e} (run cargo xtask reproduce-figures)")],
    }
}

/// Replaces the generated section of docs/performance.md that starts with `begin` and ends with
/// the line `end` by `section`, or appends it under `heading` if there is none yet.
fn replace_section(
    root: &Path,
    (begin, end): (&str, &str),
    section: &str,
    heading: &str,
) -> Result<(), String> {
    let path = root.join("docs").join("performance.md");
    let old = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let new = match (old.find(begin), old.find(end)) {
        (Some(a), Some(b)) => format!("{}{section}{}", &old[..a], &old[b + end.len()..]),
        _ => format!("{old}\n## {heading}\n\n{section}"),
    };
    write(&path, new.as_bytes())?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
    dea_scene::files::write_whole(path, bytes)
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
- 2026-12-20: the envelope continues each orbit past the static failure voltage (12.51 kV), \
which capped it before (`static-failure`), and ends where the cycle meets a limit: every one \
of the 61 frequencies now ends at breakdown on the orbit or at the upper frame. Above the 2f \
resonance the limit rises to 14.15 kV at 23.5 Hz (ζ = 0.181 N s/m) and falls to 12.77 kV at \
40 Hz; with Eq. 12 the low frequencies end at 12.66 kV. Only `envelope.csv` and its chart \
change.\n\
- 2026-12-13: new, beyond the paper: the safe operating envelope (`envelope.csv`, \
`figenvelope.svg`). No existing table changes.\n\
- 2026-12-13: the figures are computed by running the studies of `scenes/paper.toml` through \
the scene engine of `dea run`. Their grids are now written as the scene's ranges \
`START:STOP:N`, whose points START + (STOP - START) i/(N - 1) differ from the hand-written \
START + step i by one unit in the last place at some points (B = 27 mm, λa(p) = 1.7, the \
factors 0.86, 0.87, … of the Fig. 8 frequency grids). The inputs move by at most 3.0e-16 \
relative and the outputs with them: fig4a displacements by at most 1.5e-11 relative (a cell \
near zero), fig4b, the Fig. 5 frame–support map and every Fig. 8 table by at most 7.4e-14. \
Every other table, and every number the report quotes, is unchanged.\n\
- 2026-12-13: the reference position D0 is found by the workspace's one bracketed Newton \
(`dea_numerics::roots::newton_bracketed`) instead of a variant of its own, whose stopping test \
differed. D0 moves by at most 3e-16 m, within its tolerance of 1e-14 L0; 32 cells of \
fig4a, fig4b and the two Fig. 5 tables change in their last digits (at most 3.4e-12 \
relative, 2.5e-16 m). The paper's design and every other table are unchanged.\n";

fn report(all: &[Figure]) -> String {
    let mut s = String::from(
        "# The paper's figures, reproduced\n\n\
         Generated by `cargo xtask reproduce-figures` from `scenes/paper.toml`; do not edit by hand.\n\
         Each figure's data is in `docs/figures/*.csv` (units in the column names), and\n\
         `cargo xtask reproduce-figures --check` (run by CI) recomputes it and compares.\n\
         Where the model and the paper disagree, the model's number is reported and the\n\
         difference explained; see also [errata.md](errata.md).\n\n",
    );
    s.push_str(
        "Every number comes from running the studies of `scenes/paper.toml` through the scene\n\
         engine that `dea run` uses; `dea run scenes/paper.toml --out DIR` gives the same numbers\n\
         as SI tables, with charts for any design. The time the reproduction takes is printed on\n\
         the terminal (and measured in [performance.md](performance.md)), not written here.\n",
    );
    s.push_str(
        "\n## The same numbers on every machine\n\n\
         The last digits of these numbers depend on the CPU: glibc's libm picks FMA or AVX2 \
         variants of exp, log, pow and sin when a program loads, and each rounds a few results \
         differently. On an AMD EPYC with AVX-512, the data committed from another machine \
         differed from the recomputed data in 19 of its 20 CSV tables (in none of the SVG \
         charts or the amplitudes), every number within the \
         check's tolerance; with glibc's FMA and AVX2 variants switched off \
         (`GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA`) 5 tables differ again from that \
         machine's own. Making every computation bit for bit the same on every instruction set \
         would mean replacing the libm, so the main job instead writes a figure's files only \
         where one of its tables differs from the committed data by more than `--check`'s \
         tolerance (relative 1e-6, with a floor of 1e-6 of the column's largest magnitude), \
         and this report only where its text (four significant digits) differs. A clone stays \
         clean on any machine, and `--check` means what it did: the recomputed data agree \
         with the committed data to that tolerance. A test runs the main job on the other \
         libm path in a copy of the committed files and checks that it leaves every one \
         as it was (xtask's `the_main_job_on_another_path_leaves_the_committed_files_alone`).\n",
    );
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

#[cfg(test)]
mod tests {
    /// `cargo xtask reproduce-figures --check` as a test of the suite (`cargo test
    /// --workspace`): the same function, from the test build, so that CI needs no second build
    /// of the workspace with xtask's own features (7 min 43 s of a CI run before this test).
    #[test]
    fn the_figures_match_the_committed_data() {
        assert_eq!(super::reproduce(&super::root(), true), Ok(()));
    }

    /// glibc's hardware capabilities that select its libm variants: without them exp, log,
    /// pow, sin and cos take their SSE2 paths, whose last bits differ from the FMA ones.
    const OTHER_PATH: &str = "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F,-AVX2_Usable,-FMA_Usable";

    /// The main job on the other libm path, in a copy of the committed files: it leaves every
    /// one of them as it was (what `git status --porcelain` would show empty). The work is
    /// done by [`main_job_in_a_copy`], run as a child process so that glibc reads the tunable
    /// at start.
    #[test]
    fn the_main_job_on_another_path_leaves_the_committed_files_alone() {
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "tests::main_job_in_a_copy",
                "--ignored",
                "--nocapture",
            ])
            .env("GLIBC_TUNABLES", OTHER_PATH)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stderr).into_owned()
            + &String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{text}");
        assert!(text.contains("1 passed"), "the child ran no test: {text}");
    }

    #[test]
    #[ignore = "run by the_main_job_on_another_path_leaves_the_committed_files_alone"]
    fn main_job_in_a_copy() {
        use std::fs;
        let root = super::root();
        let tmp = tempfile::tempdir().unwrap();
        let files: Vec<std::path::PathBuf> = fs::read_dir(root.join("docs/figures"))
            .unwrap()
            .map(|e| e.unwrap().path().strip_prefix(&root).unwrap().to_path_buf())
            .chain([
                "docs/figures.md".into(),
                "scenes/paper-amplitudes.csv".into(),
            ])
            .collect();
        for f in &files {
            fs::create_dir_all(tmp.path().join(f).parent().unwrap()).unwrap();
            fs::copy(root.join(f), tmp.path().join(f)).unwrap();
        }
        super::reproduce(tmp.path(), false).unwrap();
        let changed: Vec<_> = files
            .iter()
            .filter(|f| fs::read(root.join(f)).unwrap() != fs::read(tmp.path().join(f)).unwrap())
            .collect();
        assert!(changed.is_empty(), "the main job rewrote {changed:?}");
        let mut listed: Vec<_> = fs::read_dir(tmp.path().join("docs/figures"))
            .unwrap()
            .collect();
        listed.retain(|e| {
            let p = e.as_ref().unwrap().path();
            !files.iter().any(|f| tmp.path().join(f) == p)
        });
        assert!(listed.is_empty(), "new files: {listed:?}");
    }
}
