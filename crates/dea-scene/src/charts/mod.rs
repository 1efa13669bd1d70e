//! A study's results as SVG charts, in the units a designer reads (mm, kV, Hz): the charts of
//! docs/figures.md, for any design.

use crate::plot::{DrawError, Series, chart};

mod series;

pub use series::{axis_of, failure_modes};
pub(crate) use series::{lines, ok_points};

pub(crate) const MM: f64 = 1e3;
pub(crate) const KV: f64 = 1e-3;

/// One chart: the stem of its file, its title, and the SVG text.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// The file stem.
    pub name: String,
    /// The title.
    pub title: String,
    /// The SVG document.
    pub svg: String,
}

/// A chart of a study that could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("chart {chart}: {source}")]
pub struct ChartError {
    /// The chart's name (the study's, with its suffix).
    pub chart: String,
    /// Why plotters could not draw it.
    pub source: DrawError,
}

/// The charts of one study as they are drawn, each named after the study.
pub(crate) struct Charts<'a> {
    name: &'a str,
    out: Vec<Chart>,
}

impl<'a> Charts<'a> {
    /// No charts yet, of the study `name`.
    pub(crate) fn new(name: &'a str) -> Self {
        Self {
            name,
            out: Vec::new(),
        }
    }

    /// The study's name.
    pub(crate) fn name(&self) -> &'a str {
        self.name
    }

    /// Draws the chart `NAME{suffix}` with `title`, axes labelled `x` and `y`, and `series`.
    pub(crate) fn add(
        &mut self,
        suffix: &str,
        title: String,
        x: &str,
        y: &str,
        series: Vec<Series>,
    ) -> Result<(), ChartError> {
        let chart_name = format!("{}{suffix}", self.name);
        let svg = chart(&title, x, y, &series).map_err(|source| ChartError {
            chart: chart_name.clone(),
            source,
        })?;
        self.out.push(Chart {
            name: chart_name,
            title,
            svg,
        });
        Ok(())
    }

    /// The charts drawn.
    pub(crate) fn into_charts(self) -> Vec<Chart> {
        self.out
    }
}
