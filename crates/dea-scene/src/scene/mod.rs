//! Scene files: an actuator, what its analyses need, and its studies, in TOML with SI units.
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
//! shape = "cone"                  # or "membrane": the films as axisymmetric membranes
//!                                 # (static-curve and natural-frequency studies so far)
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
//! method = "dop853"               # "dop853" | "tsit45" | "bdf" | "auto" | "esdirk34" | "tr-bdf2"
//! rtol = 1e-8
//! atol = 1e-12
//! max_steps = 20000000
//! # or, instead of rtol and atol, the error wanted (relative): steady states to this fraction
//! # of their amplitude and mean, `dea simulate` to this fraction of L0 in D (the transient
//! # studies set rtol and atol from it)
//! # tolerance = 1e-6
//! [drive]                         # optional: what studies use when they do not say
//! bias = 0.0                      # Phi_dc, V
//! amplitude = 2000.0              # Phi_ac, V
//! frequency = 24.1                # f, Hz
//! [[study]]                       # any number: see the study module
//! name = "curve"
//! kind = "static-curve"
//! voltages = "0:6000:7"
//! ```
//!
//! The `[actuator]` geometry is the library's [`GeometryParameters`](dea_geometry::GeometryParameters) and `[solver]` holds the
//! library's [`SolverOptions`] (or a `tolerance` in their place, [`SolverTable`]), read with
//! their own serde and validated by their own constructors; a preset is looked up with [`Material::preset`]. An analysis reads only the
//! tables it needs: a static scene with no mass and no damping is complete. Unknown keys,
//! wrong types, missing keys and invalid values are [`SceneError`]s that name the key path.

use std::path::{Path, PathBuf};

use dea_dynamics::membrane::MembraneActuator;
use dea_dynamics::{Actuator, Damping, Model, Oscillator, SolverOptions};
use dea_geometry::Geometry;
use dea_material::{BreakdownLaw, ElasticModel, Gent, Material, NeoHookean, StrainEnergy};
use serde::{Deserialize, Serialize};

use crate::SceneError;
use crate::error::{
    dynamics_error, geometry_error, material_error, membrane_error, one_line, parameter,
};
pub use crate::solver::SolverTable;
use crate::study::Study;

mod circuit;
mod tables;

pub(crate) use circuit::CIRCUIT_ANSWERS;

pub use tables::{ActuatorTable, CircuitTable, DampingTable, DriveTable, FilmShape, MaterialTable};

/// What a membrane scene answers so far, as the refusals of everything else say it.
pub(crate) const MEMBRANE_ANSWERS: &str = "the membrane shape answers dea failure and the static-curve, natural-frequency, transient, frequency-response, resonance-study, branch and shape-comparison studies, dea response, dea simulate and dea branch so far (issue 33)";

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
    /// Solver settings: the library's [`SolverOptions`], any field omitted at its default, or
    /// a `tolerance`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverTable>,
    /// The default drive of the studies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drive: Option<DriveTable>,
    /// The driving circuit, where the film's voltage is a state rather than the drive's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circuit: Option<CircuitTable>,
    /// The studies, as `[[study]]` tables.
    #[serde(
        rename = "study",
        default,
        skip_deserializing,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub studies: Vec<Study>,
    /// The directory that relative paths of the scene (data files) start from.
    #[serde(skip)]
    pub directory: Option<PathBuf>,
}

/// The scene as read, before its studies are parsed one by one (so that an error in a study
/// names it).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    actuator: ActuatorTable,
    material: MaterialTable,
    #[serde(default)]
    damping: Option<DampingTable>,
    #[serde(default)]
    solver: Option<SolverTable>,
    #[serde(default)]
    drive: Option<DriveTable>,
    #[serde(default)]
    circuit: Option<toml::Table>,
    #[serde(default)]
    study: Vec<toml::Table>,
}

/// The largest scene file read, in bytes: a scene is a few kilobytes, and a larger file is a
/// mistake rather than a scene.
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

    /// Reads a scene file (`-`: standard input), at most [`MAX_SCENE_BYTES`] whatever the file
    /// is; relative data paths of its studies start from the file's directory.
    pub fn read(path: &Path) -> Result<Self, SceneError> {
        let bytes = crate::files::read_bounded(path, MAX_SCENE_BYTES as u64).map_err(|e| {
            SceneError::Unreadable {
                path: path.display().to_string(),
                reason: e.to_string(),
            }
        })?;
        let mut scene = Self::from_bytes(&bytes)?;
        if path != Path::new("-") {
            scene.directory = path.parent().map(Path::to_path_buf);
        }
        Ok(scene)
    }

    /// Parses a scene from TOML text. Every table that is present is checked, even one the
    /// analysis at hand will not read: a wrong value is an error wherever it stands.
    pub fn from_toml(text: &str) -> Result<Self, SceneError> {
        let raw: RawScene =
            toml::from_str(text).map_err(|e| SceneError::Parse(one_line(&e.to_string())))?;
        let studies = raw
            .study
            .into_iter()
            .enumerate()
            .map(|(i, t)| Study::from_table(t).map_err(|e| e.under(&format!("study[{i}]"))))
            .collect::<Result<Vec<_>, _>>()?;
        let scene = Self {
            actuator: raw.actuator,
            material: raw.material,
            damping: raw.damping,
            solver: raw.solver,
            drive: raw.drive,
            circuit: raw.circuit.map(CircuitTable::from_table).transpose()?,
            studies,
            directory: None,
        };
        scene.validate()?;
        Ok(scene)
    }

    /// Checks every table that is present.
    pub fn validate(&self) -> Result<(), SceneError> {
        // The design, whatever the films' shape.
        Actuator::new(self.geometry()?, self.material()?).map_err(dynamics_error)?;
        if self.actuator.shape == FilmShape::Membrane {
            self.membrane_actuator()?;
        }
        self.branches()?;
        if self.actuator.mass.is_some() {
            self.mass("")?;
        }
        if self.damping.is_some() {
            self.damping()?;
        }
        self.solver()?;
        self.circuit()?;
        if let Some(d) = self.drive {
            for (key, v) in [("bias", d.bias), ("amplitude", d.amplitude)] {
                if let Some(v) = v {
                    dea_numerics::check::finite(key, v).map_err(|e| parameter("drive", e))?;
                }
            }
            if let Some(f) = d.frequency {
                dea_numerics::check::positive("frequency", f).map_err(|e| parameter("drive", e))?;
            }
        }
        let mut names = std::collections::BTreeSet::new();
        for (i, s) in self.studies.iter().enumerate() {
            if !names.insert(s.name.as_str()) {
                return Err(SceneError::invalid(
                    format!("study[{i}].name"),
                    format!("{:?}", s.name),
                    "unique among the scene's studies",
                ));
            }
        }
        Ok(())
    }

    /// The scene as TOML text.
    pub fn to_toml(&self) -> Result<String, SceneError> {
        toml::to_string(self).map_err(|e| SceneError::Parse(e.to_string()))
    }

    /// The paper's actuator with the damping of Fig. 6 and no studies.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            actuator: ActuatorTable {
                geometry: Geometry::paper().into(),
                mass: Some(0.01516),
                shape: FilmShape::Cone,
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
            drive: None,
            circuit: None,
            studies: Vec::new(),
            directory: None,
        }
    }

    /// The geometry of `[actuator]`.
    pub fn geometry(&self) -> Result<Geometry, SceneError> {
        Geometry::new(self.actuator.geometry).map_err(geometry_error)
    }

    /// The material of `[material]`: the preset, with any field given overriding it.
    pub fn material(&self) -> Result<Material, SceneError> {
        let t = &self.material;
        let base = match t.preset.as_deref() {
            None => None,
            Some(name) => Some(Material::preset(name).ok_or_else(|| {
                SceneError::invalid(
                    "material.preset",
                    format!("{name:?}"),
                    format!("one of {:?}", Material::PRESETS),
                )
            })?),
        };
        let need = |v: Option<f64>, from_base: Option<f64>, key: &str| {
            v.or(from_base)
                .ok_or_else(|| SceneError::missing(key, "needed when no preset gives it"))
        };
        let base_model = base.map(|m| match m.elastic() {
            ElasticModel::Gent(_) => "gent",
            ElasticModel::NeoHookean(_) => "neo-hookean",
        });
        let base_j = base.and_then(|m| match m.elastic() {
            ElasticModel::Gent(g) => Some(g.limiting_stretch()),
            ElasticModel::NeoHookean(_) => None,
        });
        let model = t.model.as_deref().or(base_model).unwrap_or("gent");
        let mu = need(
            t.shear_modulus,
            base.map(|m| m.elastic().shear_modulus()),
            "material.shear_modulus",
        )?;
        let elastic = match model {
            "gent" => {
                let j = need(t.limiting_stretch, base_j, "material.limiting_stretch")?;
                ElasticModel::Gent(Gent::new(mu, j).map_err(material_error)?)
            }
            "neo-hookean" => {
                if let Some(j) = t.limiting_stretch {
                    return Err(SceneError::invalid(
                        "material.limiting_stretch",
                        j,
                        "absent for model = \"neo-hookean\"",
                    ));
                }
                ElasticModel::NeoHookean(NeoHookean::new(mu).map_err(material_error)?)
            }
            other => {
                return Err(SceneError::invalid(
                    "material.model",
                    format!("{other:?}"),
                    "\"gent\" or \"neo-hookean\"",
                ));
            }
        };
        let eps = need(
            t.relative_permittivity,
            base.map(|m| m.relative_permittivity()),
            "material.relative_permittivity",
        )?;
        let eb = need(
            t.breakdown_strength,
            base.map(|m| m.breakdown().strength()),
            "material.breakdown_strength",
        )?;
        let n = need(
            t.breakdown_exponent,
            base.map(|m| m.breakdown().exponent()),
            "material.breakdown_exponent",
        )?;
        let breakdown = BreakdownLaw::new(eb, n).map_err(material_error)?;
        Material::new(elastic, eps, breakdown).map_err(material_error)
    }

    /// The actuator: geometry and material. A static analysis needs no more.
    pub fn actuator(&self) -> Result<Actuator, SceneError> {
        self.cone_only()?;
        Actuator::new(self.geometry()?, self.material()?).map_err(dynamics_error)
    }

    /// `actuator.shape`.
    #[must_use]
    pub fn shape(&self) -> FilmShape {
        self.actuator.shape
    }

    /// Refuses a membrane scene, naming `actuator.shape`: what the cone's force law
    /// (`Actuator`) answers, the membrane does not yet.
    pub(crate) fn cone_only(&self) -> Result<(), SceneError> {
        match self.actuator.shape {
            FilmShape::Cone => Ok(()),
            FilmShape::Membrane => Err(SceneError::invalid(
                "actuator.shape",
                "\"membrane\"",
                format!("\"cone\" for this analysis ({MEMBRANE_ANSWERS})"),
            )),
        }
    }

    /// The actuator with both films as membranes (whatever `actuator.shape` says). A
    /// viscoelastic film is refused, naming `actuator.shape`: its internal states would vary
    /// along the meridian.
    pub fn membrane_actuator(&self) -> Result<MembraneActuator, SceneError> {
        if self.is_viscous() {
            return Err(SceneError::invalid(
                "actuator.shape",
                "\"membrane\"",
                "\"cone\" for a viscoelastic film ([[material.branch]]): a membrane's branches would vary along its meridian",
            ));
        }
        MembraneActuator::new(&self.geometry()?, &self.material()?).map_err(membrane_error)
    }

    /// The damping law of `[damping]`: exactly one of `coefficient` and `polynomial`.
    pub fn damping(&self) -> Result<Damping, SceneError> {
        let missing = || {
            SceneError::missing(
                "damping",
                "a dynamic analysis needs [damping] with coefficient or polynomial",
            )
        };
        let t = self.damping.as_ref().ok_or_else(missing)?;
        let law = match (t.coefficient, &t.polynomial) {
            (Some(z), None) => Damping::Constant(z),
            (None, Some(c)) => Damping::Polynomial(c.clone()),
            (None, None) => return Err(missing()),
            (Some(_), Some(_)) => {
                return Err(SceneError::invalid(
                    "damping",
                    "both coefficient and polynomial",
                    "one of coefficient and polynomial",
                ));
            }
        };
        law.validate().map_err(dynamics_error)?;
        Ok(law)
    }

    /// The oscillator (actuator and `actuator.mass`): what a small-signal analysis needs.
    pub fn oscillator(&self, why: &str) -> Result<Oscillator, SceneError> {
        self.elastic_only("an elastic oscillator")?;
        Oscillator::new(self.actuator()?, self.mass(why)?).map_err(dynamics_error)
    }

    /// The model for dynamic analyses: actuator, `actuator.mass` and `[damping]`, the film's
    /// voltage the drive's. A scene with a `[circuit]` is refused here: its dynamics are
    /// [`Scene::circuit_model`]'s.
    pub fn model(&self) -> Result<Model, SceneError> {
        if self.circuit.is_some() {
            return Err(SceneError::invalid(
                "circuit",
                "(a driving circuit)",
                CIRCUIT_ANSWERS,
            ));
        }
        self.motion_model()
    }

    pub(crate) fn motion_model(&self) -> Result<Model, SceneError> {
        self.elastic_only("the elastic dynamics")?;
        let mass = self.mass("a dynamic analysis needs the block mass")?;
        Model::new(self.actuator()?, mass, self.damping()?).map_err(dynamics_error)
    }

    /// `actuator.mass`, in kg: present (`why` says what needs it), finite and positive.
    pub fn mass(&self, why: &str) -> Result<f64, SceneError> {
        let mass = self
            .actuator
            .mass
            .ok_or_else(|| SceneError::missing("actuator.mass", why))?;
        dea_numerics::check::positive("mass", mass).map_err(|e| parameter("actuator", e))
    }

    /// The solver options: `[solver]`, or the defaults.
    pub fn solver(&self) -> Result<SolverOptions, SceneError> {
        let table = self.solver.unwrap_or_default();
        let o = table.options();
        o.validate().map_err(|e| match e {
            dea_dynamics::DynamicsError::InvalidParameter(p) => parameter("solver", p),
            other => SceneError::Dynamics(other),
        })?;
        self.tolerance()?;
        Ok(o)
    }

    /// The study named `name`.
    pub fn study(&self, name: &str) -> Result<&Study, SceneError> {
        self.studies.iter().find(|s| s.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.studies.iter().map(|s| s.name.as_str()).collect();
            SceneError::invalid(
                "study.name",
                format!("{name:?}"),
                format!("the name of a study of the scene ({names:?})"),
            )
        })
    }
}

/// One `[[material.branch]]` table: a Maxwell branch of both films.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BranchTable {
    /// μβ, in Pa.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<f64>,
    /// Jβ of a Gent spring; absent for a neo-Hookean one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limiting_stretch: Option<f64>,
    /// τβ = ηβ/μβ, in s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relaxation_time: Option<f64>,
}
