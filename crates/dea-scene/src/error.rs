//! What can be wrong with a scene, and the mapping of the library's parameter errors onto the
//! scene's key paths.

use dea_analysis::AnalysisError;
use dea_dynamics::DynamicsError;
use dea_geometry::GeometryError;
use dea_material::MaterialError;
use dea_numerics::ParameterError;
use thiserror::Error;

/// What is wrong with a scene file: every variant names the key path (`actuator.frame_radius`,
/// `study[2].x.values`) where that is possible. A scene error is bad input (the `dea` command's
/// exit status 2). The errors of the layers below are kept as their values, so that a caller
/// can tell them apart by type; every message starts `scene file: `, and
/// [`SceneError::detail`] is the message without it.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The file is not valid TOML of the scene's shape, or not a text file of a scene's size
    /// (the message, the parser's, names the key and line).
    Parse(String),
    /// The file could not be read.
    Unreadable {
        /// The file.
        path: String,
        /// Why, as the operating system says.
        reason: String,
    },
    /// A key the analysis needs is missing.
    Missing {
        /// The key path.
        key: String,
        /// What needs it.
        why: String,
    },
    /// A value is invalid.
    Invalid {
        /// The key path.
        key: String,
        /// The value, as written.
        value: String,
        /// The condition it must meet.
        requirement: String,
    },
    /// The geometry of the scene is refused by dea-geometry, beyond a named key.
    Geometry(#[source] GeometryError),
    /// The material of the scene is refused by dea-material, beyond a named key.
    Material(#[source] MaterialError),
    /// The model of the scene (actuator, mass, damping, branches) is refused by dea-dynamics,
    /// beyond a named key.
    Dynamics(#[source] DynamicsError),
    /// An analysis that a study plans refuses its arguments, beyond a named key.
    Analysis(#[source] AnalysisError),
    /// An error of the table or study at `key`.
    Within {
        /// The key path of the table or study (`study[2]`, `material.branch[0]`).
        key: String,
        /// The error there.
        #[source]
        error: Box<SceneError>,
    },
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "scene file: {}", self.detail())
    }
}

impl SceneError {
    /// The message without the `scene file: ` that it is shown with: for a caller that names
    /// the source itself (a command-line flag, a Python argument).
    #[must_use]
    pub fn detail(&self) -> String {
        match self {
            Self::Parse(m) => m.clone(),
            Self::Unreadable { path, reason } => format!("cannot read {path}: {reason}"),
            Self::Missing { key, why } => format!("missing key {key}: {why}"),
            Self::Invalid {
                key,
                value,
                requirement,
            } => format!("invalid {key} = {value}: must be {requirement}"),
            Self::Geometry(e) => e.to_string(),
            Self::Material(e) => e.to_string(),
            Self::Dynamics(e) => e.to_string(),
            Self::Analysis(e) => e.to_string(),
            Self::Within { key, error } => format!("{key}: {}", error.detail()),
        }
    }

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

    /// The same error with its key path under `prefix` (`study[2]` + `x.values`); an error
    /// without a key of its own is kept whole, [`SceneError::Within`] `prefix`.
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
            other => Self::Within {
                key: prefix.to_string(),
                error: Box::new(other),
            },
        }
    }
}

/// A library parameter error, as an invalid key of `table`.
pub(crate) fn parameter(table: &str, e: ParameterError) -> SceneError {
    keyed(e.within(table))
}

/// A library parameter error whose key is the scene's key path as it stands.
pub(crate) fn keyed(e: ParameterError) -> SceneError {
    SceneError::invalid(e.key(), e.value, e.requirement)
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
        other => SceneError::Geometry(other),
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
        other => SceneError::Material(other),
    }
}

/// A membrane actuator that cannot be built from a valid design: its films' parameters, named
/// under `actuator`.
pub(crate) fn membrane_error(e: dea_dynamics::membrane::MembraneError) -> SceneError {
    use dea_dynamics::membrane::MembraneError;
    match e {
        MembraneError::Invalid(p) => parameter("actuator", p),
        MembraneError::Annulus { outer, .. } => SceneError::invalid(
            "actuator.frame_radius",
            outer,
            "larger than actuator.block_radius",
        ),
        other => SceneError::invalid(
            "actuator.shape",
            "\"membrane\"",
            format!("a design whose membranes can be built ({other})"),
        ),
    }
}

pub(crate) fn dynamics_error(e: DynamicsError) -> SceneError {
    match e {
        DynamicsError::Material(m) => material_error(m),
        DynamicsError::Geometry(g) => geometry_error(g),
        DynamicsError::Mass(p) => parameter("actuator", p),
        DynamicsError::Damping(p) => parameter("damping", p),
        DynamicsError::Circuit(p) => parameter("circuit", p),
        DynamicsError::BranchCount { count, max } => SceneError::invalid(
            "material.branch",
            count,
            format!("from 1 to {max} branches (MAX_BRANCHES; an elastic film has none)"),
        ),
        DynamicsError::DampingNeedsFrequency => SceneError::invalid(
            "damping.polynomial",
            "(a law of the drive frequency)",
            "a constant damping.coefficient for a drive without a frequency (constant or custom)",
        ),
        DynamicsError::InvalidParameter(p) => keyed(p),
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
        other => SceneError::Dynamics(other),
    }
}

/// A message on one line.
pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
