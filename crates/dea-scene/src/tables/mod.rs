//! A study's results as CSV tables (SI units, column names below). A point with no answer keeps its row: its numbers are empty and its `status` (or, in a
//! failure map, its `mode`) says why.
//!
//! | kind | file | columns (units) |
//! |---|---|---|
//! | static-curve | NAME.csv | voltage (V), position (m), displacement (m), active_radial_stretch, passive_radial_stretch, stiffness (N/m), stable, status |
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
//! | frequency-response of a viscoelastic film | NAME.csv | frequency (Hz), amplitude (m), mean (m, D itself), stable, largest_multiplier, [error_estimate (relative), method,] status |
//! | pareto-front | NAME.csv | floor (V), each varied key, objective (m), critical_voltage (V), margin_active, dominated, status |
//! | branch | NAME.csv | parameter (Hz or V), frequency (Hz), amplitude (m), mean, max, min (m, D itself), stable, forward, failure (the limit the cycle crosses, or empty), special (`fold`, `period-doubling`, `neimark-sacker` on the rows of special points, after the branch's points) |
//!
//! Columns in brackets appear when the scene's `solver.tolerance` set the steady states:
//! each point's relative `error_estimate` and the `method` chosen (`harmonic-balance-H` or
//! `shooting-rtol-R`).

use crate::engine::{Answer, Outcome, ParameterPoint, StudyResult, TransientRun};
use crate::study::Quantity;

mod design;
mod response;
mod viscous;

use response::{response_header, response_rows, to_tolerance};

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
    fn new(name: impl Into<String>, header: &[&str]) -> Self {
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

/// The tables of a study's result.
#[must_use]
pub fn tables(result: &StudyResult) -> Vec<Table> {
    let name = &result.name;
    match &result.outcome {
        Outcome::Fit { measured, fit, .. } => design::fit(name, measured, fit),
        Outcome::Viscous(v) => viscous::tables(name, v),
        Outcome::Optimise { optimum, .. } => vec![design::optimum(name, optimum)],
        Outcome::ParetoFront { keys, points, .. } => vec![design::front(name, keys, points)],
        Outcome::StaticCurve { points, .. } => {
            let mut t = Table::new(
                name,
                &[
                    "voltage",
                    "position",
                    "displacement",
                    "active_radial_stretch",
                    "passive_radial_stretch",
                    "stiffness",
                    "stable",
                    "status",
                ],
            );
            for (v, e) in points {
                let mut row = vec![number(*v)];
                row.extend(cells(e, 6, |e| {
                    vec![
                        number(e.position),
                        number(e.displacement),
                        number(e.active_radial_stretch),
                        number(e.passive_radial_stretch),
                        number(e.stiffness),
                        e.stable.to_string(),
                    ]
                }));
                row.push(status(e));
                t.rows.push(row);
            }
            vec![t]
        }
        Outcome::DesignMap { map, .. } => {
            let mut t = Table::new(
                name,
                &[
                    &map.x_key,
                    &map.y_key,
                    "position",
                    "displacement",
                    "stable",
                    "status",
                ],
            );
            for ((i, j), e) in map.grid.iter() {
                let mut row = vec![number(map.grid.rows()[i]), number(map.grid.columns()[j])];
                row.extend(cells(e, 3, |e| {
                    vec![
                        number(e.position),
                        number(e.displacement),
                        e.stable.to_string(),
                    ]
                }));
                row.push(status(e));
                t.rows.push(row);
            }
            vec![t]
        }
        Outcome::FailureMap(map) => {
            let mut t = Table::new(
                name,
                &[&map.x_key, &map.y_key, "mode", "voltage", "displacement"],
            );
            for ((i, j), f) in map.grid.iter() {
                let mut row = vec![number(map.grid.rows()[i]), number(map.grid.columns()[j])];
                match f {
                    Ok(f) => row.extend([
                        f.mode.name().to_string(),
                        number(f.voltage),
                        number(f.displacement),
                    ]),
                    Err(e) => row.extend([e.label().to_string(), String::new(), String::new()]),
                }
                t.rows.push(row);
            }
            vec![t]
        }
        Outcome::ParameterStudy {
            key,
            report,
            points,
            ..
        } => vec![parameter_table(name, key, report, points)],
        Outcome::Transient {
            reference_position: d0,
            run,
            ..
        } => {
            let header = ["time", "displacement", "velocity"];
            let trajectory = |n: String, t: &dea_dynamics::Trajectory| {
                let mut table = Table::new(n, &header);
                for ((t, d), v) in t.time.iter().zip(&t.position).zip(&t.velocity) {
                    table
                        .rows
                        .push(vec![number(*t), number(d - d0), number(*v)]);
                }
                table
            };
            match run {
                TransientRun::Plain(t) => vec![trajectory(name.clone(), t)],
                TransientRun::Periodic { section, cycle } => {
                    let mut s = Table::new(
                        format!("{name}_section"),
                        &["period", "displacement", "velocity"],
                    );
                    for (k, [d, v]) in section.section.iter().enumerate() {
                        s.rows.push(vec![k.to_string(), number(d - d0), number(*v)]);
                    }
                    vec![
                        trajectory(name.clone(), &section.transient),
                        s,
                        trajectory(format!("{name}_cycle"), cycle),
                    ]
                }
            }
        }
        Outcome::FrequencyResponse(c) => {
            let accurate = to_tolerance(std::iter::once(c));
            let mut t = Table::new(name, &response_header(None, accurate));
            response_rows(&mut t, None, c, accurate);
            vec![t]
        }
        Outcome::ResonanceStudy { key, curves } => {
            let accurate = to_tolerance(curves.iter().filter_map(|(_, c)| c.as_ref().ok()));
            let mut t = Table::new(name, &response_header(Some(key), accurate));
            let mut r = Table::new(
                format!("{name}_resonance"),
                &[
                    key,
                    "resonance_frequency",
                    "resonance_amplitude",
                    "bracketed",
                    "status",
                ],
            );
            for (v, c) in curves {
                match c {
                    Ok(c) => {
                        response_rows(&mut t, Some(*v), c, accurate);
                        let mut row = vec![number(*v)];
                        match &c.resonance {
                            Some(p) => row.extend([
                                number(p.frequency),
                                number(p.amplitude),
                                p.bracketed.to_string(),
                                "ok".into(),
                            ]),
                            None => row.extend([
                                String::new(),
                                String::new(),
                                String::new(),
                                "no-periodic-orbit".into(),
                            ]),
                        }
                        r.rows.push(row);
                    }
                    Err(e) => {
                        let mut row = vec![number(*v), String::new(), String::new(), String::new()];
                        row.push(e.label().into());
                        r.rows.push(row);
                    }
                }
            }
            vec![t, r]
        }
        Outcome::SweptSine {
            reference_position: d0,
            sweep,
            result,
            ..
        } => {
            let mut t = Table::new(name, &["time", "displacement", "drive_frequency"]);
            for (t_, d) in result.response.time.iter().zip(&result.response.position) {
                t.rows.push(vec![
                    number(*t_),
                    number(d - d0),
                    number(sweep.frequency_at(*t_)),
                ]);
            }
            let mut s = Table::new(format!("{name}_spectrum"), &["frequency", "magnitude"]);
            for (f, m) in result.frequencies.iter().zip(&result.magnitudes) {
                s.rows.push(vec![number(*f), number(*m)]);
            }
            vec![t, s]
        }
        Outcome::IdentifyDamping {
            data, damping, fit, ..
        } => {
            let mut t = Table::new(
                name,
                &[
                    "frequency",
                    "amplitude",
                    "damping",
                    "fitted_damping",
                    "status",
                ],
            );
            let law = fit.as_ref().ok().map(dea_dynamics::PolynomialFit::damping);
            for ([f, a], z) in data.iter().zip(damping) {
                t.rows.push(vec![
                    number(*f),
                    number(*a),
                    z.as_ref().map(|z| number(*z)).unwrap_or_default(),
                    law.as_ref()
                        .map(|l| number(l.at_frequency(*f)))
                        .unwrap_or_default(),
                    status(z),
                ]);
            }
            vec![t]
        }
        Outcome::Bifurcation {
            reference_position: d0,
            slices,
            ..
        } => {
            let mut t = Table::new(
                name,
                &[
                    "amplitude",
                    "displacement",
                    "velocity",
                    "lyapunov",
                    "period",
                    "status",
                ],
            );
            for (a, s) in slices {
                match s {
                    Ok(s) => {
                        for [d, v] in &s.section {
                            t.rows.push(vec![
                                number(*a),
                                number(d - d0),
                                number(*v),
                                number(s.lyapunov),
                                s.period.map_or_else(String::new, |p| p.to_string()),
                                "ok".into(),
                            ]);
                        }
                    }
                    Err(e) => t.rows.push(vec![
                        number(*a),
                        String::new(),
                        String::new(),
                        String::new(),
                        String::new(),
                        e.label().into(),
                    ]),
                }
            }
            vec![t]
        }
        Outcome::Envelope { points, .. } => {
            let mut t = Table::new(
                name,
                &["frequency", "amplitude_limit", "limit", "stroke", "status"],
            );
            for (f, p) in points {
                let mut row = vec![number(*f)];
                row.extend(cells(p, 3, |p| {
                    vec![
                        number(p.amplitude_limit),
                        p.limit.name().into(),
                        number(p.stroke),
                    ]
                }));
                row.push(status(p));
                t.rows.push(row);
            }
            vec![t]
        }
        Outcome::Branch { branch, .. } => vec![branch_table(name, branch)],
        Outcome::NaturalFrequency { points } => {
            let mut t = Table::new(name, &["bias", "frequency", "position", "status"]);
            for (b, n) in points {
                let mut row = vec![number(*b)];
                row.extend(cells(n, 2, |n| {
                    vec![number(n.frequency), number(n.position)]
                }));
                row.push(status(n));
                t.rows.push(row);
            }
            vec![t]
        }
    }
}

/// The columns of a traced branch's table (and of `dea branch --csv`).
pub const BRANCH_COLUMNS: [&str; 10] = [
    "parameter",
    "frequency",
    "amplitude",
    "mean",
    "max",
    "min",
    "stable",
    "forward",
    "failure",
    "special",
];

/// A traced branch as a table: a row per point in branch order, then a row per special point
/// (its parameter, amplitude and mean, and its kind in `special`).
#[must_use]
pub fn branch_table(name: &str, branch: &dea_analysis::traced::TracedBranch) -> Table {
    let mut t = Table::new(name, &BRANCH_COLUMNS);
    for (p, failure) in &branch.points {
        let o = &p.orbit;
        t.rows.push(vec![
            number(p.parameter),
            number(o.frequency),
            number(o.amplitude),
            number(o.mean),
            number(o.max),
            number(o.min),
            o.stable.to_string(),
            p.forward.to_string(),
            failure
                .as_ref()
                .map_or(String::new(), |f| f.kind.name().to_string()),
            String::new(),
        ]);
    }
    for s in &branch.special {
        let mut row = vec![String::new(); BRANCH_COLUMNS.len()];
        row[0] = number(s.parameter);
        row[2] = number(s.amplitude);
        row[3] = number(s.mean);
        row[9] = s.kind.name().to_string();
        t.rows.push(row);
    }
    t
}

fn parameter_table(
    name: &str,
    key: &str,
    report: &[Quantity],
    points: &[(f64, Answer<ParameterPoint>)],
) -> Table {
    let mut header = vec![key, "reference_position"];
    let wants = |q| report.contains(&q);
    if wants(Quantity::Displacement) {
        header.push("displacement");
    }
    if wants(Quantity::Failure) {
        header.extend(["mode", "critical_voltage", "critical_displacement"]);
    }
    if wants(Quantity::NaturalFrequency) {
        header.push("natural_frequency");
    }
    header.push("status");
    let mut t = Table::new(name, &header);
    let n = header.len() - 2;
    for (v, p) in points {
        let mut row = vec![number(*v)];
        row.extend(cells(p, n, |p| {
            let mut r = vec![number(p.reference_position)];
            r.extend(p.displacement.map(number));
            if let Some(f) = p.failure {
                r.extend([
                    f.mode.name().into(),
                    number(f.voltage),
                    number(f.displacement),
                ]);
            }
            r.extend(p.natural_frequency.map(number));
            r
        }));
        row.push(status(p));
        t.rows.push(row);
    }
    t
}
