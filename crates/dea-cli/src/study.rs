//! `dea run`: every study of a scene ([`dea_scene::ask::run`]), with a progress bar on a
//! terminal.

use std::io::IsTerminal;
use std::path::Path;

use dea_scene::ask::run::{RunProgress, run_scene};

use crate::{CliError, Output};

/// indicatif's bar as the run's progress.
struct Bar(indicatif::ProgressBar);

impl RunProgress for Bar {
    fn start(&self, total: usize) {
        self.0.set_length(total as u64);
    }
    fn study(&self, name: &str) {
        self.0.set_message(name.to_string());
    }
    fn done(&self, done: usize) {
        let length = self.0.length().unwrap_or(u64::MAX);
        self.0.set_position((done as u64).min(length));
    }
    fn end(&self, finished: bool) {
        if finished {
            self.0.finish_and_clear();
        } else {
            self.0.abandon();
        }
    }
}

/// Runs the studies of the scene file `scene` (or only `only`) and writes them to `out`, with
/// a progress bar where stderr is a terminal.
pub(crate) fn run(
    scene: &Path,
    out: &Path,
    only: Option<&str>,
    keep_going: bool,
) -> Result<Output, CliError> {
    let s = dea_scene::Scene::read(scene)?;
    let label = scene.display().to_string();
    if !std::io::stderr().is_terminal() {
        return Ok(run_scene(&s, &label, out, only, keep_going, &())?);
    }
    let b = indicatif::ProgressBar::new(0);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "dea run {msg:>20} [{bar:40}] {pos}/{len} ({eta} left)",
    ) {
        b.set_style(style.progress_chars("=> "));
    }
    Ok(run_scene(&s, &label, out, only, keep_going, &Bar(b))?)
}
