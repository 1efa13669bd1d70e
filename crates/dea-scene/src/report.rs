//! What `dea run` writes for a scene: a CSV per table, an SVG per chart, `summary.json` with
//! each study's key numbers, and `report.md` that shows each chart with them.

use serde_json::{Value, json};

use crate::charts::ChartError;
use crate::engine::StudyResult;

/// One output file: its name inside the run directory and its bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputFile {
    /// The file name.
    pub name: String,
    /// The contents.
    pub bytes: Vec<u8>,
}

/// A study that gave no result, with why (`--keep-going`).
#[derive(Debug, Clone, PartialEq)]
pub struct Failed {
    /// The study's name.
    pub name: String,
    /// The error, on one line.
    pub error: String,
}

/// Why the files of a run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A chart could not be drawn.
    #[error(transparent)]
    Chart(#[from] ChartError),
    /// The summary could not be encoded.
    #[error("summary.json: {0}")]
    Summary(#[from] serde_json::Error),
}

/// Every file of a run of `scene` (its path, as the report names it): the studies' tables,
/// charts, `summary.json` and `report.md`; `failed` lists the studies that gave no result.
pub fn run_files(
    scene: &str,
    results: &[StudyResult],
    failed: &[Failed],
) -> Result<Vec<OutputFile>, ReportError> {
    let mut files = Vec::new();
    let mut report = format!(
        "# Studies of `{scene}`\n\n\
         Written by `dea run` (dea-toolkit {}). Every table is a CSV in SI units (m, V, Hz, s,\n\
         N s/m; columns in the dea-scene `tables` docs), every chart an SVG in mm, kV and Hz;\n\
         `summary.json` holds the key numbers below. A point without an answer keeps its row,\n\
         with a `status` (or failure-map `mode`) that says why.\n",
        env!("CARGO_PKG_VERSION")
    );
    let mut summaries = serde_json::Map::new();
    for r in results {
        let s = r.summary();
        report.push_str(&format!(
            "\n## {} ({})\n\n",
            r.name,
            s["kind"].as_str().unwrap_or("")
        ));
        report.push_str(&key_numbers(&s));
        for c in r.charts()? {
            report.push_str(&format!("\n![{}]({}.svg)\n", c.title, c.name));
            files.push(OutputFile {
                name: format!("{}.svg", c.name),
                bytes: c.svg.into_bytes(),
            });
        }
        let names: Vec<String> = r
            .tables()
            .into_iter()
            .map(|t| {
                let link = format!("[{0}.csv]({0}.csv)", t.name);
                files.push(OutputFile {
                    name: format!("{}.csv", t.name),
                    bytes: t.csv().into_bytes(),
                });
                link
            })
            .collect();
        report.push_str(&format!("\nData: {}\n", names.join(", ")));
        summaries.insert(r.name.clone(), s);
    }
    for f in failed {
        report.push_str(&format!(
            "\n## {} (failed)\n\nNo result: {}\n",
            f.name, f.error
        ));
        summaries.insert(f.name.clone(), json!({ "error": f.error }));
    }
    let mut summary_text = serde_json::to_string_pretty(&Value::Object(summaries))?;
    summary_text.push('\n');
    files.push(OutputFile {
        name: "summary.json".into(),
        bytes: summary_text.into_bytes(),
    });
    files.push(OutputFile {
        name: "report.md".into(),
        bytes: report.into_bytes(),
    });
    Ok(files)
}

/// The summary's numbers as a Markdown list, one line per leaf (`failure.voltage: 8112.3`).
fn key_numbers(v: &Value) -> String {
    let mut lines = Vec::new();
    flatten("", v, &mut lines);
    lines
        .into_iter()
        .filter(|(k, _)| k != "kind")
        .map(|(k, v)| format!("- {k}: {v}\n"))
        .collect()
}

fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, String)>) {
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Object(m) => m.iter().for_each(|(k, v)| flatten(&join(k), v, out)),
        Value::Array(a) if a.len() <= 8 => a
            .iter()
            .enumerate()
            .for_each(|(i, v)| flatten(&format!("{prefix}[{i}]"), v, out)),
        Value::Array(a) => out.push((
            prefix.to_string(),
            format!("({} entries, see summary.json)", a.len()),
        )),
        Value::Number(n) => out.push((
            prefix.to_string(),
            if n.is_f64() {
                n.as_f64().map_or_else(|| n.to_string(), significant)
            } else {
                n.to_string()
            },
        )),
        Value::Null => out.push((prefix.to_string(), "none".into())),
        other => out.push((
            prefix.to_string(),
            other.to_string().trim_matches('"').to_string(),
        )),
    }
}

/// A number to six significant digits, in plain notation from 1e-3 to 1e6.
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    #[allow(clippy::cast_possible_truncation)]
    let e = x.abs().log10().floor() as i32;
    if (-3..6).contains(&e) {
        #[allow(clippy::cast_sign_loss)]
        let decimals = (5 - e).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.5e}")
    }
}
