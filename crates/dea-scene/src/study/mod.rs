//! Studies as data: the `[[study]]` tables of a scene. Each has a `name` (the stem of its output
//! files), a `kind`, the kind's own keys, and optionally a `set` table of key paths overriding
//! the scene for this study alone (`set = { "damping.coefficient" = 0.181 }`).
//!
//! | kind | keys | Fig. |
//! |---|---|---|
//! | `static-curve` | `voltages` (either `actuator.shape`) | 3b |
//! | `design-map` | `x`, `y` (each `{ key, values }`), `voltage` | 4 |
//! | `failure-map` | `x`, `y` | 5 |
//! | `parameter-study` | `parameter`, `values`, `report` (of `reference-position`, `displacement`, `failure`, `natural-frequency`), `voltage` (for `displacement`) | – |
//! | `transient` | `bias`, `amplitude`, `frequency`; `duration` or `periods`; `sample_rate` or `samples_per_period` (either `actuator.shape`; through a `[circuit]`, the film's voltage, the current and the energy balance too) | 6 |
//! | `frequency-response` | `bias`, `amplitude`, `frequencies`, `method`, `harmonics` (either `actuator.shape`; through a `[circuit]`, harmonics of f) | 7b |
//! | `resonance-study` | `parameter`, `values`, `bias`, `amplitude`, `frequencies` (either `actuator.shape`) | 8 |
//! | `swept-sine` | `bias`, `amplitude`, `start`, `rate`, `duration`, `sample_rate` | 7c–d |
//! | `identify-damping` | `data` (a CSV `frequency,amplitude`, or a list of pairs), `bias`, `amplitude`, `degree` | 7a |
//! | `natural-frequency` | `biases` (either `actuator.shape`) | – |
//! | `envelope` | `bias`, `frequencies` | – |
//! | `bifurcation` | `bias`, `frequency`, `amplitudes`, `points`, `settle_periods` | – |
//! | `branch` | `parameter` (`frequency`, the default, `amplitude` or `bias`), `from`, `to`, `bias`, `amplitude`, `frequency`, `method`, `harmonics` | – |
//! | `fit` | `data` (a CSV whose header says what was measured: `voltage,displacement`, `frequency,amplitude` or `time,displacement`), `parameters` (key paths), `bias`, `amplitude`, `frequency` | – |
//! | `optimise` | `objective` (`static-stroke`, `stroke-before-failure`, `resonant-amplitude`, `natural-frequency`, `critical-voltage`), `vary` (`{ KEY = [LO, HI], … }`), `voltage`, `amplitude`, `bias`, `target`, `margin` (1), `starts` (8) | – |
//! | `creep` | `voltage`, `duration`, `sample_rate` (a viscoelastic film) | – |
//! | `modes` | `biases` (a viscoelastic film) | – |
//! | `dynamic-stiffness` | `bias`, `frequencies` (of the motion; a viscoelastic film) | – |
//! | `pareto-front` | `objective` (a stroke or `resonant-amplitude`), `vary`, `voltage`, `amplitude`, `bias`, `points` (11) or `floors` (V), `starts` (4) | – |
//! | `characterisation` | `voltages`, `capacitance_noise` (F, 1e-12), and for the cycle `amplitude`, `frequency`, `bias` (through a `[circuit]`: the corner frequency, the cycle through it and the roll-off) | – |
//! | `shape-comparison` | `voltage` (of the stroke), `parameter` and `values` (optional), `frequencies`, `bias`, `amplitude` (optional, for the resonance), `meridians` (voltages, optional: both shapes' films drawn); both shapes whatever `actuator.shape` says | – |
//!
//! Values are `"START:STOP:N"` or a list ([`Values`]); frequencies may also be given relative to
//! the small-signal natural frequency at the study's bias, `{ natural = 0.5, factors =
//! "0.8:1.2:41" }`: f = (0.5 f_n) × each factor. `bias`, `amplitude` and `frequency` default to
//! the scene's `[drive]`; a bias defaults to 0 V.

//!
//! ## A kind is a type
//! Each kind is one module of this one: its keys are a type read from the study's table, and
//! its `Kind` implementation checks them against the scene and plans the work, runs it, and
//! gives the outcome's tables, charts and summary fields. The registry below lists every kind
//! once, by name, and builds [`StudyKind`], [`Outcome`] and the dispatch from that list:
//! adding a kind is its module and one line there.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::SceneError;
use crate::values::Values;

mod drive;
mod frequencies;
mod kind;
mod limits;
mod map;
pub(crate) mod membrane;
pub mod meridian;
mod registry;
mod response;

pub use frequency_response::circuit::CircuitResponse;
pub use identify_damping::Data;
pub(crate) use kind::{Kind, Tick};
pub use limits::{MAX_CELLS, MAX_MAP_CELLS, MAX_SAMPLES};
pub use parameter_study::Quantity;
pub use response::ResponseCurve;

use registry::shaped;

registry::registry! {
    StaticCurve "static-curve" static_curve StaticCurveOutcome;
    DesignMap "design-map" design_map DesignMapOutcome;
    FailureMap "failure-map" failure_map FailureMapOutcome;
    ParameterStudy "parameter-study" parameter_study ParameterStudyOutcome;
    Transient "transient" transient TransientOutcome;
    FrequencyResponse "frequency-response" frequency_response FrequencyResponseOutcome;
    ResonanceStudy "resonance-study" resonance_study ResonanceStudyOutcome;
    SweptSine "swept-sine" swept_sine SweptSineOutcome;
    IdentifyDamping "identify-damping" identify_damping IdentifyDampingOutcome;
    NaturalFrequency "natural-frequency" natural_frequency NaturalFrequencyOutcome;
    Envelope "envelope" envelope EnvelopeOutcome;
    Bifurcation "bifurcation" bifurcation BifurcationOutcome;
    Branch "branch" branch BranchOutcome;
    Fit "fit" fit FitOutcome;
    Optimise "optimise" optimise OptimiseOutcome;
    ParetoFront "pareto-front" pareto_front ParetoFrontOutcome;
    Creep "creep" creep CreepOutcome;
    Modes "modes" modes ModesOutcome;
    DynamicStiffness "dynamic-stiffness" dynamic_stiffness DynamicStiffnessOutcome;
    Characterisation "characterisation" characterisation CharacterisationOutcome;
    ShapeComparison "shape-comparison" shape_comparison ShapeComparisonOutcome;
}

/// One `[[study]]` table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Study {
    /// The stem of its output files: letters, digits, `-` and `_`.
    pub name: String,
    /// Key paths set for this study alone.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub set: BTreeMap<String, Setting>,
    /// What it computes.
    #[serde(flatten)]
    pub kind: StudyKind,
}

/// A value of a study's `set` table: a number, or a list for `damping.polynomial`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Setting {
    /// A number.
    Number(f64),
    /// A list of numbers.
    List(Vec<f64>),
}

/// One axis of a map: a key path and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The key path.
    pub key: String,
    /// Its values.
    pub values: Values,
}

/// Drive frequencies: in Hz, or relative to the natural frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Frequencies {
    /// In Hz.
    Hz(Values),
    /// f = (`natural` × f_n) × each of `factors`, f_n the small-signal natural frequency at the
    /// study's bias.
    Relative {
        /// The multiple of f_n at the centre (0.5 for the 2f resonance of an unbiased drive).
        natural: f64,
        /// The factors.
        factors: Values,
    },
}

/// The steady-state method of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteadyChoice {
    /// Harmonic balance (falls back to shooting where it does not converge).
    HarmonicBalance,
    /// Shooting.
    Shooting,
}

impl Study {
    /// A study from its TOML table; errors name the key under the study.
    pub fn from_table(mut table: toml::Table) -> Result<Self, SceneError> {
        let name = match table.remove("name") {
            Some(toml::Value::String(s)) => s,
            Some(other) => {
                return Err(SceneError::invalid("name", other, "a string"));
            }
            None => return Err(SceneError::missing("name", "every study has a name")),
        };
        let safe = !name.is_empty()
            && name.len() <= 64
            && !name.starts_with(['-', '.'])
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        if !safe || name == "report" || name == "summary" {
            return Err(SceneError::invalid(
                "name",
                format!("{name:?}"),
                "1 to 64 letters, digits, '-' or '_', not starting with '-', and not \"report\" or \"summary\" (it names output files)",
            ));
        }
        let set = match table.remove("set") {
            None => BTreeMap::new(),
            Some(toml::Value::Table(t)) => t
                .into_iter()
                .map(|(k, v)| {
                    Setting::deserialize(v.clone())
                        .map(|v| (k.clone(), v))
                        .map_err(|_| {
                            SceneError::invalid(
                                format!("set.\"{k}\""),
                                v,
                                "a number, or a list of numbers",
                            )
                        })
                })
                .collect::<Result<_, _>>()?,
            Some(other) => {
                return Err(SceneError::invalid(
                    "set",
                    other,
                    "a table of key paths and numbers",
                ));
            }
        };
        if !table.contains_key("kind") {
            return Err(SceneError::missing("kind", "every study has a kind"));
        }
        let kind = StudyKind::deserialize(toml::Value::Table(table)).map_err(|e| {
            let message = crate::error::one_line(&e.to_string());
            if message.contains("unknown variant") {
                SceneError::invalid("kind", message, "a study kind of the dea-scene docs")
            } else {
                SceneError::Parse(message)
            }
        })?;
        Ok(Self { name, set, kind })
    }
}
