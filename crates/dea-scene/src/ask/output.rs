//! An answer: its JSON document and CSV table, and the helpers that build them.

use serde::Serialize;

use super::AskError;

/// What a question gives: a JSON value and, for tables, CSV text.
pub struct Output {
    /// The JSON document.
    pub json: serde_json::Value,
    /// The CSV table, where the output is a table.
    pub csv: Option<Csv>,
}

/// A CSV table, formatted only if it is printed: a long record's table costs more to format
/// than its JSON (`dea simulate` of the Fig. 6 transient spent a tenth of its process on a CSV
/// that JSON output never showed).
pub struct Csv(Box<dyn FnOnce() -> String + Send>);

impl Csv {
    /// A table that `format` writes when it is asked for.
    pub fn deferred(format: impl FnOnce() -> String + Send + 'static) -> Self {
        Self(Box::new(format))
    }

    /// The text.
    #[must_use]
    pub fn text(self) -> String {
        (self.0)()
    }
}

impl From<String> for Csv {
    fn from(text: String) -> Self {
        Self::deferred(move || text)
    }
}

/// `v` as JSON.
pub(crate) fn to_json(v: &impl Serialize) -> Result<serde_json::Value, AskError> {
    Ok(serde_json::to_value(v)?)
}

impl Output {
    /// An answer of one record: its JSON and a CSV table of one row under `header`.
    pub(crate) fn row(json: serde_json::Value, header: &str, row: Vec<String>) -> Self {
        Self {
            json,
            csv: Some(csv_table(header, std::iter::once(row)).into()),
        }
    }
}

/// A CSV table: the header, then one line a row.
pub(crate) fn csv_table(header: &str, rows: impl Iterator<Item = Vec<String>>) -> String {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    s
}

#[derive(Serialize)]
pub(crate) struct EquilibriumOut {
    voltage: f64,
    position: f64,
    displacement: f64,
    active_radial_stretch: f64,
    passive_radial_stretch: f64,
    stiffness: f64,
    stable: bool,
}

impl From<dea_analysis::statics::Equilibrium> for EquilibriumOut {
    fn from(e: dea_analysis::statics::Equilibrium) -> Self {
        Self {
            voltage: e.voltage,
            position: e.position,
            displacement: e.displacement,
            active_radial_stretch: e.active_radial_stretch,
            passive_radial_stretch: e.passive_radial_stretch,
            stiffness: e.stiffness,
            stable: e.stable,
        }
    }
}

pub(crate) fn equilibrium_row(e: &EquilibriumOut) -> Vec<String> {
    vec![
        e.voltage.to_string(),
        e.position.to_string(),
        e.displacement.to_string(),
        e.active_radial_stretch.to_string(),
        e.passive_radial_stretch.to_string(),
        e.stiffness.to_string(),
        e.stable.to_string(),
    ]
}

pub(crate) const EQUILIBRIUM_HEADER: &str =
    "voltage,position,displacement,active_radial_stretch,passive_radial_stretch,stiffness,stable";
