//! Drive frequencies of a study: in Hz, or relative to the small-signal natural frequency at
//! the study's bias (of the vibration mode for a viscoelastic film); checked (finite,
//! positive, increasing, at most `MAX_CELLS`).

use super::MAX_CELLS;
use crate::SceneError;
use crate::scene::Scene;
use crate::study::Frequencies;
use crate::values::Values;

#[derive(Debug, Clone)]
pub(crate) enum FrequencyPlan {
    Hz(Vec<f64>),
    Relative { natural: f64, factors: Vec<f64> },
}

/// The plan of a study's frequencies.
pub(crate) fn frequencies(scene: &Scene, f: &Frequencies) -> Result<FrequencyPlan, SceneError> {
    let checked = |v: &Values, key: &'static str| -> Result<Vec<f64>, SceneError> {
        let v = v.resolve(key)?;
        if v.len() > MAX_CELLS {
            return Err(SceneError::invalid(
                key,
                format!("({} values)", v.len()),
                format!("at most {MAX_CELLS} values"),
            ));
        }
        dea_numerics::check::increasing_positive(key, &v)
            .map_err(|e| SceneError::invalid(key, e.value, e.requirement))?;
        Ok(v)
    };
    Ok(match f {
        Frequencies::Hz(v) => FrequencyPlan::Hz(checked(v, "frequencies")?),
        Frequencies::Relative { natural, factors } => {
            dea_numerics::check::positive("frequencies.natural", *natural)
                .map_err(crate::error::keyed)?;
            scene.mass("frequencies relative to the natural frequency need the mass")?;
            FrequencyPlan::Relative {
                natural: *natural,
                factors: checked(factors, "frequencies.factors")?,
            }
        }
    })
}
