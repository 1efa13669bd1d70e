//! A frequency response point by point, shared by the `frequency-response` and
//! `resonance-study` kinds: computed through folds, its table rows (with the accuracy's
//! columns where the points were found to a tolerance), its chart series and its summary.

use dea_analysis::AnalysisError;
use dea_analysis::films::SteadyFilms;
use dea_analysis::forcing::SineDrive;
use dea_analysis::linear::natural_frequency;
use dea_analysis::response::{Resonance, ResponseOptions, ResponsePoint};
use dea_analysis::traced::response_through_folds;
use dea_dynamics::{Model, RunStats, SineVoltages};
use serde_json::{Value, json};

use super::Tick;
use super::drive::{amplitude, bias};
use super::frequencies::FrequencyPlan;
use super::membrane::{MembraneMotion, SurrogateUsed};
use crate::answer::{Answer, PointError};
use crate::charts::MM;
use crate::plot::{Mark, Series};
use crate::scene::{FilmShape, Scene};
use crate::summary::{count_err, failed};
use crate::tables::{Table, cells, number, status};

/// A frequency response, point by point.
#[derive(Debug, Clone)]
pub struct ResponseCurve {
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// Each grid frequency (Hz) with its steady state, or why there is none.
    pub points: Vec<(f64, Answer<ResponsePoint>)>,
    /// The resonance of the points with a steady state (refined between grid points where
    /// its neighbours have one), if any point has.
    pub resonance: Option<Resonance>,
    /// The cost.
    pub stats: RunStats,
    /// On a membrane scene, the surrogate the force came from.
    pub surrogate: Option<SurrogateUsed>,
}

/// The frequency response of `model` under `drive` at `frequencies`, point by point: the
/// library reports each frequency without a steady state (and why) instead of aborting.
pub(crate) fn curve<F: SteadyFilms>(
    model: &Model<F>,
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ResponseOptions,
    tick: Tick<'_>,
) -> Answer<ResponseCurve> {
    let r = response_through_folds(model, drive, frequencies, options, &mut |_, _| tick(1));
    let (points, failures, resonance, stats) = match r {
        Ok(r) => (r.points, r.failures, Some(r.resonance), r.stats),
        Err(AnalysisError::NoSteadyState { failures }) => {
            (Vec::new(), failures, None, RunStats::default())
        }
        Err(e) => return Err(e.into()),
    };
    let mut all: Vec<(f64, Answer<ResponsePoint>)> = points
        .into_iter()
        .map(|p| (p.frequency, Ok(p)))
        .chain(failures.into_iter().map(|p| {
            (
                p.frequency,
                Err(PointError::NoSteadyState(Box::new(p.failure))),
            )
        }))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(ResponseCurve {
        bias: drive.bias(),
        amplitude: drive.amplitude(),
        points: all,
        resonance,
        stats,
        surrogate: None,
    })
}

/// The grid of a frequency plan for `model` at `bias`: relative frequencies are multiples of
/// its small-signal natural frequency there.
pub(crate) fn grid<F: SteadyFilms>(
    plan: &FrequencyPlan,
    model: &Model<F>,
    bias: f64,
) -> Answer<Vec<f64>> {
    plan.grid(|| Ok(natural_frequency(&model.oscillator(), bias)?.frequency))
}

/// The frequency response of the scene's model under its drive, over the plan's grid.
pub(crate) fn curve_of(
    scene: &Scene,
    plan: &FrequencyPlan,
    options: &ResponseOptions,
    tick: Tick<'_>,
) -> Answer<ResponseCurve> {
    let b = bias(scene);
    let drive = SineDrive::new(SineVoltages {
        bias: b,
        amplitude: amplitude(scene, "")?,
    })?;
    match scene.shape() {
        FilmShape::Cone => {
            let model = scene.model()?;
            let f = grid(plan, &model, b)?;
            curve(&model, &drive, &f, options, tick)
        }
        FilmShape::Membrane => {
            let (model, used) = MembraneMotion::of(scene)?.steady_model(drive.peak_voltage())?;
            let f = grid(plan, &model, b)?;
            let mut c = curve(&model, &drive, &f, options, tick)?;
            c.surrogate = Some(used);
            Ok(c)
        }
    }
}

/// Whether any point of the curves was found to a tolerance (the table then has the columns).
pub(crate) fn to_tolerance<'c>(mut curves: impl Iterator<Item = &'c ResponseCurve>) -> bool {
    let accurate = |c: &ResponseCurve| {
        c.points
            .iter()
            .any(|(_, p)| p.as_ref().is_ok_and(|p| p.accuracy.is_some()))
    };
    curves.any(accurate)
}

/// The columns of a response table: the swept key's, if any, then the point's, with the
/// accuracy's where the points were found to a tolerance.
pub(crate) fn response_header(key: Option<&str>, accurate: bool) -> Vec<&str> {
    let mut h: Vec<&str> = key.into_iter().collect();
    h.extend(["frequency", "amplitude", "mean", "stable"]);
    if accurate {
        h.extend(["error_estimate", "method"]);
    }
    h.push("status");
    h
}

pub(crate) fn response_rows(t: &mut Table, value: Option<f64>, c: &ResponseCurve, accurate: bool) {
    for (f, p) in &c.points {
        let mut row: Vec<String> = value.map(number).into_iter().collect();
        row.push(number(*f));
        row.extend(cells(p, 3, |p| {
            vec![number(p.amplitude), number(p.mean), p.stable.to_string()]
        }));
        if accurate {
            row.extend(cells(p, 2, |p| match p.accuracy {
                Some(a) => vec![number(a.error_estimate), a.chosen.label()],
                None => vec![String::new(); 2],
            }));
        }
        row.push(status(p));
        t.rows.push(row);
    }
}

/// A chart line's points.
type Line = Vec<(f64, f64)>;

/// The stable orbits of a response as lines, split where a frequency carries two of them
/// (a folded curve). Each frequency's stable orbits continue the lines that the frequency
/// before it extended, each the line whose last amplitude is nearest; an orbit left over
/// starts a line, and a line that a frequency does not extend ends (so the lower branch ends
/// at its fold instead of reaching across to where the upper one comes down).
// The orbits of one grid frequency carry it exactly.
#[allow(clippy::float_cmp)]
fn stable_lines(c: &ResponseCurve) -> Vec<Line> {
    let stable: Vec<(f64, f64)> = c
        .points
        .iter()
        .filter_map(|(f, p)| {
            let p = p.as_ref().ok().filter(|p| p.stable)?;
            Some((*f, p.amplitude * MM))
        })
        .collect();
    let mut lines: Vec<Line> = Vec::new();
    let mut alive: Vec<usize> = Vec::new();
    let mut i = 0;
    while i < stable.len() {
        let f = stable[i].0;
        let n = stable[i..].iter().take_while(|p| p.0 == f).count();
        let mut extended = Vec::with_capacity(n);
        for &point in &stable[i..i + n] {
            let nearest = alive
                .iter()
                .copied()
                .filter(|l| !extended.contains(l))
                .min_by(|&a, &b| {
                    let gap = |l: usize| (lines[l][lines[l].len() - 1].1 - point.1).abs();
                    gap(a).total_cmp(&gap(b))
                });
            let line = nearest.unwrap_or_else(|| {
                lines.push(Vec::new());
                lines.len() - 1
            });
            lines[line].push(point);
            extended.push(line);
        }
        alive = extended;
        i += n;
    }
    lines
}

/// A response's chart: its stable lines, its unstable orbits and its resonance.
pub(crate) fn response_series(c: &ResponseCurve) -> Vec<Series> {
    let unstable: Vec<(f64, f64)> = c
        .points
        .iter()
        .filter_map(|(f, p)| {
            p.as_ref()
                .ok()
                .filter(|p| !p.stable)
                .map(|p| (*f, p.amplitude * MM))
        })
        .collect();
    let mut lines = stable_lines(c).into_iter();
    let mut s = vec![Series::line(
        "steady amplitude",
        lines.next().unwrap_or_default(),
    )];
    for (k, line) in lines.enumerate() {
        s.push(Series::line(format!("stable branch {}", k + 2), line));
    }
    if !unstable.is_empty() {
        // Solid where stable, dashed where not (the middle of a fold); a lone unstable orbit
        // as a dot.
        let mark = if unstable.len() > 1 {
            Mark::Dashed
        } else {
            Mark::Dot
        };
        s.push(Series::marks("unstable", unstable, mark));
    }
    if let Some(r) = c.resonance {
        s.push(Series::marks(
            "resonance",
            vec![(r.frequency, r.amplitude * MM)],
            Mark::Triangle,
        ));
    }
    s
}

/// A response's resonance and how many points had no answer, for a summary.
pub(crate) fn resonance_json(c: &ResponseCurve) -> Value {
    let (bad, n) = count_err(c.points.iter().map(|p| &p.1));
    let mut v = json!({
        "bias": c.bias,
        "amplitude": c.amplitude,
        "resonance": c.resonance.map(|r| json!({
            "frequency": r.frequency, "amplitude": r.amplitude, "bracketed": r.bracketed })),
        "points": failed(bad, n),
    });
    if let Some(s) = c.surrogate {
        s.add_to(&mut v);
    }
    v
}
