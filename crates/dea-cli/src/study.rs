//! `dea run`: every study of a scene, with a progress bar on a terminal, written as one
//! directory whole or not at all.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use dea_scene::engine::{self, RunError};
use dea_scene::files::{check_directory, write_directory};
use dea_scene::report::{Failed, run_files};

use crate::{CliError, Output};

fn io_error(out: &Path, source: std::io::Error) -> CliError {
    CliError::WriteRun {
        out: out.to_path_buf(),
        source,
    }
}

/// Runs the studies of the scene file `scene` (or only `only`) and writes them to `out`.
pub(crate) fn run(
    scene: &Path,
    out: &Path,
    only: Option<&str>,
    keep_going: bool,
) -> Result<Output, CliError> {
    let s = dea_scene::Scene::read(scene)?;
    run_scene(&s, &scene.display().to_string(), out, only, keep_going)
}

/// Runs the studies of `s` (or only `only`) and writes them to `out` whole or not at all;
/// `label` names the scene in the report. With `keep_going`, the studies that finish are
/// written and the first that failed is the error.
pub fn run_scene(
    s: &dea_scene::Scene,
    label: &str,
    out: &Path,
    only: Option<&str>,
    keep_going: bool,
) -> Result<Output, CliError> {
    let plans = engine::plans(s, only)?;
    check_directory(out).map_err(|e| io_error(out, e))?;
    let total: usize = plans.iter().map(engine::Plan::size).sum();
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(total as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "dea run {msg:>20} [{bar:40}] {pos}/{len} ({eta} left)",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    });
    let done = AtomicUsize::new(0);
    let tick = |n: usize| {
        let d = done.fetch_add(n, Ordering::Relaxed) + n;
        if let Some(b) = &bar {
            b.set_position(d.min(total) as u64);
        }
    };
    let mut results = Vec::new();
    let mut failed = Vec::new();
    for p in &plans {
        if let Some(b) = &bar {
            b.set_message(p.name().to_string());
        }
        match p.run(&tick) {
            Ok(r) => results.push(r),
            Err(RunError::Failed { study, error }) if keep_going => failed.push(Failed {
                name: study,
                error: error.to_string(),
            }),
            Err(e) => {
                if let Some(b) = &bar {
                    b.abandon();
                }
                return Err(match e {
                    RunError::Scene(e) => e.into(),
                    RunError::Failed { .. } => CliError::StudyFailed(e),
                });
            }
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let files = run_files(label, &results, &failed)?;
    let names: Vec<String> = files.iter().map(|f| f.name.clone()).collect();
    let files: Vec<(String, Vec<u8>)> = files.into_iter().map(|f| (f.name, f.bytes)).collect();
    write_directory(out, &files).map_err(|e| io_error(out, e))?;
    if let Some(f) = failed.first() {
        return Err(CliError::StudiesFailed {
            study: f.name.clone(),
            error: f.error.clone(),
            out: out.to_path_buf(),
        });
    }
    Ok(Output {
        json: serde_json::json!({
            "out": out.display().to_string(),
            "studies": results.iter().map(|r| r.name.clone()).collect::<Vec<_>>(),
            "files": names,
        }),
        csv: None,
    })
}
