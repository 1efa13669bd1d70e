//! Viscoelastic films in a scene: the `[[material.branch]]` tables (or a viscoelastic preset's
//! branches), the viscous model, and the refusal of the analyses that have only the elastic
//! model, so that no branch is ever silently dropped.

use dea_dynamics::{Model, ViscousActuator, ViscousModel};
use dea_material::{ElasticModel, Gent, MaxwellBranch, NeoHookean, StrainEnergy};

use crate::SceneError;
use crate::error::dynamics_error;
/// The `[[material.branch]]` table, a table of the scene file ([`crate::scene`]).
pub use crate::scene::BranchTable;
use crate::scene::Scene;

impl Scene {
    /// The film's Maxwell branches: the `[[material.branch]]` tables, or the preset's where
    /// there are none; empty for an elastic film. Errors name `material.branch[i].KEY`.
    pub fn branches(&self) -> Result<Vec<MaxwellBranch>, SceneError> {
        self.branch_tables()
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let at = |k: &str| format!("material.branch[{i}].{k}");
                let need = |v: Option<f64>, k: &str| {
                    v.ok_or_else(|| SceneError::missing(at(k), "every branch has it"))
                };
                let mu = need(b.shear_modulus, "shear_modulus")?;
                let tau = need(b.relaxation_time, "relaxation_time")?;
                let named = |e: dea_material::MaterialError| match e {
                    dea_material::MaterialError::InvalidParameter(p) => {
                        SceneError::invalid(at(p.name), p.value, p.requirement)
                    }
                    other => SceneError::Material(other).under(&format!("material.branch[{i}]")),
                };
                let spring = match b.limiting_stretch {
                    Some(j) => ElasticModel::Gent(Gent::new(mu, j).map_err(named)?),
                    None => ElasticModel::NeoHookean(NeoHookean::new(mu).map_err(named)?),
                };
                MaxwellBranch::new(spring, tau).map_err(named)
            })
            .collect()
    }

    /// The branch tables in force: the scene's, or its preset's.
    pub(crate) fn branch_tables(&self) -> Vec<BranchTable> {
        if !self.material.branches.is_empty() {
            return self.material.branches.clone();
        }
        self.material
            .preset
            .as_deref()
            .and_then(dea_material::viscous::preset_branches)
            .unwrap_or_default()
            .iter()
            .map(|b| BranchTable {
                shear_modulus: Some(b.spring().shear_modulus()),
                limiting_stretch: match b.spring() {
                    ElasticModel::Gent(g) => Some(g.limiting_stretch()),
                    ElasticModel::NeoHookean(_) => None,
                },
                relaxation_time: Some(b.relaxation_time()),
            })
            .collect()
    }

    /// Whether the film is viscoelastic (has branches).
    #[must_use]
    pub fn is_viscous(&self) -> bool {
        !self.branch_tables().is_empty()
    }

    /// The viscous actuator: the actuator with the branches, what a static question of a
    /// viscous film needs (no mass, no damping law).
    pub fn viscous_actuator(&self) -> Result<ViscousActuator, SceneError> {
        let branches = self.branches()?;
        if branches.is_empty() {
            return Err(SceneError::missing(
                "material.branch",
                "a viscoelastic analysis needs [[material.branch]] tables (or a viscoelastic preset)",
            ));
        }
        ViscousActuator::new(self.actuator()?, branches).map_err(dynamics_error)
    }

    /// The viscoelastic model: the elastic model ([`Scene::model`]'s parts) with the branches.
    pub fn viscous_model(&self) -> Result<ViscousModel, SceneError> {
        let mass = self.mass("a dynamic analysis needs the block mass")?;
        let model = Model::new(self.actuator()?, mass, self.damping()?).map_err(dynamics_error)?;
        let branches = self.branches()?;
        if branches.is_empty() {
            return Err(SceneError::missing(
                "material.branch",
                "a viscoelastic analysis needs [[material.branch]] tables (or a viscoelastic preset)",
            ));
        }
        ViscousModel::new(model, branches).map_err(dynamics_error)
    }

    /// Refuses a viscous scene for an analysis that has only the elastic model (`what`).
    pub(crate) fn elastic_only(&self, what: &str) -> Result<(), SceneError> {
        if self.is_viscous() {
            return Err(SceneError::invalid(
                "material.branch",
                format!("({} branches)", self.branch_tables().len()),
                format!(
                    "none for {what}: a viscoelastic film has creep, its modes and its static limits so far (docs/dynamics.md)"
                ),
            ));
        }
        Ok(())
    }

    /// The solver of a viscous analysis: the scene's `[solver]`, with its method chosen where
    /// the scene names none, by the branches' stiffness: BDF where the fastest branch relaxes
    /// in under a thousandth of the natural period (where an explicit method's stability limit,
    /// not its accuracy, sets the step), the default explicit method otherwise
    /// (docs/performance.md, "Viscous films").
    pub fn viscous_solver(&self) -> Result<dea_dynamics::SolverOptions, SceneError> {
        let mut o = self.solver()?;
        if self.solver.and_then(|t| t.method).is_none() {
            let a = self.actuator()?;
            let k = a
                .stiffness(a.reference_position(), 0.0)
                .map_err(dynamics_error)?;
            let m = self.mass("a dynamic analysis needs the block mass")?;
            let period = std::f64::consts::TAU * (m / k.max(f64::MIN_POSITIVE)).sqrt();
            let fastest = self
                .branches()?
                .iter()
                .map(MaxwellBranch::relaxation_time)
                .fold(f64::INFINITY, f64::min);
            if fastest < 1e-3 * period {
                o.method = dea_dynamics::Method::Bdf;
            }
        }
        Ok(o)
    }

    /// The options of a viscous frequency response by `method`: shooting with
    /// [`Scene::viscous_solver`], and harmonic balance whose stability integration uses that
    /// solver's method at the library's default tolerances.
    pub fn viscous_response_options(
        &self,
        method: dea_analysis::response::SteadyMethod,
    ) -> Result<dea_analysis::viscous::ViscousResponseOptions, SceneError> {
        use dea_analysis::viscous::{
            ViscousHarmonicOptions, ViscousResponseOptions, ViscousShootingOptions,
        };
        let solver = self.viscous_solver()?;
        let harmonic = ViscousHarmonicOptions::default();
        Ok(ViscousResponseOptions {
            method,
            shooting: ViscousShootingOptions {
                solver,
                ..ViscousShootingOptions::default()
            },
            harmonic: ViscousHarmonicOptions {
                stability_solver: dea_dynamics::SolverOptions {
                    method: solver.method,
                    ..harmonic.stability_solver
                },
                ..harmonic
            },
        })
    }
}
