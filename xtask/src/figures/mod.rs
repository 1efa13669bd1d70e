//! The paper's model figures, each in four steps that live in their own modules: computing
//! its data from the shipped scene ([`compute`]), tabulating it as CSV ([`tables`]), drawing
//! it as SVG ([`charts`]), and setting the model's numbers beside the paper's statements
//! ([`text`]). This module assembles them.

mod charts;
mod compute;
mod tables;
mod text;

pub use compute::{paper_scene, synthetic_amplitudes};

use dea_analysis::AnalysisError;
use dea_analysis::maps::Grid;
use dea_dynamics::DynamicsError;
use dea_geometry::GeometryError;
use dea_scene::Scene;
use dea_scene::engine::{Answer, PointError};
use thiserror::Error;

use text::Prose;

/// What can go wrong while reproducing a figure.
#[derive(Debug, Error)]
pub enum FigureError {
    /// The shipped scene cannot be read.
    #[error("{path}: {message}")]
    Scene {
        /// The scene's path.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// An analysis failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// A point of a study has no answer.
    #[error(transparent)]
    Point(#[from] PointError),
    /// A study gave no result.
    #[error("{0}")]
    Study(String),
    /// The model or a fit failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A design of a figure is invalid.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A chart could not be drawn.
    #[error("chart: {0}")]
    Chart(#[from] dea_scene::plot::DrawError),
    /// A result the figure needs is missing.
    #[error("missing {0}")]
    Missing(&'static str),
}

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

/// The cell (i, j) of a map, or the error there.
fn cell<T>(grid: &Grid<Answer<T>>, i: usize, j: usize) -> Result<&T, FigureError> {
    grid.get(i, j)
        .ok_or(FigureError::Missing("a cell of a map"))?
        .as_ref()
        .map_err(|e| FigureError::Point(e.clone()))
}

const MM: f64 = 1e3;
const KV: f64 = 1e-3;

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

fn figure(id: &'static str, svg: String, tables: Vec<Table>, prose: Prose) -> Figure {
    Figure {
        id,
        title: prose.title,
        svg,
        tables,
        paper: prose.paper,
        model: prose.model,
    }
}

type R<T> = Result<T, FigureError>;

/// A group of figures computed together, with its name in the report.
pub type Group = (&'static str, fn(&Scene) -> R<Vec<Figure>>);

/// Every group, in the paper's order.
pub fn groups() -> Vec<Group> {
    vec![
        ("Fig. 3b", fig3),
        ("Fig. 4", fig4),
        ("Fig. 5", fig5),
        ("Fig. 6", fig6),
        ("Fig. 7", fig7),
        ("Fig. 8", fig8),
        ("Envelope", envelope),
    ]
}

fn fig3(scene: &Scene) -> R<Vec<Figure>> {
    let d = compute::fig3b(scene)?;
    Ok(vec![figure(
        "3b",
        charts::fig3b(&d)?,
        vec![tables::fig3b(&d)],
        text::fig3b(&d),
    )])
}

fn fig4(scene: &Scene) -> R<Vec<Figure>> {
    let d = compute::fig4(scene)?;
    Ok(vec![
        figure(
            "4a",
            charts::fig4a(&d)?,
            vec![tables::fig4a(&d)?],
            text::fig4a(&d),
        ),
        figure(
            "4b",
            charts::fig4b(&d)?,
            vec![tables::fig4b(&d)?],
            text::fig4b(&d),
        ),
    ])
}

fn fig5(scene: &Scene) -> R<Vec<Figure>> {
    let d = compute::fig5(scene)?;
    Ok(vec![
        figure(
            "5a",
            charts::fig5a(&d)?,
            vec![tables::fig5_frame_support(&d)?],
            text::fig5a(&d),
        ),
        figure(
            "5b",
            charts::fig5b(&d)?,
            vec![tables::fig5_prestretch(&d)?],
            text::fig5b(&d),
        ),
        figure("5c", charts::fig5c(&d)?, vec![], text::fig5c(&d)),
        figure(
            "5c-displacement",
            charts::fig5c_displacement(&d)?,
            vec![],
            text::fig5c_displacement(),
        ),
        figure("5d", charts::fig5d(&d)?, vec![], text::fig5d(&d)),
    ])
}

fn fig6(scene: &Scene) -> R<Vec<Figure>> {
    let d = compute::fig6(scene)?;
    Ok(vec![
        figure(
            "6a",
            charts::fig6a(&d)?,
            vec![tables::fig6a(&d)],
            text::fig6a(&d),
        ),
        figure("6b", charts::fig6b(&d)?, vec![], text::fig6b()),
        figure(
            "6c",
            charts::fig6c(&d)?,
            vec![tables::fig6c(&d)],
            text::fig6c(&d),
        ),
    ])
}

fn fig7(scene: &Scene) -> R<Vec<Figure>> {
    let d = compute::fig7(scene)?;
    Ok(vec![
        figure(
            "7a",
            charts::fig7a(&d)?,
            vec![tables::fig7a(&d)],
            text::fig7a(&d),
        ),
        figure(
            "7b",
            charts::fig7b(&d)?,
            vec![tables::fig7b(&d)],
            text::fig7b(&d),
        ),
        figure(
            "7c",
            charts::fig7c(&d)?,
            vec![tables::fig7c(&d)],
            text::fig7c(&d),
        ),
        figure(
            "7d",
            charts::fig7d(&d)?,
            vec![tables::fig7d(&d)],
            text::fig7d(&d),
        ),
    ])
}

fn envelope(scene: &Scene) -> R<Vec<Figure>> {
    let d = compute::envelopes(scene)?;
    Ok(vec![figure(
        "envelope",
        charts::envelope(&d)?,
        vec![tables::envelope(&d)],
        text::envelope(&d),
    )])
}

fn fig8(scene: &Scene) -> R<Vec<Figure>> {
    compute::fig8(scene)?
        .iter()
        .map(|s| {
            Ok(figure(
                s.id,
                charts::study(s)?,
                tables::study(s).into(),
                text::study(s),
            ))
        })
        .collect()
}
