//! How large a study may be, and the checks that keep it so: lists of values, the axes of key
//! paths, the samples of a record; and the scene at one value of a key path.

use crate::SceneError;
use crate::answer::Answer;
use crate::scene::Scene;
use crate::values::Values;

/// The most values an axis or a list of frequencies (or points a dynamic study) may have.
pub const MAX_CELLS: usize = 10_000;

/// The most cells a static map (design or failure) may have: a 1000 × 1000 failure map is
/// about 3 s of work on two cores and some 0.3 GB at its peak (docs/performance.md, "How cost
/// grows"); its chart is drawn from at most 200 × 200 of its cells.
pub const MAX_MAP_CELLS: usize = 1_000_000;

/// The most samples a transient, a swept sine or a creep may record.
pub const MAX_SAMPLES: usize = 2_000_000;

/// Refuses more than [`MAX_CELLS`] values of `key`.
pub(crate) fn at_most_cells(key: &str, n: usize) -> Result<(), SceneError> {
    if n > MAX_CELLS {
        return Err(SceneError::invalid(
            key,
            format!("({n} values)"),
            format!("at most {MAX_CELLS} values"),
        ));
    }
    Ok(())
}

/// The values of `key`, resolved and at most [`MAX_CELLS`].
pub(crate) fn values(v: &Values, key: &str) -> Result<Vec<f64>, SceneError> {
    let v = v.resolve(key)?;
    at_most_cells(key, v.len())?;
    Ok(v)
}

/// Refuses a record of more than [`MAX_SAMPLES`] samples, naming `key`.
pub(crate) fn samples(count: f64, key: &str) -> Result<(), SceneError> {
    #[allow(clippy::cast_precision_loss)]
    if count > MAX_SAMPLES as f64 {
        return Err(SceneError::invalid(
            key,
            format!("({count} samples)"),
            format!("a record of at most {MAX_SAMPLES} samples"),
        ));
    }
    Ok(())
}

/// The scene with `key` set to `value`.
pub(crate) fn with_value(scene: &Scene, key: &str, value: f64) -> Answer<Scene> {
    let mut s = scene.clone();
    s.set(key, value)?;
    Ok(s)
}

/// The values of a key path, checked: the key (`key_at` names it in an error) exists, the
/// values (`values_at`) are finite, at most [`MAX_CELLS`].
pub(crate) fn axis(
    scene: &Scene,
    key: &str,
    values: &Values,
    key_at: &str,
    values_at: &str,
) -> Result<Vec<f64>, SceneError> {
    scene.check_key(key).map_err(|e| match e {
        SceneError::Invalid {
            value, requirement, ..
        } => SceneError::Invalid {
            key: key_at.to_string(),
            value,
            requirement,
        },
        other => other,
    })?;
    self::values(values, values_at)
}
