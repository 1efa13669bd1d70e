//! `dea run`: every study of a scene (or one), written as one directory whole or not at all,
//! with what it has done told to a [`RunProgress`].

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::{AskError, Output};
use crate::engine::{self, RunError};
use crate::files::{check_directory, write_directory};
use crate::report::{Failed, run_files};

/// What a run tells as it goes (a progress bar, for instance); every method does nothing by
/// default, and `()` is the progress that shows nothing.
pub trait RunProgress: Sync {
    /// The run starts, with `total` points over all its studies.
    fn start(&self, total: usize) {
        let _ = total;
    }
    /// The study `name` starts.
    fn study(&self, name: &str) {
        let _ = name;
    }
    /// `done` of the total points are done.
    fn done(&self, done: usize) {
        let _ = done;
    }
    /// The run ends: its studies all ran (`finished`), or one stopped it.
    fn end(&self, finished: bool) {
        let _ = finished;
    }
}

impl RunProgress for () {}

/// Runs the studies of `s` (or only `only`) and writes them to `out` whole or not at all;
/// `label` names the scene in the report. With `keep_going`, the studies that finish are
/// written and the first that failed is the error.
pub fn run_scene(
    s: &crate::Scene,
    label: &str,
    out: &Path,
    only: Option<&str>,
    keep_going: bool,
    progress: &dyn RunProgress,
) -> Result<Output, AskError> {
    let write_error = |source| AskError::WriteRun {
        out: out.to_path_buf(),
        source,
    };
    let plans = engine::plans(s, only)?;
    check_directory(out).map_err(write_error)?;
    progress.start(plans.iter().map(engine::Plan::size).sum());
    let done = AtomicUsize::new(0);
    let tick = |n: usize| progress.done(done.fetch_add(n, Ordering::Relaxed) + n);
    let mut results = Vec::new();
    let mut failed = Vec::new();
    for p in &plans {
        progress.study(p.name());
        match p.run(&tick) {
            Ok(r) => results.push(r),
            Err(RunError::Failed { study, error }) if keep_going => failed.push(Failed {
                name: study,
                error: error.to_string(),
            }),
            Err(e) => {
                progress.end(false);
                return Err(match e {
                    RunError::Scene(e) => e.into(),
                    RunError::Failed { .. } => AskError::StudyFailed(e),
                });
            }
        }
    }
    progress.end(true);
    let files = run_files(label, &results, &failed)?;
    let names: Vec<String> = files.iter().map(|f| f.name.clone()).collect();
    let files: Vec<(String, Vec<u8>)> = files.into_iter().map(|f| (f.name, f.bytes)).collect();
    write_directory(out, &files).map_err(write_error)?;
    if let Some(f) = failed.first() {
        return Err(AskError::StudiesFailed {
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
