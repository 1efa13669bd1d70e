//! The tables of a scene file that describe the design: `[actuator]` (with the films'
//! shape), `[material]`, `[damping]`, `[drive]` and `[circuit]`, as read and written.

use dea_geometry::GeometryParameters;
use serde::{Deserialize, Serialize};

use super::BranchTable;
use crate::error::one_line;

/// The `[actuator]` table: the library's geometry parameters and the block mass. It is read
/// as the mass plus a [`GeometryParameters`] with that type's own serde (unknown keys
/// refused).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Table")]
pub struct ActuatorTable {
    /// A, B, L0, H0 and the two pre-stretches, as [`GeometryParameters`] names them.
    #[serde(flatten)]
    pub geometry: GeometryParameters,
    /// M, in kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// The films' shape: the paper's cones, or membranes.
    #[serde(default, skip_serializing_if = "FilmShape::is_cone")]
    pub shape: FilmShape,
}

/// `actuator.shape`: the shape the films take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FilmShape {
    /// Straight conical frusta (Eqs. 5–6 of the paper): the default.
    #[default]
    Cone,
    /// Axisymmetric membranes (`dea_dynamics::membrane`).
    Membrane,
}

impl FilmShape {
    /// The name a scene writes.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Cone => "cone",
            Self::Membrane => "membrane",
        }
    }

    fn is_cone(&self) -> bool {
        *self == Self::Cone
    }
}

impl TryFrom<toml::Table> for ActuatorTable {
    type Error = String;
    fn try_from(mut t: toml::Table) -> Result<Self, String> {
        let mass = match t.remove("mass") {
            None => None,
            Some(toml::Value::Float(m)) => Some(m),
            #[allow(clippy::cast_precision_loss)]
            Some(toml::Value::Integer(m)) => Some(m as f64),
            Some(other) => return Err(format!("actuator.mass: expected a number, found {other}")),
        };
        let shape = match t.remove("shape") {
            None => FilmShape::Cone,
            Some(toml::Value::String(s)) if s == "cone" => FilmShape::Cone,
            Some(toml::Value::String(s)) if s == "membrane" => FilmShape::Membrane,
            Some(other) => {
                return Err(format!(
                    "actuator.shape: expected \"cone\" or \"membrane\", found {other}"
                ));
            }
        };
        let geometry = GeometryParameters::deserialize(toml::Value::Table(t))
            .map_err(|e| format!("actuator: {}", one_line(&e.to_string())))?;
        Ok(Self {
            geometry,
            mass,
            shape,
        })
    }
}

/// The `[material]` table: a preset, and any field overriding it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialTable {
    /// A name of [`Material::PRESETS`](dea_material::Material::PRESETS).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// `gent` or `neo-hookean`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// μ, in Pa.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<f64>,
    /// J_lim.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limiting_stretch: Option<f64>,
    /// ε_r.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative_permittivity: Option<f64>,
    /// E_B, in V/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breakdown_strength: Option<f64>,
    /// n.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breakdown_exponent: Option<f64>,
    /// Maxwell branches (`[[material.branch]]`): a viscoelastic film. They replace a preset's.
    #[serde(default, rename = "branch", skip_serializing_if = "Vec::is_empty")]
    pub branches: Vec<BranchTable>,
}

/// The `[damping]` table: exactly one of its keys.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingTable {
    /// A constant ζ, in N s/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coefficient: Option<f64>,
    /// ζ(f) coefficients, ascending, f in Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polynomial: Option<Vec<f64>>,
}

/// The `[drive]` table: the voltage that studies use when they name none.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveTable {
    /// Φdc, in V.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    /// Φac, in V.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// f, in Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
}

/// The `[circuit]` table: the driving circuit, whose presence makes the film's voltage a state
/// (`dea_dynamics::circuit`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircuitTable {
    /// Rs, in Ω: the electrodes' and the amplifier's output resistance (required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series_resistance: Option<f64>,
    /// Rl, in Ω, across the film.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leakage_resistance: Option<f64>,
    /// I_max, in A: the amplifier's current limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current_limit: Option<f64>,
}

impl CircuitTable {
    /// The keys of `[circuit]`.
    pub const KEYS: [&'static str; 3] =
        ["series_resistance", "leakage_resistance", "current_limit"];

    /// The table read from TOML, each key a number and none unknown, an error naming
    /// `circuit.KEY` where one is not.
    pub(crate) fn from_table(table: toml::Table) -> Result<Self, crate::SceneError> {
        let mut out = Self::default();
        for (key, value) in table {
            let slot = match key.as_str() {
                "series_resistance" => &mut out.series_resistance,
                "leakage_resistance" => &mut out.leakage_resistance,
                "current_limit" => &mut out.current_limit,
                _ => {
                    return Err(crate::SceneError::invalid(
                        format!("circuit.{key}"),
                        value.to_string(),
                        format!("absent: [circuit] has the keys {}", Self::KEYS.join(", ")),
                    ));
                }
            };
            let number = match value {
                toml::Value::Float(x) => x,
                #[allow(clippy::cast_precision_loss)]
                toml::Value::Integer(n) => n as f64,
                other => {
                    return Err(crate::SceneError::invalid(
                        format!("circuit.{key}"),
                        other.to_string(),
                        "a number (ohm or ampere)",
                    ));
                }
            };
            *slot = Some(number);
        }
        Ok(out)
    }
}
