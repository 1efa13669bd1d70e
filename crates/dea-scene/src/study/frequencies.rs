//! Drive frequencies of a study: in Hz, or relative to the small-signal natural frequency at
//! the study's bias (of the vibration mode for a viscoelastic film); checked (finite,
//! positive, increasing, at most `MAX_CELLS`).

use super::Frequencies;
use super::limits::values;
use crate::SceneError;
use crate::answer::Answer;
use crate::scene::Scene;
use crate::values::Values;

#[derive(Debug, Clone)]
pub(crate) enum FrequencyPlan {
    Hz(Vec<f64>),
    Relative { natural: f64, factors: Vec<f64> },
}

/// The plan of a study's frequencies.
pub(crate) fn frequencies(scene: &Scene, f: &Frequencies) -> Result<FrequencyPlan, SceneError> {
    let checked = |v: &Values, key: &'static str| -> Result<Vec<f64>, SceneError> {
        let v = values(v, key)?;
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

impl FrequencyPlan {
    /// How many frequencies the grid has.
    pub(crate) fn len(&self) -> usize {
        match self {
            Self::Hz(v) => v.len(),
            Self::Relative { factors, .. } => factors.len(),
        }
    }

    /// The grid in Hz: relative frequencies are multiples of the natural frequency that
    /// `natural_frequency` gives (the model's, at the study's bias); it is asked only for them.
    pub(crate) fn grid(&self, natural_frequency: impl FnOnce() -> Answer<f64>) -> Answer<Vec<f64>> {
        Ok(match self {
            Self::Hz(f) => f.clone(),
            Self::Relative { natural, factors } => {
                let centre = natural * natural_frequency()?;
                factors.iter().map(|k| centre * k).collect()
            }
        })
    }
}
