//! A study's results as CSV tables (SI units, column names below). A point with no answer keeps its row: its numbers are empty and its `status` (or, in a
//! failure map, its `mode`) says why.
//!
//! | kind | file | columns (units) |
//! |---|---|---|
//! | static-curve | NAME.csv | voltage (V), position (m), displacement (m), active_radial_stretch, passive_radial_stretch, stiffness (N/m), stable, status |
//! | static-curve of a membrane scene | NAME.csv | voltage (V), position (m), displacement (m), stiffness (N/m), stable, least_stress (Pa, the least true stress on the active film), breakdown_ratio (its largest field over Eq. 10's), status |
//! | design-map | NAME.csv | X, Y (key paths), position (m), displacement (m), stable, status |
//! | failure-map | NAME.csv | X, Y, mode, voltage (V), displacement (m) |
//! | parameter-study | NAME.csv | KEY, reference_position (m), displacement (m), mode, critical_voltage (V), critical_displacement (m), natural_frequency (Hz) (those reported), status |
//! | transient | NAME.csv, NAME_section.csv, NAME_cycle.csv | time (s) or period (count), displacement (m, D − D0), velocity (m/s) |
//! | frequency-response | NAME.csv | frequency (Hz), amplitude (m), mean (m, D − D0), stable, [error_estimate (relative), method,] status |
//! | resonance-study | NAME.csv, NAME_resonance.csv | KEY, frequency (Hz), amplitude (m), mean (m), stable, [error_estimate, method,] status; KEY, resonance_frequency (Hz), resonance_amplitude (m), bracketed, status |
//! | swept-sine | NAME.csv, NAME_spectrum.csv | time (s), displacement (m), drive_frequency (Hz); frequency (Hz), magnitude (m) |
//! | identify-damping | NAME.csv | frequency (Hz), amplitude (m), damping (N s/m), fitted_damping (N s/m), status |
//! | natural-frequency | NAME.csv | bias (V), frequency (Hz), position (m), status |
//! | bifurcation | NAME.csv | amplitude (V), displacement (m, D − D0, one row per Poincaré point), velocity (m/s), lyapunov (1/s), period (1, 2, … or empty), status |
//! | envelope | NAME.csv | frequency (Hz), amplitude_limit (V), limit, stroke (m, peak to peak), status |
//! | fit | NAME.csv, NAME_parameters.csv | the data's two columns (`voltage,displacement`, `frequency,amplitude` or `time,displacement`) and `fitted_displacement` or `fitted_amplitude`; parameter (key path), value, std_error (SI) |
//! | optimise | NAME.csv | each varied key, objective (m, Hz from the target, or V), critical_voltage (V), margin_active, evaluations |
//! | creep | NAME.csv | time (s), displacement (m, D − D0) |
//! | modes | NAME.csv | bias (V), position (m), frequency (Hz), damped_frequency (Hz), damping_ratio, slowest_relaxation (1/s), status (`overdamped`: no damped frequency or ratio) |
//! | dynamic-stiffness | NAME.csv | frequency (Hz, of the motion), storage (N/m), loss (N/m), equivalent_damping (N s/m) |
//! | frequency-response through a `[circuit]` | NAME.csv | frequency (Hz), amplitude (m), mean (m, D itself), stable, electrical_energy (J a period 1/f), average_power (W), peak_current (A), rms_current (A), series_loss (J), film_voltage_swing (V), error_estimate (m, harmonic balance's; empty where shot), status |
//! | frequency-response of a viscoelastic film | NAME.csv | frequency (Hz), amplitude (m), mean (m, D itself), stable, largest_multiplier, [error_estimate (relative), method,] status |
//! | pareto-front | NAME.csv | floor (V), each varied key, objective (m), critical_voltage (V), margin_active, dominated, status |
//! | branch | NAME.csv | parameter (Hz or V), frequency (Hz), amplitude (m), mean, max, min (m, D itself), stable, forward, failure (the limit the cycle crosses, or empty), special (`fold`, `period-doubling`, `neimark-sacker` on the rows of special points, after the branch's points) |
//!
//! Columns in brackets appear when the scene's `solver.tolerance` set the steady states:
//! each point's relative `error_estimate` and the `method` chosen (`harmonic-balance-H` or
//! `shooting-rtol-R`).

use crate::answer::Answer;

/// One CSV table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file stem.
    pub name: String,
    /// The column names.
    pub header: Vec<String>,
    /// The rows, as text.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// A table named `name` with the columns `header` and no rows yet.
    pub(crate) fn new(name: impl Into<String>, header: &[&str]) -> Self {
        Self {
            name: name.into(),
            header: header.iter().map(|h| (*h).to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// The CSV text: the header row, then one line per row.
    #[must_use]
    pub fn csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.join(","));
            s.push('\n');
        }
        s
    }
}

/// A number as a CSV cell: the shortest text that reads back as the same `f64`, in plain
/// notation between 1e-4 and 1e15 and in exponent notation outside.
#[must_use]
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

pub(crate) fn status<T>(a: &Answer<T>) -> String {
    match a {
        Ok(_) => "ok".into(),
        Err(e) => e.label().into(),
    }
}

/// Cells from an answer, or as many empty cells.
pub(crate) fn cells<T>(a: &Answer<T>, n: usize, f: impl Fn(&T) -> Vec<String>) -> Vec<String> {
    a.as_ref().map_or_else(|_| vec![String::new(); n], f)
}

/// One row a point: its abscissa, then `n` cells of its answer (`cells`, or as many empty
/// ones), then its status; the table's columns are those three parts.
pub(crate) fn point_rows<T>(
    t: &mut Table,
    points: &[(f64, Answer<T>)],
    n: usize,
    cells_of: impl Fn(&T) -> Vec<String>,
) {
    for (x, a) in points {
        let mut row = vec![number(*x)];
        row.extend(cells(a, n, &cells_of));
        row.push(status(a));
        t.rows.push(row);
    }
}
