//! The series a chart is drawn from: axes of key paths in display units, lines over a map,
//! failure-mode marks, the answered points of a list.

use dea_analysis::failure::{Failure, FailureMode};
use dea_analysis::maps::Grid;

use super::{KV, MM};
use crate::answer::{Answer, Map};
use crate::plot::{Mark, Series};

/// How a key path is shown on an axis: its label and the factor from SI.
#[must_use]
pub fn axis_of(key: &str) -> (String, f64) {
    let field = key.rsplit('.').next().unwrap_or(key).replace('_', " ");
    match key {
        "actuator.block_radius"
        | "actuator.frame_radius"
        | "actuator.support_length"
        | "actuator.thickness" => (format!("{field} (mm)"), MM),
        "actuator.mass" => (format!("{field} (g)"), 1e3),
        "material.shear_modulus" => (format!("{field} (kPa)"), 1e-3),
        "material.breakdown_strength" => (format!("{field} (MV/m)"), 1e-6),
        "drive.bias" | "drive.amplitude" => (format!("{field} (kV)"), KV),
        "drive.frequency" => (format!("{field} (Hz)"), 1.0),
        "damping.coefficient" => (format!("{field} (N s/m)"), 1.0),
        _ => (key.to_string(), 1.0),
    }
}

/// The most rows or columns of a map a chart marks, and the most lines and points per line it
/// draws: a larger map is drawn from evenly spaced rows and columns (its table keeps every
/// cell), so that a 1000 × 1000 map makes a chart a browser opens.
const CHART_CELLS: usize = 200;
const CHART_LINES: usize = 12;

/// Every `stride`-th index of `n` so that at most `most` remain, the last always kept.
fn spaced(n: usize, most: usize) -> Vec<usize> {
    if n <= most {
        return (0..n).collect();
    }
    let step = n.div_ceil(most - 1);
    let mut v: Vec<usize> = (0..n).step_by(step).collect();
    if v.last() != Some(&(n - 1)) {
        v.push(n - 1);
    }
    v
}

/// The first failure mode of each cell of a map, as marks over its (row, column) axes scaled by
/// `x_unit` and `y_unit`: squares for loss of tension, triangles for breakdown, dots for pull-in
/// or none (a series drawn only where there are such cells). Cells without an answer are left
/// out; of a map larger than 200 × 200, evenly spaced rows and columns are marked.
#[must_use]
pub fn failure_modes(grid: &Grid<Answer<Failure>>, x_unit: f64, y_unit: f64) -> Vec<Series> {
    let rows = spaced(grid.rows().len(), CHART_CELLS);
    let columns = spaced(grid.columns().len(), CHART_CELLS);
    let shown =
        |i: usize, j: usize| rows.binary_search(&i).is_ok() && columns.binary_search(&j).is_ok();
    let pick = |keep: &dyn Fn(FailureMode) -> bool| -> Vec<(f64, f64)> {
        grid.iter()
            .filter(|((i, j), _)| shown(*i, *j))
            .filter_map(|((i, j), f)| {
                let f = f.as_ref().ok()?;
                keep(f.mode).then(|| (grid.rows()[i] * x_unit, grid.columns()[j] * y_unit))
            })
            .collect()
    };
    let mut s = vec![
        Series::marks(
            "loss of tension",
            pick(&|m| m == FailureMode::LossOfTension),
            Mark::Square,
        ),
        Series::marks(
            "electrical breakdown",
            pick(&|m| m == FailureMode::ElectricalBreakdown),
            Mark::Triangle,
        ),
    ];
    let other = pick(&|m| matches!(m, FailureMode::PullIn | FailureMode::None));
    if !other.is_empty() {
        s.push(Series::marks("pull-in or none", other, Mark::Dot));
    }
    s
}

pub(crate) fn ok_points<T>(
    points: &[(f64, Answer<T>)],
    f: impl Fn(f64, &T) -> (f64, f64),
) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter_map(|(x, a)| a.as_ref().ok().map(|a| f(*x, a)))
        .collect()
}

/// One line per column of a map, over its rows (of a map with more than 12 columns, 12 evenly
/// spaced ones; of more than 200 rows, 200 evenly spaced ones).
pub(crate) fn lines<T>(map: &Map<T>, value: impl Fn(&T) -> Option<f64>) -> Vec<Series> {
    let (_, xu) = axis_of(&map.x_key);
    let (y, yu) = axis_of(&map.y_key);
    let rows = spaced(map.grid.rows().len(), CHART_CELLS);
    spaced(map.grid.columns().len(), CHART_LINES)
        .into_iter()
        .map(|j| {
            let column: Vec<&Answer<T>> = map.grid.column(j).collect();
            let pts = rows
                .iter()
                .filter_map(|&i| {
                    let x = map.grid.rows()[i];
                    Some((x * xu, value(column[i].as_ref().ok()?)?))
                })
                .collect();
            Series::line(
                format!(
                    "{y} = {}",
                    crate::tables::number(map.grid.columns()[j] * yu)
                ),
                pts,
            )
        })
        .collect()
}
