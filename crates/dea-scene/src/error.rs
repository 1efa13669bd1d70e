//! What can be wrong with a scene, and the mapping of the library's parameter errors onto the
//! scene's key paths.

use dea_dynamics::DynamicsError;
use dea_geometry::GeometryError;
use dea_material::MaterialError;
use dea_numerics::ParameterError;
use thiserror::Error;

/// What is wrong with a scene file: every variant names the key path (`actuator.frame_radius`,
/// `study[2].x.values`) where that is possible. A scene error is bad input (the `dea` command's
/// exit status 2).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The file is not valid TOML of the scene's shape (the message names the key and line).
    #[error("scene file: {0}")]
    Parse(String),
    /// A key the analysis needs is missing.
    #[error("scene file: missing key {key}: {why}")]
    Missing {
        /// The key path.
        key: String,
        /// What needs it.
        why: String,
    },
    /// A value is invalid.
    #[error("scene file: invalid {key} = {value}: must be {requirement}")]
    Invalid {
        /// The key path.
        key: String,
        /// The value, as written.
        value: String,
        /// The condition it must meet.
        requirement: String,
    },
}

impl SceneError {
    /// A missing key.
    pub(crate) fn missing(key: impl Into<String>, why: impl Into<String>) -> Self {
        Self::Missing {
            key: key.into(),
            why: why.into(),
        }
    }

    /// An invalid value.
    pub(crate) fn invalid(
        key: impl Into<String>,
        value: impl std::fmt::Display,
        requirement: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            key: key.into(),
            value: value.to_string(),
            requirement: requirement.into(),
        }
    }

    /// The same error with its key path under `prefix` (`study[2]` + `x.values`).
    #[must_use]
    pub(crate) fn under(self, prefix: &str) -> Self {
        let join = |k: String| {
            if k.is_empty() {
                prefix.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        match self {
            Self::Parse(m) => Self::Parse(format!("{prefix}: {m}")),
            Self::Missing { key, why } => Self::Missing {
                key: join(key),
                why,
            },
            Self::Invalid {
                key,
                value,
                requirement,
            } => Self::Invalid {
                key: join(key),
                value,
                requirement,
            },
        }
    }
}

/// A library parameter error, as an invalid key of `table`.
pub(crate) fn parameter(table: &str, e: ParameterError) -> SceneError {
    SceneError::invalid(format!("{table}.{}", e.name), e.value, e.requirement)
}

pub(crate) fn geometry_error(e: GeometryError) -> SceneError {
    match e {
        GeometryError::InvalidParameter(p) => parameter("actuator", p),
        GeometryError::BlockLargerThanFrame {
            block_radius,
            frame_radius,
        } => SceneError::invalid(
            "actuator.block_radius",
            block_radius,
            format!("smaller than actuator.frame_radius = {frame_radius}"),
        ),
        other => SceneError::Parse(other.to_string()),
    }
}

pub(crate) fn material_error(e: MaterialError) -> SceneError {
    match e {
        MaterialError::InvalidParameter(p) => parameter("material", p),
        MaterialError::LockUp { invariant, limit } => SceneError::invalid(
            "material.limiting_stretch",
            limit,
            format!(
                "above the invariant of the pre-stretched film ({invariant}): the films lock up"
            ),
        ),
        other => SceneError::Parse(other.to_string()),
    }
}

pub(crate) fn dynamics_error(e: DynamicsError) -> SceneError {
    match e {
        DynamicsError::Material(m) => material_error(m),
        DynamicsError::Geometry(g) => geometry_error(g),
        DynamicsError::InvalidParameter(p) if p.name == "mass" => parameter("actuator", p),
        // The damping law names its keys in full (`damping.coefficient`).
        DynamicsError::InvalidParameter(p) => SceneError::invalid(p.name, p.value, p.requirement),
        DynamicsError::PrestretchLocked {
            film,
            prestretch,
            invariant,
            limit,
        } => SceneError::invalid(
            format!("actuator.{film}_prestretch"),
            prestretch,
            format!(
                "small enough that the flat film is below the Gent lock-up (invariant {invariant} reaches material.limiting_stretch = {limit})"
            ),
        ),
        DynamicsError::NoAdmissiblePosition { lower, upper } => SceneError::invalid(
            "material.limiting_stretch",
            format!("(travel {lower}..{upper} m)"),
            "large enough that the films do not lock up everywhere",
        ),
        other => SceneError::Parse(other.to_string()),
    }
}

/// A message on one line.
pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
