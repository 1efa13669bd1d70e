//! A scene's driving circuit (`[circuit]`): read, checked, and the model it drives.

use dea_dynamics::{Circuit, Model};

use super::{FilmShape, Scene};
use crate::SceneError;
use crate::error::dynamics_error;

/// What a scene with a `[circuit]` answers so far, as the refusal of everything else says it.
pub(crate) const CIRCUIT_ANSWERS: &str = "absent for this analysis: a driving circuit (the film's voltage as a state) is served by dea simulate, dea characterise, dea response (by shooting) and the transient and characterisation studies so far (issue 34)";

impl Scene {
    /// The driving circuit of `[circuit]`, if any: `series_resistance` required, each value
    /// finite and positive; the cone's elastic films only.
    pub fn circuit(&self) -> Result<Option<Circuit>, SceneError> {
        let Some(t) = self.circuit else {
            return Ok(None);
        };
        let rs = t.series_resistance.ok_or_else(|| {
            SceneError::missing(
                "circuit.series_resistance",
                "a [circuit] needs its series_resistance (ohm)",
            )
        })?;
        let circuit =
            Circuit::new(rs, t.leakage_resistance, t.current_limit).map_err(dynamics_error)?;
        if self.actuator.shape == FilmShape::Membrane {
            return Err(SceneError::invalid(
                "actuator.shape",
                "\"membrane\"",
                "\"cone\" with a [circuit]: the membrane's films in motion (their surrogate) have no capacitance yet (issue 34)",
            ));
        }
        self.elastic_only("a driving circuit")?;
        Ok(Some(circuit))
    }

    /// The model of a scene with a `[circuit]`, and its circuit.
    pub fn circuit_model(&self) -> Result<(Model, Circuit), SceneError> {
        let circuit = self.circuit()?.ok_or_else(|| {
            SceneError::missing("circuit", "a run with a driving circuit needs [circuit]")
        })?;
        Ok((self.motion_model()?, circuit))
    }
}
