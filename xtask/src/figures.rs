//! The paper's model figures: each computed from the shipped scene, drawn as SVG, and kept
//! with its data as CSV.

use dea_analysis::AnalysisError;
use dea_analysis::failure::{FailureMode, FailureOptions, failure};
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::identify::{IdentifyOptions, identify_damping};
use dea_analysis::linear::natural_frequency;
use dea_analysis::maps::{Grid, frame_support_grid, map_designs, prestretch_grid};
use dea_analysis::poincare::poincare_section;
use dea_analysis::response::{
    FrequencyResponse, ResponseOptions, frequency_response, frequency_responses,
};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::spectrum::{Sweep, swept_sine};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::{Actuator, Damping, Model, SimulationOptions, fit_polynomial};
use dea_geometry::{Geometry, GeometryParameters};
use dea_material::Material;

use crate::plot::{Mark, Series, chart};

/// A cell of a data table.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A number.
    Num(f64),
    /// A label.
    Text(String),
}

/// A data table, written as `docs/figures/<name>.csv`.
pub struct Table {
    /// File stem.
    pub name: String,
    /// Column names with units.
    pub header: Vec<&'static str>,
    /// Rows.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    fn new(name: &str, header: Vec<&'static str>) -> Self {
        Self {
            name: name.into(),
            header,
            rows: Vec::new(),
        }
    }
    fn push(&mut self, row: Vec<Cell>) {
        self.rows.push(row);
    }
    /// The CSV text.
    pub fn csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r
                .iter()
                .map(|c| match c {
                    Cell::Num(x) => format!("{x:e}"),
                    Cell::Text(t) => t.clone(),
                })
                .collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }
}

fn n(x: f64) -> Cell {
    Cell::Num(x)
}

/// One figure of the report.
pub struct Figure {
    /// The paper's label, e.g. "3b".
    pub id: &'static str,
    /// Title.
    pub title: String,
    /// The SVG text.
    pub svg: String,
    /// Its data.
    pub tables: Vec<Table>,
    /// What the paper states.
    pub paper: String,
    /// What the model gives.
    pub model: String,
}

type R<T> = Result<T, String>;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

const MM: f64 = 1e3;
const KV: f64 = 1e-3;

/// The shipped scene of the paper's actuator; every figure scene starts from it.
fn paper_scene() -> R<dea_cli::Scene> {
    let path = crate::root().join("scenes").join("paper.toml");
    dea_cli::read_scene(&path).map_err(|e| format!("{}: {e}", path.display()))
}

fn paper_model() -> R<Model> {
    paper_scene()?.model().map_err(err)
}

/// The scene's geometry and material.
fn paper_parts() -> R<(Geometry, Material)> {
    let s = paper_scene()?;
    Ok((s.geometry().map_err(err)?, s.material().map_err(err)?))
}

fn with_geometry(edit: impl Fn(&mut GeometryParameters)) -> R<Actuator> {
    let (g, m) = paper_parts()?;
    let mut p: GeometryParameters = g.into();
    edit(&mut p);
    Actuator::new(Geometry::new(p).map_err(err)?, m).map_err(err)
}

/// The cell (i, j) of a map, or the error there.
fn cell<T>(grid: &Grid<Result<T, AnalysisError>>, i: usize, j: usize) -> R<&T> {
    grid.get(i, j)
        .ok_or_else(|| format!("no cell ({i}, {j}) in the map"))?
        .as_ref()
        .map_err(err)
}

fn displacement_at(a: &Actuator, phi: f64) -> Result<f64, AnalysisError> {
    Ok(equilibrium(a, phi, &EquilibriumOptions::default())?.displacement)
}

/// Fig. 3b: the static curve.
pub fn fig3b() -> R<Figure> {
    let a = paper_model()?.actuator().to_owned();
    let mut t = Table::new("fig3b", vec!["voltage_kV", "displacement_mm"]);
    let mut pts = Vec::new();
    for i in 0..=100 {
        let phi = 100.0 * f64::from(i);
        let d = displacement_at(&a, phi).map_err(err)?;
        t.push(vec![n(phi * KV), n(d * MM)]);
        pts.push((phi * KV, d * MM));
    }
    let at = |v: f64| displacement_at(&a, v).map(|d| d * MM).unwrap_or(f64::NAN);
    let f = failure(&a, &FailureOptions::default()).map_err(err)?;
    Ok(Figure {
        id: "3b",
        title: "Fig. 3b: static actuation of the paper's actuator".into(),
        svg: chart("Fig. 3b - static displacement (model)", "voltage (kV)", "displacement D - D0 (mm)", &[Series::line("model, exact static inverse", pts)])?,
        tables: vec![t],
        paper: "Model and experiment agree (no numbers given); the curve is drawn against the measured points.".into(),
        model: format!(
            "D − D0 = {:.4} mm at 3 kV, {:.4} mm at 6 kV, {:.4} mm at 10 kV; the film breaks down at {:.2} kV ({:.3} mm). The displacement grows as Φ² at first.",
            at(3e3), at(6e3), at(1e4), f.voltage * KV, f.displacement * MM
        ),
    })
}

/// Fig. 4a and 4b: displacement at 3 kV over (B, L0) and over the pre-stretches.
pub fn fig4() -> R<Vec<Figure>> {
    let phi = 3e3;
    let (base, m) = paper_parts()?;
    let b: Vec<f64> = (0..=30).map(|i| 0.020 + 0.001 * f64::from(i)).collect();
    let l: Vec<f64> = [20.0, 24.0, 28.0, 32.0, 36.0, 40.0]
        .iter()
        .map(|x| x * 1e-3)
        .collect();
    let grid = frame_support_grid(&base, &b, &l);
    let r = map_designs(&grid, &m, |a| displacement_at(a, phi));
    let mut t = Table::new(
        "fig4a",
        vec!["frame_radius_mm", "support_length_mm", "displacement_mm"],
    );
    let mut series: Vec<Series> = Vec::new();
    for (j, &lj) in l.iter().enumerate() {
        let mut pts = Vec::new();
        for (i, &bi) in b.iter().enumerate() {
            let d = cell(&r, i, j)?;
            pts.push((bi * MM, d * MM));
        }
        series.push(Series::line(format!("L0 = {:.0} mm", lj * MM), pts));
    }
    for (i, &bi) in b.iter().enumerate() {
        for (j, &lj) in l.iter().enumerate() {
            let d = cell(&r, i, j)?;
            t.push(vec![n(bi * MM), n(lj * MM), n(d * MM)]);
        }
    }
    let mono_b = series
        .iter()
        .all(|s| s.points.windows(2).all(|w| w[1].1 > w[0].1));
    let mono_l = (0..b.len()).all(|i| {
        series
            .windows(2)
            .all(|w| w[1].points[i].1 > w[0].points[i].1)
    });
    let d = |bi: usize, lj: usize| cell(&r, bi, lj).map_or(f64::NAN, |x| x * MM);
    let fig_a = Figure {
        id: "4a",
        title: "Fig. 4a: displacement at 3 kV against B and L0 (A = 15 mm, λ = 1.5)".into(),
        svg: chart(
            "Fig. 4a - displacement at 3 kV",
            "frame radius B (mm)",
            "displacement (mm)",
            &series,
        )?,
        tables: vec![t],
        paper: "The displacement increases with B and with L0.".into(),
        model: format!(
            "Increases with B at every L0: {mono_b}; increases with L0 at every B: {mono_l}. From {:.4} mm (B = 20, L0 = 20 mm) to {:.4} mm (B = 50, L0 = 40 mm); {:.4} mm for the paper's design.",
            d(0, 0),
            d(30, 5),
            d(15, 2)
        ),
    };
    let la: Vec<f64> = (0..=20).map(|i| 1.0 + 0.1 * f64::from(i)).collect();
    let lp = [1.0, 1.5, 2.0, 2.5, 3.0];
    let grid = prestretch_grid(&base, &la, &lp);
    let r = map_designs(&grid, &m, |a| displacement_at(a, phi));
    let mut t = Table::new(
        "fig4b",
        vec!["active_prestretch", "passive_prestretch", "displacement_mm"],
    );
    let mut series = Vec::new();
    for (j, &p) in lp.iter().enumerate() {
        let mut pts = Vec::new();
        for (i, &a) in la.iter().enumerate() {
            let d = cell(&r, i, j)?;
            pts.push((a, d * MM));
        }
        series.push(Series::line(format!("λp(p) = {p}"), pts));
    }
    for (i, &a) in la.iter().enumerate() {
        for (j, &p) in lp.iter().enumerate() {
            t.push(vec![n(a), n(p), n(cell(&r, i, j)? * MM)]);
        }
    }
    let dd = |i: usize, j: usize| cell(&r, i, j).map_or(f64::NAN, |x| x * MM);
    // Spread over λp at λa = 1.5 against spread over λa at λp = 1.5.
    let spread_p = (0..lp.len()).map(|j| dd(5, j)).fold(f64::MIN, f64::max)
        - (0..lp.len()).map(|j| dd(5, j)).fold(f64::MAX, f64::min);
    let spread_a = (0..la.len()).map(|i| dd(i, 1)).fold(f64::MIN, f64::max)
        - (0..la.len()).map(|i| dd(i, 1)).fold(f64::MAX, f64::min);
    let fig_b = Figure {
        id: "4b",
        title: "Fig. 4b: displacement at 3 kV against the pre-stretches (B = 35 mm, L0 = 28 mm)".into(),
        svg: chart("Fig. 4b - displacement at 3 kV", "active pre-stretch λa(p)", "displacement (mm)", &series)?,
        tables: vec![t],
        paper: "The passive pre-stretch has a negligible influence; the active pre-stretch a more evident one (thinner film, higher field).".into(),
        model: format!(
            "At λa(p) = 1.5, λp(p) from 1 to 3 moves the displacement by {spread_p:.4} mm; at λp(p) = 1.5, λa(p) from 1 to 3 moves it by {spread_a:.4} mm ({:.4} → {:.4} mm).",
            dd(0, 1), dd(20, 1)
        ),
    };
    Ok(vec![fig_a, fig_b])
}

fn mode_series(points: &[(f64, f64, FailureMode)]) -> Vec<Series> {
    let pick = |m: FailureMode| {
        points
            .iter()
            .filter(|p| p.2 == m)
            .map(|p| (p.0, p.1))
            .collect::<Vec<_>>()
    };
    let mut s = vec![
        Series::marks(
            "loss of tension",
            pick(FailureMode::LossOfTension),
            Mark::Square,
        ),
        Series::marks(
            "electrical breakdown",
            pick(FailureMode::ElectricalBreakdown),
            Mark::Triangle,
        ),
    ];
    let other: Vec<_> = points
        .iter()
        .filter(|p| matches!(p.2, FailureMode::PullIn | FailureMode::None))
        .map(|p| (p.0, p.1))
        .collect();
    if !other.is_empty() {
        s.push(Series::marks("pull-in or none", other, Mark::Dot));
    }
    s
}

/// A point of a mode chart: the two grid coordinates and the failure mode there.
type ModePoint = (f64, f64, FailureMode);

/// The table of a failure map over a grid (rows × cols, row-major results), with the axes in
/// their units (`unit` converts them), and the (row, col, mode) points of its mode chart.
fn failure_table(
    name: &str,
    axes: [&'static str; 2],
    rows: &[f64],
    cols: &[f64],
    unit: f64,
    results: &Grid<Result<dea_analysis::failure::Failure, AnalysisError>>,
) -> R<(Table, Vec<ModePoint>)> {
    let mut t = Table::new(
        name,
        vec![
            axes[0],
            axes[1],
            "mode",
            "critical_voltage_kV",
            "displacement_mm",
        ],
    );
    let mut modes = Vec::new();
    for (i, &x) in rows.iter().enumerate() {
        for (j, &y) in cols.iter().enumerate() {
            let f = cell(results, i, j)?;
            t.push(vec![
                n(x * unit),
                n(y * unit),
                Cell::Text(f.mode.name().into()),
                n(f.voltage * KV),
                n(f.displacement * MM),
            ]);
            modes.push((x * unit, y * unit, f.mode));
        }
    }
    Ok((t, modes))
}

/// Fig. 5a–d: failure modes, critical voltages and largest displacements.
pub fn fig5() -> R<Vec<Figure>> {
    let (base, m) = paper_parts()?;
    let opts = FailureOptions::default();
    let b: Vec<f64> = (0..=6).map(|i| 0.020 + 0.005 * f64::from(i)).collect();
    let l: Vec<f64> = (0..=10).map(|i| 0.020 + 0.002 * f64::from(i)).collect();
    let r = map_designs(&frame_support_grid(&base, &b, &l), &m, |a| {
        failure(a, &opts)
    });
    let (t, modes) = failure_table(
        "fig5_frame_support",
        ["frame_radius_mm", "support_length_mm"],
        &b,
        &l,
        MM,
        &r,
    )?;
    let lt_cells: Vec<String> = modes
        .iter()
        .filter(|p| p.2 == FailureMode::LossOfTension)
        .map(|p| format!("({:.0}, {:.0})", p.0, p.1))
        .collect();
    let fig_a = Figure {
        id: "5a",
        title: "Fig. 5a: failure mode over (B, L0), λ = 1.5".into(),
        svg: chart("Fig. 5a - failure mode over (B, L0)", "frame radius B (mm)", "support length L0 (mm)", &mode_series(&modes))?,
        tables: vec![t],
        paper: "Only B = 20 mm with L0 = 28–34 mm fails by electrical breakdown; all other combinations by loss of tension.".into(),
        model: format!(
            "The opposite (docs/errata.md, E6): loss of tension only at (B, L0) in mm = {}; electrical breakdown everywhere else.",
            lt_cells.join(", ")
        ),
    };
    let pre: Vec<f64> = (0..=8).map(|i| 1.0 + 0.25 * f64::from(i)).collect();
    let r2 = map_designs(&prestretch_grid(&base, &pre, &pre), &m, |a| {
        failure(a, &opts)
    });
    let (t2, modes2) = failure_table(
        "fig5_prestretch",
        ["active_prestretch", "passive_prestretch"],
        &pre,
        &pre,
        1.0,
        &r2,
    )?;
    let lt2: Vec<String> = modes2
        .iter()
        .filter(|p| p.2 == FailureMode::LossOfTension)
        .map(|p| format!("({}, {})", p.0, p.1))
        .collect();
    let fig_b = Figure {
        id: "5b",
        title: "Fig. 5b: failure mode over (λa(p), λp(p)), B = 35 mm, L0 = 28 mm".into(),
        svg: chart("Fig. 5b - failure mode over the pre-stretches", "active pre-stretch λa(p)", "passive pre-stretch λp(p)", &mode_series(&modes2))?,
        tables: vec![t2],
        paper: "Only λa(p) = 1.0 can fail by electrical breakdown; all other combinations by loss of tension.".into(),
        model: format!("The opposite (docs/errata.md, E6): loss of tension only at (λa(p), λp(p)) = {}; breakdown elsewhere.", lt2.join(", ")),
    };
    // 5c: critical voltage and largest displacement against B, one line per L0.
    let mut volt = Vec::new();
    let mut disp = Vec::new();
    for (j, &lj) in l.iter().enumerate().step_by(2) {
        let pv: Vec<(f64, f64)> = b
            .iter()
            .enumerate()
            .filter_map(|(i, &bi)| cell(&r, i, j).ok().map(|f| (bi * MM, f.voltage * KV)))
            .collect();
        let pd: Vec<(f64, f64)> = b
            .iter()
            .enumerate()
            .filter_map(|(i, &bi)| cell(&r, i, j).ok().map(|f| (bi * MM, f.displacement * MM)))
            .collect();
        volt.push(Series::line(format!("L0 = {:.0} mm", lj * MM), pv));
        disp.push(Series::line(format!("L0 = {:.0} mm", lj * MM), pd));
    }
    let rising_b = volt
        .iter()
        .all(|s| s.points.windows(2).skip(1).all(|w| w[1].1 > w[0].1));
    let fig_c = Figure {
        id: "5c",
        title: "Fig. 5c: critical voltage and largest displacement against B and L0".into(),
        svg: chart("Fig. 5c - critical voltage", "frame radius B (mm)", "critical voltage (kV)", &volt)?,
        tables: vec![],
        paper: "At constant L0, a larger B gives a larger displacement and a larger critical voltage; at constant B, a smaller L0 gives a larger critical voltage and a smaller displacement.".into(),
        model: format!(
            "Critical voltage rises with B (from B = 25 mm on) at every L0: {rising_b}. The companion chart fig5c_displacement.svg shows the largest displacement; data in fig5_frame_support.csv."
        ),
    };
    let fig_c2 = chart(
        "Fig. 5c - largest displacement",
        "frame radius B (mm)",
        "largest displacement (mm)",
        &disp,
    )?;
    let mut volt2 = Vec::new();
    for (j, &p) in pre.iter().enumerate().step_by(2) {
        volt2.push(Series::line(
            format!("λp(p) = {p}"),
            pre.iter()
                .enumerate()
                .filter_map(|(i, &a)| cell(&r2, i, j).ok().map(|f| (a, f.voltage * KV)))
                .collect(),
        ));
    }
    let fig_d = Figure {
        id: "5d",
        title: "Fig. 5d: critical voltage against the pre-stretches".into(),
        svg: chart("Fig. 5d - critical voltage", "active pre-stretch λa(p)", "critical voltage (kV)", &volt2)?,
        tables: vec![],
        paper: "A higher active pre-stretch lowers the critical voltage; the passive pre-stretch affects the largest displacement.".into(),
        model: {
            let v = |i: usize| cell(&r2, i, 2).map_or(f64::NAN, |f| f.voltage * KV);
            format!(
                "At λp(p) = 1.5 the critical voltage falls with λa(p): {:.2} kV at 1.0, {:.2} kV at 1.5, {:.2} kV at 2.0, {:.2} kV at 3.0 (data in fig5_prestretch.csv).",
                v(0), v(2), v(4), v(8)
            )
        },
    };
    let fig_c_disp = Figure {
        id: "5c-displacement",
        title: "Fig. 5c (second chart): largest displacement against B and L0".into(),
        svg: fig_c2,
        tables: vec![],
        paper: "See Fig. 5c.".into(),
        model:
            "The largest displacement grows with B and with L0 (data in fig5_frame_support.csv)."
                .into(),
    };
    Ok(vec![fig_a, fig_b, fig_c, fig_c_disp, fig_d])
}

/// Fig. 6a–c: the transient, its phase portrait, the limit cycle and the Poincaré section.
pub fn fig6() -> R<Vec<Figure>> {
    let model = paper_model()?;
    let forcing = SineForcing::new(0.0, 2e3, 24.1).map_err(err)?;
    let d0 = model.actuator().reference_position();
    // 48 forcing periods of 1/(2f), about 1 s, at 1 kHz-like density (20 samples a period).
    let p = poincare_section(
        &model,
        &forcing,
        48,
        20,
        &SimulationOptions::default(),
        &ShootingOptions::default(),
    )
    .map_err(err)?;
    let tr = &p.transient;
    let mut t6a = Table::new(
        "fig6a",
        vec!["time_s", "displacement_mm", "velocity_mm_per_s"],
    );
    for i in 0..tr.time.len() {
        t6a.push(vec![
            n(tr.time[i]),
            n((tr.position[i] - d0) * MM),
            n(tr.velocity[i] * MM),
        ]);
    }
    let td: Vec<(f64, f64)> = tr
        .time
        .iter()
        .zip(&tr.position)
        .map(|(&t, &d)| (t, (d - d0) * MM))
        .collect();
    let phase: Vec<(f64, f64)> = tr
        .position
        .iter()
        .zip(&tr.velocity)
        .map(|(&d, &v)| ((d - d0) * MM, v * MM))
        .collect();
    let o = &p.orbit;
    let orbit_run = dea_dynamics::simulate(
        &model,
        &forcing.to_drive(),
        &dea_dynamics::Sampling::Times(
            (0..=200).map(|i| o.period * f64::from(i) / 200.0).collect(),
        ),
        &SimulationOptions {
            initial: Some(o.start),
            solver: ShootingOptions::default().solver,
            ..SimulationOptions::default()
        },
    )
    .map_err(err)?;
    let cycle: Vec<(f64, f64)> = orbit_run
        .position
        .iter()
        .zip(&orbit_run.velocity)
        .map(|(&d, &v)| ((d - d0) * MM, v * MM))
        .collect();
    let section: Vec<(f64, f64)> = p
        .section
        .iter()
        .map(|x| ((x[0] - d0) * MM, x[1] * MM))
        .collect();
    let mut t6c = Table::new(
        "fig6c",
        vec!["kind", "displacement_mm", "velocity_mm_per_s"],
    );
    for &(d, v) in &cycle {
        t6c.push(vec![Cell::Text("limit-cycle".into()), n(d), n(v)]);
    }
    for &(d, v) in &section {
        t6c.push(vec![Cell::Text("poincare".into()), n(d), n(v)]);
    }
    let last = p.distances.last().copied().unwrap_or(f64::NAN);
    Ok(vec![
        Figure {
            id: "6a",
            title: "Fig. 6a: response to Φac = 2 kV at f = 24.1 Hz, ζ = 0.181 N s/m".into(),
            svg: chart("Fig. 6a - displacement against time", "time (s)", "displacement D - D0 (mm)", &[Series::line("model", td)])?,
            tables: vec![t6a],
            paper: "With ζ = 0.181 N s/m the theory matches the measured displacement (no numbers given).".into(),
            model: format!(
                "The steady response oscillates at 2f = 48.2 Hz between {:.4} and {:.4} mm about D0 (amplitude {:.4} mm, mean {:.4} mm).",
                (o.min - d0) * MM, (o.max - d0) * MM, o.amplitude * MM, (o.mean - d0) * MM
            ),
        },
        Figure {
            id: "6b",
            title: "Fig. 6b: phase portrait of the transient from rest".into(),
            svg: chart("Fig. 6b - phase portrait", "displacement D - D0 (mm)", "velocity (mm/s)", &[Series::line("transient from rest at D0", phase)])?,
            tables: vec![],
            paper: "The phase curve starts at the initial position and forms a ring-shaped band.".into(),
            model: "The transient spirals out from rest onto the limit cycle (data in fig6a.csv).".into(),
        },
        Figure {
            id: "6c",
            title: "Fig. 6c: limit cycle and stroboscopic Poincaré section".into(),
            svg: chart("Fig. 6c - limit cycle and Poincaré section", "displacement D - D0 (mm)", "velocity (mm/s)", &[Series::line("limit cycle (shooting)", cycle), Series::marks("Poincaré section, t = k/(2f)", section, Mark::Dot)])?,
            tables: vec![t6c],
            paper: "The limit cycle is a smooth closed curve and the Poincaré map converges to a point on it: the response is periodic.".into(),
            model: format!(
                "Floquet multipliers {:.4} ± {:.4}i (|μ| = {:.4}): stable. After {} periods the section lies {:.1e} (relative) from the shooting fixed point.",
                o.multipliers[0].re, o.multipliers[0].im.abs(), o.multipliers[0].modulus(), p.section.len() - 1, last
            ),
        },
    ])
}

/// Fig. 7a–d: the damping law, the frequency response, the sweep and its spectrum.
pub fn fig7() -> R<Vec<Figure>> {
    let model = paper_model()?
        .with_damping(Damping::paper_eq12())
        .map_err(err)?;
    let law = Damping::paper_eq12();
    // 7a: Eq. 12, and the identification step run on the model's own amplitudes at five
    // frequencies (a round trip: the paper's measured amplitudes are not published).
    let f5 = [21.0, 22.5, 23.5, 24.5, 26.0];
    let shooting = ShootingOptions::default();
    let identify = IdentifyOptions {
        shooting,
        ..IdentifyOptions::default()
    };
    let mut ident = Vec::new();
    for &f in &f5 {
        let m = model
            .with_damping(Damping::Constant(law.at_frequency(f)))
            .map_err(err)?;
        let forcing = SineForcing::new(0.0, 2e3, f).map_err(err)?;
        let amp = periodic_orbit(&m, &forcing, None, &shooting)
            .map_err(err)?
            .amplitude;
        ident.push(identify_damping(&model, &forcing, amp, &identify).map_err(err)?);
    }
    let fit = fit_polynomial(&f5, &ident, 2).map_err(err)?;
    let curve: Vec<(f64, f64)> = (0..=100)
        .map(|i| 15.0 + 0.2 * f64::from(i))
        .map(|f| (f, law.at_frequency(f)))
        .collect();
    let mut t7a = Table::new("fig7a", vec!["frequency_Hz", "zeta_N_s_per_m"]);
    for &(f, z) in &curve {
        t7a.push(vec![n(f), n(z)]);
    }
    let fig_a = Figure {
        id: "7a",
        title: "Fig. 7a: damping coefficient against drive frequency (Eq. 12)".into(),
        svg: chart(
            "Fig. 7a - damping law",
            "drive frequency f (Hz)",
            "ζ (N s/m)",
            &[
                Series::line("Eq. 12", curve),
                Series::marks(
                    "identified from model amplitudes",
                    f5.iter().copied().zip(ident.iter().copied()).collect(),
                    Mark::Square,
                ),
            ],
        )?,
        tables: vec![t7a],
        paper:
            "ζ = 0.1229 f² − 5.7839 f + 68.1729, fitted to amplitudes measured at five frequencies."
                .into(),
        model: format!(
            "Identification round trip: amplitudes computed with Eq. 12 at 21–26 Hz give ζ back, and the quadratic fit of those gives c = [{:.4}, {:.4}, {:.4}] (condition number {:.1e}). Eq. 12 has its minimum, {:.3} N s/m, at {:.2} Hz.",
            fit.coefficients[0],
            fit.coefficients[1],
            fit.coefficients[2],
            fit.condition_number,
            law.at_frequency(5.7839 / (2.0 * 0.1229)),
            5.7839 / (2.0 * 0.1229)
        ),
    };
    // 7b: frequency response with Eq. 12 and with the constant ζ of Fig. 6.
    let freqs: Vec<f64> = (0..=80).map(|i| 15.0 + 0.25 * f64::from(i)).collect();
    let models = [model.clone(), paper_model()?];
    let drive = SineDrive::new(0.0, 2e3).map_err(err)?;
    let rs = frequency_responses(&models, &drive, &freqs, &ResponseOptions::default());
    let r12 = rs[0].as_ref().map_err(err)?;
    let rc = rs[1].as_ref().map_err(err)?;
    let mut t7b = Table::new(
        "fig7b",
        vec!["frequency_Hz", "amplitude_eq12_mm", "amplitude_const_mm"],
    );
    for (a, b) in r12.points.iter().zip(&rc.points) {
        t7b.push(vec![
            n(a.frequency),
            n(a.amplitude * MM),
            n(b.amplitude * MM),
        ]);
    }
    let pts = |r: &FrequencyResponse| {
        r.points
            .iter()
            .map(|p| (p.frequency, p.amplitude * MM))
            .collect::<Vec<_>>()
    };
    let fig_b = Figure {
        id: "7b",
        title: "Fig. 7b: steady-state amplitude against drive frequency, Φac = 2 kV".into(),
        svg: chart(
            "Fig. 7b - frequency response",
            "drive frequency f (Hz)",
            "amplitude (mm)",
            &[
                Series::line("ζ(f) of Eq. 12", pts(r12)),
                Series::line("ζ = 0.181 N s/m", pts(rc)),
                Series::marks(
                    "resonances, refined between grid points",
                    vec![
                        (r12.resonance.frequency, r12.resonance.amplitude * MM),
                        (rc.resonance.frequency, rc.resonance.amplitude * MM),
                    ],
                    Mark::Triangle,
                ),
            ],
        )?,
        tables: vec![t7b],
        paper:
            "The amplitude peaks at a drive frequency of 23.59 Hz, consistent with the experiment."
                .into(),
        model: format!(
            "With Eq. 12 the resonance, refined between grid points, is at {:.3} Hz ({:+.2} % from 23.59 Hz) with amplitude {:.4} mm; with constant ζ = 0.181 N s/m at {:.3} Hz ({:.4} mm).",
            r12.resonance.frequency,
            100.0 * (r12.resonance.frequency / 23.59 - 1.0),
            r12.resonance.amplitude * MM,
            rc.resonance.frequency,
            rc.resonance.amplitude * MM
        ),
    };
    // 7c–d: the sweep.
    let s = swept_sine(
        &model,
        &Sweep::paper(0.0, 2e3).map_err(err)?,
        50.0,
        1e3,
        &SimulationOptions::default(),
    )
    .map_err(err)?;
    let d0 = model.actuator().reference_position();
    let mut t7c = Table::new(
        "fig7c",
        vec!["time_s", "max_displacement_mm", "min_displacement_mm"],
    );
    let (mut hi, mut lo) = (Vec::new(), Vec::new());
    for chunk in (0..s.response.time.len()).collect::<Vec<_>>().chunks(50) {
        let t = s.response.time[chunk[0]];
        let ds = chunk.iter().map(|&i| (s.response.position[i] - d0) * MM);
        let (mn, mx) = ds.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        t7c.push(vec![n(t), n(mx), n(mn)]);
        hi.push((t, mx));
        lo.push((t, mn));
    }
    let fig_c = Figure {
        id: "7c",
        title: "Fig. 7c: response to the swept sine (0.1 Hz + 1 Hz/s, 2 kV, ζ(f) of Eq. 12)".into(),
        svg: chart(
            "Fig. 7c - swept-sine response (envelope over 50 ms)",
            "time (s)",
            "displacement D - D0 (mm)",
            &[Series::line("maximum", hi), Series::line("minimum", lo)],
        )?,
        tables: vec![t7c],
        paper:
            "The measured response peaks at about t = 24.02 s, taken as a drive of about 24.02 Hz."
                .into(),
        model: format!(
            "The simulated response peaks at t = {:.3} s, when the drive is at {:.3} Hz (f = 0.1 + t); see docs/errata.md, E7.",
            s.peak_time, s.peak_drive_frequency
        ),
    };
    let mut t7d = Table::new("fig7d", vec!["frequency_Hz", "magnitude_mm"]);
    let mut spec = Vec::new();
    for (&f, &m) in s.frequencies.iter().zip(&s.magnitudes) {
        if f <= 100.0 {
            t7d.push(vec![n(f), n(m * MM)]);
            spec.push((f, m * MM));
        }
    }
    let fig_d = Figure {
        id: "7d",
        title: "Fig. 7d: amplitude spectrum of the swept response".into(),
        svg: chart(
            "Fig. 7d - FFT of the swept response",
            "frequency (Hz)",
            "|X(f)| (mm)",
            &[Series::line("model", spec)],
        )?,
        tables: vec![t7d],
        paper:
            "The measured spectrum peaks at 47.28 Hz, about twice the drive frequency at the peak."
                .into(),
        model: format!(
            "The simulated spectrum peaks at {:.3} Hz ({:+.2} % from 47.28 Hz); the small-signal natural frequency at D0 is {:.3} Hz.",
            s.spectral_peak,
            100.0 * (s.spectral_peak / 47.28 - 1.0),
            {
                let m = paper_model()?;
                natural_frequency(m.actuator(), m.mass(), 0.0)
                    .map_err(err)?
                    .frequency
            }
        ),
    };
    Ok(vec![fig_a, fig_b, fig_c, fig_d])
}

/// One parameter study of Fig. 8: frequency responses of several models, in parallel.
fn study(
    id: &'static str,
    name: &str,
    unit: &str,
    values: &[f64],
    models: &[Model],
    bias: &[f64],
    paper: &str,
) -> R<Figure> {
    let opts = ResponseOptions::default();
    // Each model's grid is centred on half its natural frequency (the 2f resonance), ± 20 %.
    let results: Vec<Result<FrequencyResponse, String>> = {
        use rayon::prelude::*;
        models
            .par_iter()
            .zip(bias.par_iter())
            .map(|(m, &b)| {
                let fn0 = natural_frequency(m.actuator(), m.mass(), b)
                    .map_err(err)?
                    .frequency;
                let centre = 0.5 * fn0;
                let f: Vec<f64> = (0..=40)
                    .map(|i| centre * (0.8 + 0.01 * f64::from(i)))
                    .collect();
                let drive = SineDrive::new(b, 2e3).map_err(err)?;
                frequency_response(m, &drive, &f, &opts).map_err(err)
            })
            .collect()
    };
    let mut t = Table::new(
        &format!("fig{id}"),
        vec!["parameter", "frequency_Hz", "amplitude_mm"],
    );
    let mut summary = Table::new(
        &format!("fig{id}_resonance"),
        vec!["parameter", "resonance_Hz", "peak_amplitude_mm"],
    );
    let mut series = Vec::new();
    let mut lines = Vec::new();
    for (v, r) in values.iter().zip(&results) {
        let r = r.as_ref().map_err(|e| e.clone())?;
        for p in &r.points {
            t.push(vec![n(*v), n(p.frequency), n(p.amplitude * MM)]);
        }
        summary.push(vec![
            n(*v),
            n(r.resonance.frequency),
            n(r.resonance.amplitude * MM),
        ]);
        series.push(Series::line(
            format!("{name} = {v} {unit}"),
            r.points
                .iter()
                .map(|p| (p.frequency, p.amplitude * MM))
                .collect(),
        ));
        lines.push(format!(
            "{name} = {v} {unit}: {:.3} Hz, {:.4} mm",
            r.resonance.frequency,
            r.resonance.amplitude * MM
        ));
    }
    Ok(Figure {
        id,
        title: format!("Fig. {id}: resonance against {name} (Φac = 2 kV, ζ(f) of Eq. 12)"),
        svg: chart(
            &format!("Fig. {id} - frequency response against {name}"),
            "drive frequency f (Hz)",
            "amplitude (mm)",
            &series,
        )?,
        tables: vec![t, summary],
        paper: paper.into(),
        model: format!(
            "Resonance (refined) and peak amplitude: {}.",
            lines.join("; ")
        ),
    })
}

/// Fig. 8a–d: the parameter studies.
pub fn fig8() -> R<Vec<Figure>> {
    let base = paper_model()?
        .with_damping(Damping::paper_eq12())
        .map_err(err)?;
    let model_of = |edit: &dyn Fn(&mut GeometryParameters)| -> R<Model> {
        Model::new(with_geometry(edit)?, base.mass(), Damping::paper_eq12()).map_err(err)
    };
    let biases = [0.0, 500.0, 1000.0, 1500.0, 2000.0];
    let a = study(
        "8a",
        "Φdc",
        "V",
        &biases,
        &vec![base.clone(); biases.len()],
        &biases,
        "With a larger bias Φdc the resonant frequency falls and the amplitude at resonance rises.",
    )?;
    let l0 = [24.0, 26.0, 28.0, 30.0, 32.0];
    let models: Vec<Model> = l0
        .iter()
        .map(|&l| model_of(&|p| p.support_length = l * 1e-3))
        .collect::<R<_>>()?;
    let b = study(
        "8b",
        "L0",
        "mm",
        &l0,
        &models,
        &[0.0; 5],
        "Both the resonant frequency and the amplitude rise with L0.",
    )?;
    let bb = [30.0, 32.5, 35.0, 37.5, 40.0];
    let models: Vec<Model> = bb
        .iter()
        .map(|&x| model_of(&|p| p.frame_radius = x * 1e-3))
        .collect::<R<_>>()?;
    let c = study(
        "8c",
        "B",
        "mm",
        &bb,
        &models,
        &[0.0; 5],
        "The resonant frequency falls markedly as B grows; the amplitude first rises, then falls.",
    )?;
    let la = [1.3, 1.4, 1.5, 1.6, 1.7];
    let models: Vec<Model> = la
        .iter()
        .map(|&x| model_of(&|p| p.active_prestretch = x))
        .collect::<R<_>>()?;
    let d = study(
        "8d",
        "λa(p)",
        "",
        &la,
        &models,
        &[0.0; 5],
        "Both the resonant frequency and the amplitude rise with λa(p).",
    )?;
    Ok(vec![a, b, c, d])
}
