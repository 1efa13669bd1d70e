//! A membrane scene's films in motion: its actuator, the block's mass and damping, the
//! surrogate of the films' force built (to `solver.surrogate_tolerance`) on the voltages a study
//! drives them to, and what an answer says of that surrogate.

use dea_analysis::AnalysisError;
use dea_analysis::failure::FailureOptions;
use dea_analysis::films::SteadyMembrane;
use dea_dynamics::membrane::{MembraneActuator, MembraneFilms, MembraneOptions};
use dea_dynamics::{Damping, DynamicsError, Model};
use serde_json::{Value, json};

use crate::SceneError;
use crate::scene::{FilmShape, Scene};

/// The membrane surrogate an answer's force came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurrogateUsed {
    /// The tolerance asked for.
    pub tolerance: f64,
    /// Its error at points it was not built from, relative to the largest pull.
    pub error: f64,
    /// Its orders: the active film's in D and Φ², the passive film's in D.
    pub orders: (usize, usize, usize),
}

impl SurrogateUsed {
    /// The summary's fields: `"shape": "membrane"` and `"force"`, added to `v`.
    pub(crate) fn add_to(&self, v: &mut Value) {
        v["shape"] = json!("membrane");
        v["force"] = json!({
            "method": "surrogate",
            "tolerance": self.tolerance,
            "error": self.error,
            "orders": [self.orders.0, self.orders.1, self.orders.2],
        });
    }
}

/// A scene's films in motion, of either shape: the cone's model, or the membrane's actuator
/// with its block (its surrogate built where a study knows its voltages).
#[derive(Debug, Clone)]
pub(crate) enum Motion {
    /// The paper's cones.
    Cone(Box<Model>),
    /// The membranes.
    Membrane(MembraneMotion),
}

impl Motion {
    /// The scene's, each refused by its key.
    pub(crate) fn of(scene: &Scene) -> Result<Self, SceneError> {
        Ok(match scene.shape() {
            FilmShape::Cone => Motion::Cone(Box::new(scene.model()?)),
            FilmShape::Membrane => Motion::Membrane(MembraneMotion::of(scene)?),
        })
    }
}

/// A membrane scene's actuator with its block's mass and damping; the surrogate is built
/// where a study knows its voltages.
#[derive(Debug, Clone)]
pub(crate) struct MembraneMotion {
    actuator: Box<MembraneActuator>,
    mass: f64,
    damping: Damping,
    tolerance: f64,
}

impl MembraneMotion {
    /// The scene's, each refused by its key.
    pub(crate) fn of(scene: &Scene) -> Result<Self, SceneError> {
        Ok(Self {
            actuator: Box::new(scene.membrane_actuator()?),
            mass: scene.mass("a dynamic analysis needs the block mass")?,
            damping: scene.damping()?,
            tolerance: scene.surrogate_tolerance()?,
        })
    }

    /// The model of the motion, its surrogate on |Φ| up to `max_voltage` (V, at least 1 V).
    pub(crate) fn model(
        &self,
        max_voltage: f64,
    ) -> Result<(Model<MembraneFilms>, SurrogateUsed), AnalysisError> {
        let films = MembraneFilms::new(
            *self.actuator,
            max_voltage.abs().max(1.0),
            self.tolerance,
            MembraneOptions::default(),
        )
        .map_err(DynamicsError::from)
        .map_err(AnalysisError::from)?;
        let used = SurrogateUsed {
            tolerance: self.tolerance,
            error: films.surrogate().error(),
            orders: films.surrogate().orders(),
        };
        let model =
            Model::new(films, self.mass, self.damping.clone()).map_err(AnalysisError::from)?;
        Ok((model, used))
    }

    /// [`MembraneMotion::model`] with the films' static failure, what the steady states check
    /// a drive against (one walk of direct solves).
    pub(crate) fn steady_model(
        &self,
        max_voltage: f64,
    ) -> Result<(Model<SteadyMembrane>, SurrogateUsed), AnalysisError> {
        let (model, used) = self.model(max_voltage)?;
        let films = SteadyMembrane::new(model.films().clone(), &FailureOptions::default())?;
        let model =
            Model::new(films, self.mass, self.damping.clone()).map_err(AnalysisError::from)?;
        Ok((model, used))
    }
}
