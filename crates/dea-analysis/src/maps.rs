//! Design maps: a grid of geometries over two parameters, analysed in parallel on every core
//! (rayon), with results in the grid's order and identical to a serial run (each design is
//! independent). A [`Grid`] carries its two axes and gives its cells by row and column, so no
//! caller computes a flat index.

use dea_dynamics::Actuator;
use dea_geometry::{Geometry, GeometryParameters};
use dea_material::Material;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;

/// Values over a two-parameter grid: one per (row, column), with the axis values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid<T> {
    rows: Vec<f64>,
    columns: Vec<f64>,
    /// Row-major: row i holds `cells[i * columns.len()..(i + 1) * columns.len()]`.
    cells: Vec<T>,
}

impl<T> Grid<T> {
    /// The grid whose cell (i, j) is `cell(rows[i], columns[j])`.
    pub fn from_fn(rows: &[f64], columns: &[f64], mut cell: impl FnMut(f64, f64) -> T) -> Self {
        let cells = rows
            .iter()
            .flat_map(|&r| columns.iter().map(move |&c| (r, c)))
            .map(|(r, c)| cell(r, c))
            .collect();
        Self {
            rows: rows.to_vec(),
            columns: columns.to_vec(),
            cells,
        }
    }

    /// The row axis values.
    #[must_use]
    pub fn rows(&self) -> &[f64] {
        &self.rows
    }

    /// The column axis values.
    #[must_use]
    pub fn columns(&self) -> &[f64] {
        &self.columns
    }

    /// The cell at row i, column j, if both are in range.
    #[must_use]
    pub fn get(&self, row: usize, column: usize) -> Option<&T> {
        if row < self.rows.len() && column < self.columns.len() {
            self.cells.get(row * self.columns.len() + column)
        } else {
            None
        }
    }

    /// Row i's cells, in column order (empty past the last row).
    #[must_use]
    pub fn row(&self, row: usize) -> &[T] {
        let n = self.columns.len();
        self.cells.get(row * n..(row + 1) * n).unwrap_or(&[])
    }

    /// Column j's cells, in row order.
    pub fn column(&self, column: usize) -> impl Iterator<Item = &T> {
        (0..self.rows.len()).filter_map(move |i| self.get(i, column))
    }

    /// Every cell with its (row, column) index, row-major.
    pub fn iter(&self) -> impl Iterator<Item = ((usize, usize), &T)> {
        let n = self.columns.len().max(1);
        self.cells
            .iter()
            .enumerate()
            .map(move |(k, c)| ((k / n, k % n), c))
    }

    /// The same grid with each cell mapped.
    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> Grid<U> {
        Grid {
            rows: self.rows.clone(),
            columns: self.columns.clone(),
            cells: self.cells.iter().map(f).collect(),
        }
    }
}

impl<T: Sync> Grid<T> {
    /// The same grid with each cell mapped in parallel, given its (row, column) index; the
    /// result is identical to a serial map.
    pub fn par_map<U: Send>(&self, f: impl Fn((usize, usize), &T) -> U + Sync) -> Grid<U> {
        let n = self.columns.len().max(1);
        Grid {
            rows: self.rows.clone(),
            columns: self.columns.clone(),
            cells: self
                .cells
                .par_iter()
                .enumerate()
                .map(|(k, c)| f((k / n, k % n), c))
                .collect(),
        }
    }
}

/// The geometries of `base` with frame radius B (rows) and support length L0 (columns) taken
/// from the two lists. Invalid combinations (B ≤ A, say) stay in the grid as errors.
///
/// # Example
/// ```
/// use dea_analysis::maps::frame_support_grid;
/// use dea_geometry::Geometry;
/// let g = frame_support_grid(&Geometry::paper(), &[0.01, 0.035], &[0.02, 0.028, 0.04]);
/// assert_eq!(g.columns().len(), 3);
/// // B = 10 mm is smaller than the 15 mm block: that row is errors.
/// assert!(g.row(0).iter().all(Result::is_err));
/// assert_eq!(g.get(1, 1).unwrap().as_ref().unwrap(), &Geometry::paper());
/// ```
#[must_use]
pub fn frame_support_grid(
    base: &Geometry,
    frame_radii: &[f64],
    support_lengths: &[f64],
) -> Grid<Result<Geometry, AnalysisError>> {
    grid(base, frame_radii, support_lengths, |p, b, l| {
        p.frame_radius = b;
        p.support_length = l;
    })
}

/// The geometries of `base` with the active (rows) and passive (columns) pre-stretches taken
/// from the two lists.
///
/// # Example
/// ```
/// use dea_analysis::maps::prestretch_grid;
/// use dea_geometry::Geometry;
/// let g = prestretch_grid(&Geometry::paper(), &[1.0, 2.0], &[0.5, 1.5]);
/// // A pre-stretch below 1 is an invalid design, kept in its cell.
/// assert!(g.get(0, 0).unwrap().is_err());
/// assert_eq!(g.get(1, 1).unwrap().as_ref().unwrap().active_prestretch(), 2.0);
/// ```
#[must_use]
pub fn prestretch_grid(
    base: &Geometry,
    active: &[f64],
    passive: &[f64],
) -> Grid<Result<Geometry, AnalysisError>> {
    grid(base, active, passive, |p, a, b| {
        p.active_prestretch = a;
        p.passive_prestretch = b;
    })
}

fn grid(
    base: &Geometry,
    rows: &[f64],
    cols: &[f64],
    set: impl Fn(&mut GeometryParameters, f64, f64),
) -> Grid<Result<Geometry, AnalysisError>> {
    Grid::from_fn(rows, cols, |r, c| {
        let mut p: GeometryParameters = (*base).into();
        set(&mut p, r, c);
        Ok(Geometry::new(p)?)
    })
}

/// Runs `analysis` on each design (geometry + `material`) in parallel. A design that cannot be
/// built or analysed gives its error in its place, wrapped with its row and column.
///
/// # Example
/// ```
/// use dea_analysis::maps::{frame_support_grid, map_designs};
/// use dea_analysis::AnalysisError;
/// use dea_geometry::Geometry;
/// use dea_material::Material;
/// let designs = frame_support_grid(&Geometry::paper(), &[0.01, 0.03, 0.04], &[0.028]);
/// let d0 = map_designs(&designs, &Material::oppo_band_8003(), |a| Ok(a.reference_position()));
/// assert!(matches!(d0.get(0, 0), Some(Err(AnalysisError::InvalidDesign { row: 0, column: 0, .. }))));
/// // Equal films rest half way whatever the frame radius.
/// assert!(d0.column(0).skip(1).all(|d| (d.as_ref().unwrap() / 0.014 - 1.0).abs() < 1e-12));
/// ```
pub fn map_designs<T: Send>(
    designs: &Grid<Result<Geometry, AnalysisError>>,
    material: &Material,
    analysis: impl Fn(&Actuator) -> Result<T, AnalysisError> + Sync,
) -> Grid<Result<T, AnalysisError>> {
    designs.par_map(|(row, column), g| {
        let wrap = |e: AnalysisError| AnalysisError::InvalidDesign {
            row,
            column,
            source: Box::new(e),
        };
        let g = g.clone().map_err(wrap)?;
        let a = Actuator::new(g, *material).map_err(|e| wrap(e.into()))?;
        analysis(&a).map_err(wrap)
    })
}
