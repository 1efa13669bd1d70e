//! Scene files: an actuator and what its analyses need, in TOML with SI units.
//!
//! ```toml
//! [actuator]                      # required
//! block_radius = 0.015            # A, m
//! frame_radius = 0.035            # B, m
//! support_length = 0.028          # L0, m
//! thickness = 0.224e-3            # H0, m
//! active_prestretch = 1.5
//! passive_prestretch = 1.5
//! mass = 0.01516                  # M, kg; dynamic analyses only
//! [material]                      # required: a preset, or every field
//! preset = "oppo-band-8003"       # or "vhb-4910"; the fields below override it
//! model = "gent"                  # or "neo-hookean"
//! shear_modulus = 620e3           # Pa
//! limiting_stretch = 538.0        # J_lim (Gent only)
//! relative_permittivity = 2.7
//! breakdown_strength = 97e6       # V/m
//! breakdown_exponent = 0.52
//! [damping]                       # dynamic analyses only: one of
//! coefficient = 0.181             # N s/m
//! polynomial = [68.1729, -5.7839, 0.1229]   # zeta(f) = c0 + c1 f + c2 f^2, f in Hz
//! [solver]                        # optional
//! method = "tsit45"               # "tsit45" | "bdf" | "esdirk34" | "tr-bdf2"
//! rtol = 1e-8
//! atol = 1e-12
//! max_steps = 20000000
//! ```
//!
//! An analysis reads only the tables it needs: a static scene with no mass and no damping is
//! complete. Unknown keys, wrong types, missing keys and invalid values are [`SceneError`]s
//! that name the key.

use dea_dynamics::{Actuator, Damping, DynamicsError, Method, Model, SolverOptions};
use dea_geometry::{Geometry, GeometryError, GeometryParameters};
use dea_material::{BreakdownLaw, ElasticModel, Gent, Material, MaterialError, NeoHookean};
use dea_numerics::ParameterError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// What is wrong with a scene file.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The file is not valid TOML of the scene's shape (the message names the key and line).
    #[error("scene file: {0}")]
    Parse(String),
    /// A key the analysis needs is missing.
    #[error("scene file: missing key {key}: {why}")]
    Missing {
        /// The key, as `table.key`.
        key: &'static str,
        /// What needs it.
        why: &'static str,
    },
    /// A value is invalid.
    #[error("scene file: invalid {key} = {value}: must be {requirement}")]
    Invalid {
        /// The key, as `table.key`.
        key: String,
        /// The value, as written.
        value: String,
        /// The condition it must meet.
        requirement: String,
    },
}

/// The `[actuator]` table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorTable {
    /// A, in m.
    pub block_radius: f64,
    /// B, in m.
    pub frame_radius: f64,
    /// L0, in m.
    pub support_length: f64,
    /// H0, in m.
    pub thickness: f64,
    /// λa(p).
    pub active_prestretch: f64,
    /// λp(p).
    pub passive_prestretch: f64,
    /// M, in kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
}

/// The `[material]` table.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialTable {
    /// `oppo-band-8003` or `vhb-4910`.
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
}

/// The `[damping]` table.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingTable {
    /// A constant ζ, in N s/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coefficient: Option<f64>,
    /// ζ(f) coefficients, ascending.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polynomial: Option<Vec<f64>>,
}

/// The `[solver]` table.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverTable {
    /// The method.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<Method>,
    /// Relative tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Absolute tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// Step cap.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<usize>,
}

/// A scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The actuator.
    pub actuator: ActuatorTable,
    /// The film material.
    pub material: MaterialTable,
    /// The damping law (dynamic analyses).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingTable>,
    /// Solver settings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverTable>,
}

/// The largest scene file read, in bytes: a scene is a few hundred bytes, and a larger file is
/// a mistake rather than a scene.
pub const MAX_SCENE_BYTES: usize = 1 << 20;

impl Scene {
    /// Parses a scene from its bytes: UTF-8 TOML of the shape above, at most
    /// [`MAX_SCENE_BYTES`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, SceneError> {
        if bytes.len() > MAX_SCENE_BYTES {
            return Err(SceneError::Parse(format!(
                "the file has {} bytes; a scene file has at most {MAX_SCENE_BYTES}",
                bytes.len()
            )));
        }
        let text = std::str::from_utf8(bytes).map_err(|e| {
            SceneError::Parse(format!(
                "not UTF-8 text (byte {} is invalid)",
                e.valid_up_to()
            ))
        })?;
        Self::from_toml(text)
    }

    /// Parses a scene from TOML text. Every table that is present is checked, even one the
    /// analysis at hand will not read: a wrong value is an error wherever it stands.
    pub fn from_toml(text: &str) -> Result<Self, SceneError> {
        let scene: Self =
            toml::from_str(text).map_err(|e| SceneError::Parse(one_line(&e.to_string())))?;
        scene.actuator()?;
        if let Some(m) = scene.actuator.mass
            && !(m.is_finite() && m > 0.0)
        {
            return Err(SceneError::Invalid {
                key: "actuator.mass".into(),
                value: m.to_string(),
                requirement: "finite and greater than zero".into(),
            });
        }
        if scene.damping.is_some() {
            scene.damping()?;
        }
        scene.solver()?;
        Ok(scene)
    }

    /// The scene as TOML text.
    pub fn to_toml(&self) -> Result<String, SceneError> {
        toml::to_string(self).map_err(|e| SceneError::Parse(e.to_string()))
    }

    /// The paper's actuator (scenes/paper.toml).
    #[must_use]
    pub fn paper() -> Self {
        let g = Geometry::paper();
        Self {
            actuator: ActuatorTable {
                block_radius: g.block_radius(),
                frame_radius: g.frame_radius(),
                support_length: g.support_length(),
                thickness: g.thickness(),
                active_prestretch: g.active_prestretch(),
                passive_prestretch: g.passive_prestretch(),
                mass: Some(0.01516),
            },
            material: MaterialTable {
                preset: Some("oppo-band-8003".into()),
                ..MaterialTable::default()
            },
            damping: Some(DampingTable {
                coefficient: Some(0.181),
                polynomial: None,
            }),
            solver: None,
        }
    }

    /// The geometry of `[actuator]`.
    pub fn geometry(&self) -> Result<Geometry, SceneError> {
        let t = &self.actuator;
        Geometry::new(GeometryParameters {
            block_radius: t.block_radius,
            frame_radius: t.frame_radius,
            support_length: t.support_length,
            thickness: t.thickness,
            active_prestretch: t.active_prestretch,
            passive_prestretch: t.passive_prestretch,
        })
        .map_err(geometry_error)
    }

    /// The material of `[material]`: the preset, with any field given overriding it.
    pub fn material(&self) -> Result<Material, SceneError> {
        let t = &self.material;
        let base = match t.preset.as_deref() {
            None => None,
            Some("oppo-band-8003") => Some(Material::oppo_band_8003()),
            Some("vhb-4910") => Some(Material::vhb_4910()),
            Some(other) => {
                return Err(SceneError::Invalid {
                    key: "material.preset".into(),
                    value: format!("{other:?}"),
                    requirement: "\"oppo-band-8003\" or \"vhb-4910\"".into(),
                });
            }
        };
        let need = |v: Option<f64>, from_base: Option<f64>, key: &'static str| {
            v.or(from_base).ok_or(SceneError::Missing {
                key,
                why: "needed when no preset gives it",
            })
        };
        let (base_model, base_mu, base_j, base_eps, base_eb, base_n) = match base {
            Some(m) => {
                use dea_material::StrainEnergy;
                let (kind, j) = match m.elastic() {
                    ElasticModel::Gent(g) => ("gent", Some(g.limiting_stretch())),
                    ElasticModel::NeoHookean(_) => ("neo-hookean", None),
                };
                (
                    Some(kind),
                    Some(m.elastic().shear_modulus()),
                    j,
                    Some(m.relative_permittivity()),
                    Some(m.breakdown().strength()),
                    Some(m.breakdown().exponent()),
                )
            }
            None => (None, None, None, None, None, None),
        };
        let model = t.model.as_deref().or(base_model).unwrap_or("gent");
        let mu = need(t.shear_modulus, base_mu, "material.shear_modulus")?;
        let elastic = match model {
            "gent" => {
                let j = need(t.limiting_stretch, base_j, "material.limiting_stretch")?;
                ElasticModel::Gent(Gent::new(mu, j).map_err(material_error)?)
            }
            "neo-hookean" => {
                if t.limiting_stretch.is_some() {
                    return Err(SceneError::Invalid {
                        key: "material.limiting_stretch".into(),
                        value: format!("{:?}", t.limiting_stretch),
                        requirement: "absent for model = \"neo-hookean\"".into(),
                    });
                }
                ElasticModel::NeoHookean(NeoHookean::new(mu).map_err(material_error)?)
            }
            other => {
                return Err(SceneError::Invalid {
                    key: "material.model".into(),
                    value: format!("{other:?}"),
                    requirement: "\"gent\" or \"neo-hookean\"".into(),
                });
            }
        };
        let eps = need(
            t.relative_permittivity,
            base_eps,
            "material.relative_permittivity",
        )?;
        let eb = need(t.breakdown_strength, base_eb, "material.breakdown_strength")?;
        let n = need(t.breakdown_exponent, base_n, "material.breakdown_exponent")?;
        let breakdown = BreakdownLaw::new(eb, n).map_err(material_error)?;
        Material::new(elastic, eps, breakdown).map_err(material_error)
    }

    /// The actuator: geometry and material. A static analysis needs no more.
    pub fn actuator(&self) -> Result<Actuator, SceneError> {
        Actuator::new(self.geometry()?, self.material()?).map_err(dynamics_error)
    }

    /// The damping law of `[damping]`: exactly one of `coefficient` and `polynomial`.
    pub fn damping(&self) -> Result<Damping, SceneError> {
        let missing = SceneError::Missing {
            key: "damping",
            why: "a dynamic analysis needs [damping] with coefficient or polynomial",
        };
        let t = self.damping.as_ref().ok_or(missing.clone())?;
        let law = match (t.coefficient, &t.polynomial) {
            (Some(z), None) => Damping::Constant(z),
            (None, Some(c)) => Damping::Polynomial(c.clone()),
            (None, None) => return Err(missing),
            (Some(_), Some(_)) => {
                return Err(SceneError::Invalid {
                    key: "damping".into(),
                    value: "both coefficient and polynomial".into(),
                    requirement: "one of coefficient and polynomial".into(),
                });
            }
        };
        law.validate().map_err(dynamics_error)?;
        Ok(law)
    }

    /// The model for dynamic analyses: actuator, `actuator.mass` and `[damping]`.
    pub fn model(&self) -> Result<Model, SceneError> {
        let mass = self.mass("a dynamic analysis needs the block mass")?;
        Model::new(self.actuator()?, mass, self.damping()?).map_err(dynamics_error)
    }

    /// `actuator.mass`, in kg: present (`why` says what needs it), finite and positive.
    pub fn mass(&self, why: &'static str) -> Result<f64, SceneError> {
        let mass = self.actuator.mass.ok_or(SceneError::Missing {
            key: "actuator.mass",
            why,
        })?;
        dea_numerics::check::positive("mass", mass)
            .map_err(|e| dynamics_error(DynamicsError::InvalidParameter(e)))
    }

    /// The solver options: the defaults, overridden by `[solver]`.
    pub fn solver(&self) -> Result<SolverOptions, SceneError> {
        let mut o = SolverOptions::default();
        if let Some(t) = self.solver {
            if let Some(m) = t.method {
                o.method = m;
            }
            if let Some(r) = t.rtol {
                o.rtol = r;
            }
            if let Some(a) = t.atol {
                o.atol = a;
            }
            if let Some(n) = t.max_steps {
                o.max_steps = n;
            }
        }
        o.validate().map_err(|e| match e {
            DynamicsError::InvalidParameter(ParameterError {
                name,
                value,
                requirement,
            }) => SceneError::Invalid {
                key: format!("solver.{name}"),
                value: value.to_string(),
                requirement: requirement.into(),
            },
            other => SceneError::Parse(other.to_string()),
        })?;
        Ok(o)
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn geometry_error(e: GeometryError) -> SceneError {
    match e {
        GeometryError::InvalidParameter(ParameterError {
            name,
            value,
            requirement,
        }) => SceneError::Invalid {
            key: format!("actuator.{name}"),
            value: value.to_string(),
            requirement: requirement.into(),
        },
        GeometryError::BlockLargerThanFrame {
            block_radius,
            frame_radius,
        } => SceneError::Invalid {
            key: "actuator.block_radius".into(),
            value: block_radius.to_string(),
            requirement: format!("smaller than actuator.frame_radius = {frame_radius}"),
        },
        other => SceneError::Parse(other.to_string()),
    }
}

fn material_error(e: MaterialError) -> SceneError {
    match e {
        MaterialError::InvalidParameter(ParameterError {
            name,
            value,
            requirement,
        }) => SceneError::Invalid {
            key: format!("material.{name}"),
            value: value.to_string(),
            requirement: requirement.into(),
        },
        MaterialError::LockUp { invariant, limit } => SceneError::Invalid {
            key: "material.limiting_stretch".into(),
            value: limit.to_string(),
            requirement: format!(
                "above the invariant of the pre-stretched film ({invariant}): the films lock up"
            ),
        },
        other => SceneError::Parse(other.to_string()),
    }
}

fn dynamics_error(e: DynamicsError) -> SceneError {
    match e {
        DynamicsError::Material(m) => material_error(m),
        DynamicsError::Geometry(g) => geometry_error(g),
        DynamicsError::InvalidParameter(ParameterError {
            name,
            value,
            requirement,
        }) => SceneError::Invalid {
            key: if name == "mass" {
                "actuator.mass".into()
            } else {
                name.to_string()
            },
            value: value.to_string(),
            requirement: requirement.into(),
        },
        DynamicsError::PrestretchLocked {
            film,
            prestretch,
            invariant,
            limit,
        } => SceneError::Invalid {
            key: format!("actuator.{film}_prestretch"),
            value: prestretch.to_string(),
            requirement: format!(
                "small enough that the flat film is below the Gent lock-up (invariant {invariant} reaches material.limiting_stretch = {limit})"
            ),
        },
        DynamicsError::NoAdmissiblePosition { lower, upper } => SceneError::Invalid {
            key: "material.limiting_stretch".into(),
            value: format!("(travel {lower}..{upper} m)"),
            requirement: "large enough that the films do not lock up everywhere".into(),
        },
        other => SceneError::Parse(other.to_string()),
    }
}
