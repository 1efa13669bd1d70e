//! Lists of values, as a scene or the command line writes them: a range `START:STOP:N` (N
//! points, both ends included) or an explicit list of numbers.

use serde::{Deserialize, Serialize};

use crate::SceneError;

/// The most points one range may have.
pub const MAX_RANGE_POINTS: usize = 1_000_000;

/// Values as written: `"START:STOP:N"` or `[v1, v2, …]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Values {
    /// `START:STOP:N`.
    Range(String),
    /// An explicit list.
    List(Vec<f64>),
}

impl Values {
    /// The values, each finite; `key` names them in an error.
    pub fn resolve(&self, key: &str) -> Result<Vec<f64>, SceneError> {
        match self {
            Self::Range(text) => parse_range(key, text),
            Self::List(v) => {
                if v.is_empty() {
                    return Err(SceneError::invalid(
                        key,
                        "[]",
                        "a list of at least one value",
                    ));
                }
                if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                    return Err(SceneError::invalid(key, x, "a list of finite numbers"));
                }
                Ok(v.clone())
            }
        }
    }
}

/// A range `START:STOP:N`: N ≥ 1 points from START to STOP, both included, at
/// START + (STOP − START) i/(N − 1). `key` names the range in an error.
///
/// # Example
/// ```
/// use dea_scene::values::parse_range;
/// assert_eq!(parse_range("voltages", "0:6000:4").unwrap(), [0.0, 2000.0, 4000.0, 6000.0]);
/// assert!(parse_range("voltages", "0:6000").is_err());
/// ```
pub fn parse_range(key: &str, text: &str) -> Result<Vec<f64>, SceneError> {
    let bad =
        |why: &str| SceneError::invalid(key, format!("{text:?}"), format!("START:STOP:N ({why})"));
    let parts: Vec<&str> = text.split(':').collect();
    let [a, b, n] = parts.as_slice() else {
        return Err(bad("three fields separated by ':'"));
    };
    let a: f64 = a.trim().parse().map_err(|_| bad("START is not a number"))?;
    let b: f64 = b.trim().parse().map_err(|_| bad("STOP is not a number"))?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| bad("N is not a whole number"))?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(bad("START and STOP must be finite"));
    }
    if n == 0 || n > MAX_RANGE_POINTS {
        return Err(bad("N must be between 1 and 1000000"));
    }
    if n == 1 {
        return Ok(vec![a]);
    }
    #[allow(clippy::cast_precision_loss)]
    Ok((0..n)
        .map(|i| {
            if i + 1 == n {
                b
            } else {
                a + (b - a) * i as f64 / (n - 1) as f64
            }
        })
        .collect())
}
