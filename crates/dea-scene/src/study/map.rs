//! A map over two key paths, shared by the `design-map` and `failure-map` kinds: the axes
//! checked (keys that exist, distinct, at most `MAX_MAP_CELLS` cells) and each cell's design
//! computed alone, in parallel.

use dea_analysis::maps::Grid;
use dea_dynamics::Actuator;

use super::Axis;
use super::Tick;
use super::limits::{MAX_MAP_CELLS, axis, with_value};
use crate::SceneError;
use crate::answer::{Answer, Map};
use crate::scene::Scene;

/// A map's axes, checked, over the scene.
#[derive(Debug, Clone)]
pub(crate) struct MapPlan {
    scene: Box<Scene>,
    x: (String, Vec<f64>),
    y: (String, Vec<f64>),
}

impl MapPlan {
    /// Checks the axes `x` and `y` of `scene`, and that the base design itself is valid (a
    /// cell may not be).
    pub(crate) fn new(scene: &Scene, x: &Axis, y: &Axis) -> Result<Self, SceneError> {
        let xs = axis(scene, &x.key, &x.values, "x.key", "x.values")?;
        let ys = axis(scene, &y.key, &y.values, "y.key", "y.values")?;
        if x.key == y.key {
            return Err(SceneError::invalid(
                "y.key",
                format!("{:?}", y.key),
                "a key other than x.key",
            ));
        }
        let cells = xs.len() * ys.len();
        if cells > MAX_MAP_CELLS {
            return Err(SceneError::invalid(
                "y.values",
                format!("({} × {} = {cells} cells)", xs.len(), ys.len()),
                format!("a map of at most {MAX_MAP_CELLS} cells"),
            ));
        }
        scene.actuator()?;
        Ok(Self {
            scene: Box::new(scene.clone()),
            x: (x.key.clone(), xs),
            y: (y.key.clone(), ys),
        })
    }

    /// How many cells.
    pub(crate) fn size(&self) -> usize {
        self.x.1.len() * self.y.1.len()
    }

    /// `answer` of each cell's actuator, in parallel.
    pub(crate) fn run<T: Send>(
        &self,
        answer: impl Fn(&Actuator) -> Answer<T> + Sync,
        tick: Tick<'_>,
    ) -> Map<T> {
        let designs = Grid::from_fn(&self.x.1, &self.y.1, |a, b| (a, b));
        let cell = |&(a, b): &(f64, f64)| -> Answer<Actuator> {
            let s = with_value(&self.scene, &self.x.0, a)?;
            Ok(with_value(&s, &self.y.0, b)?.actuator()?)
        };
        Map {
            x_key: self.x.0.clone(),
            y_key: self.y.0.clone(),
            grid: designs.par_map(|_, c| {
                let r = cell(c).and_then(|a| answer(&a));
                tick(1);
                r
            }),
        }
    }
}
