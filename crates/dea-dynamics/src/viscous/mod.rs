//! A viscoelastic actuator: the elastic [`Model`] with Maxwell branches in both films
//! (`dea_material::viscous`), and what they add to the force balance.
//!
//! **State.** Each branch of each film carries its viscous stretches ξ1 (radial) and ξ2
//! (hoop); the state holds them as z = ln ξ − ln ξref, four numbers a branch (active radial,
//! active hoop, passive radial, passive hoop), zero where the branches are relaxed at the
//! reference position D0 (ξref = the film's stretches at D0: the films were pre-stretched long
//! before use). The spring of a branch then sees the elastic stretches
//!
//! ```text
//! ln λ1e = ln λr(D) − ln λr(D0) − z1,    ln λ2e = −z2      (the hoop stretch stays at the pre-stretch)
//! ```
//!
//! **Force.** Each branch adds its radial stress to its film's pull, 2π A H0 σ1β sin θ /
//! (λr λc) (Eq. 2 with the total stretches for the thickness), so the restoring force is
//! R = R_elastic(D, Φ) + Σβ [active − passive]; it is ∂/∂D at fixed z of the free energy
//! Π = Π_elastic + Σβ (Va Wβ(active) + Vp Wβ(passive)), as the tests check.
//!
//! **Model only what a scene requires**: an elastic scene never builds a [`ViscousModel`], and
//! its ODE keeps two states.

mod flow;
mod run;
mod system;

pub use flow::{ViscousFlowMap, viscous_flow_map};
pub use run::{ViscousTrajectory, simulate_viscous};

use dea_geometry::Cone;
use dea_material::MaxwellBranch;
use serde::Serialize;

use crate::{Actuator, DynamicsError, Model};

/// The most branches a viscous model may have: one relaxation time a decade over six decades
/// is more than any published fit of an acrylic or silicone film uses (VHB 4910: three).
pub const MAX_BRANCHES: usize = 6;

/// The internal states of [`MAX_BRANCHES`] branches.
pub(crate) const MAX_INTERNAL: usize = 4 * MAX_BRANCHES;

/// An actuator whose films carry Maxwell branches: what the static questions of a viscous
/// film need (no mass, no damping law).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViscousActuator {
    actuator: Actuator,
    branches: Vec<MaxwellBranch>,
    /// ln λr(D0) of the active and the passive film.
    #[serde(skip)]
    reference: [f64; 2],
}

/// A viscous actuator with what its motion needs: the elastic [`Model`] (block mass, damping
/// law) and the branches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViscousModel {
    model: Model,
    film: ViscousActuator,
}

impl ViscousModel {
    /// `model` with `branches` (1 to [`MAX_BRANCHES`]) in both films, relaxed at D0.
    pub fn new(model: Model, branches: Vec<MaxwellBranch>) -> Result<Self, DynamicsError> {
        Ok(Self {
            film: ViscousActuator::new(*model.actuator(), branches)?,
            model,
        })
    }

    /// The elastic model (the equilibrium spring, the mass and the damping law).
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The viscous actuator (the films with their branches).
    #[must_use]
    pub fn film(&self) -> &ViscousActuator {
        &self.film
    }

    /// The branches.
    #[must_use]
    pub fn branches(&self) -> &[MaxwellBranch] {
        self.film.branches()
    }

    /// The number of internal states, 4 a branch.
    #[must_use]
    pub fn internal_states(&self) -> usize {
        self.film.internal_states()
    }

    /// [`ViscousActuator::relaxed_at`].
    pub fn relaxed_at(&self, position: f64) -> Result<Vec<f64>, DynamicsError> {
        self.film.relaxed_at(position)
    }

    /// [`ViscousActuator::branch_forces`].
    pub fn branch_forces(
        &self,
        position: f64,
        internal: &[f64],
    ) -> Result<BranchForces, DynamicsError> {
        self.film.branch_forces(position, internal)
    }

    /// [`ViscousActuator::restoring_force`].
    pub fn restoring_force(
        &self,
        position: f64,
        voltage: f64,
        internal: &[f64],
    ) -> Result<f64, DynamicsError> {
        self.film.restoring_force(position, voltage, internal)
    }
}

/// What the branches add at one state: the force, its derivatives and the flow rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchForces {
    /// The branches' part of R, in N.
    pub force: f64,
    /// Its derivative in D at fixed z, in N/m.
    pub d_position: f64,
    /// Its derivatives in each internal state, in N.
    pub d_internal: [f64; MAX_INTERNAL],
    /// dz/dt of each internal state, in 1/s.
    pub rates: [f64; MAX_INTERNAL],
    /// ∂(dz/dt)/∂D, in 1/(m s).
    pub rates_d_position: [f64; MAX_INTERNAL],
    /// ∂(dz_i/dt)/∂z_j within each (branch, film) pair: entry i holds the row of state i
    /// against the pair's two states.
    pub rates_d_internal: [[f64; 2]; MAX_INTERNAL],
    /// The branches' hoop stress in the active film, Σβ σ2β, in Pa (for loss of tension).
    pub active_hoop_stress: f64,
    /// Σβ (Va Wβ + Vp Wβ), the energy the branches' springs store, in J.
    pub energy: f64,
    /// The power the dashpots dissipate, in W.
    pub dissipation: f64,
}

impl ViscousActuator {
    /// `actuator` with `branches` (1 to [`MAX_BRANCHES`]) in both films, relaxed at D0.
    pub fn new(actuator: Actuator, branches: Vec<MaxwellBranch>) -> Result<Self, DynamicsError> {
        if branches.is_empty() || branches.len() > MAX_BRANCHES {
            return Err(DynamicsError::BranchCount {
                count: branches.len(),
                max: MAX_BRANCHES,
            });
        }
        let d0 = actuator.reference_position();
        let g = actuator.geometry();
        let reference = [
            g.active_cone(d0)?.radial_stretch.ln(),
            g.passive_cone(d0)?.radial_stretch.ln(),
        ];
        Ok(Self {
            actuator,
            branches,
            reference,
        })
    }

    /// The elastic actuator (the equilibrium spring alone: the relaxed film).
    #[must_use]
    pub fn actuator(&self) -> &Actuator {
        &self.actuator
    }

    /// The branches.
    #[must_use]
    pub fn branches(&self) -> &[MaxwellBranch] {
        &self.branches
    }

    /// The number of internal states, 4 a branch.
    #[must_use]
    pub fn internal_states(&self) -> usize {
        4 * self.branches.len()
    }

    /// The internal states (z = ln ξ − ln ξref) of branches relaxed at position D (m): zero at
    /// D0.
    pub fn relaxed_at(&self, position: f64) -> Result<Vec<f64>, DynamicsError> {
        let g = self.actuator.geometry();
        let ra = g.active_cone(position)?.radial_stretch.ln() - self.reference[0];
        let rp = g.passive_cone(position)?.radial_stretch.ln() - self.reference[1];
        Ok(self
            .branches
            .iter()
            .flat_map(|_| [ra, 0.0, rp, 0.0])
            .collect())
    }

    /// What the branches add with the block at D (`position`, m) and internal states
    /// `internal` (z, 4 a branch).
    pub fn branch_forces(
        &self,
        position: f64,
        internal: &[f64],
    ) -> Result<BranchForces, DynamicsError> {
        debug_assert_eq!(internal.len(), self.internal_states());
        let g = self.actuator.geometry();
        let films = [g.active_cone(position)?, g.passive_cone(position)?];
        let two_pi_a_h0 = 2.0 * std::f64::consts::PI * g.block_radius() * g.thickness();
        let volumes = [
            g.reference_volume(g.active_prestretch()),
            g.reference_volume(g.passive_prestretch()),
        ];
        let mut out = BranchForces {
            force: 0.0,
            d_position: 0.0,
            d_internal: [0.0; MAX_INTERNAL],
            rates: [0.0; MAX_INTERNAL],
            rates_d_position: [0.0; MAX_INTERNAL],
            rates_d_internal: [[0.0; 2]; MAX_INTERNAL],
            active_hoop_stress: 0.0,
            energy: 0.0,
            dissipation: 0.0,
        };
        for (b, branch) in self.branches.iter().enumerate() {
            for (f, cone) in films.iter().enumerate() {
                let i = 4 * b + 2 * f;
                let sign = if f == 0 { 1.0 } else { -1.0 };
                film_branch(
                    branch,
                    cone,
                    self.reference[f],
                    [internal[i], internal[i + 1]],
                    sign * two_pi_a_h0,
                    volumes[f],
                    i,
                    f == 0,
                    &mut out,
                )?;
            }
        }
        Ok(out)
    }

    /// R(D, Φ) with the branches at internal states z, in N.
    pub fn restoring_force(
        &self,
        position: f64,
        voltage: f64,
        internal: &[f64],
    ) -> Result<f64, DynamicsError> {
        Ok(self.actuator.restoring_force(position, voltage)?
            + self.branch_forces(position, internal)?.force)
    }
}

/// One branch of one film: its force (with `scale` = ±2π A H0, + for the active film), its
/// derivatives, its flow rates and their derivatives into the states `i`, `i + 1` of `out`.
#[allow(clippy::too_many_arguments)]
fn film_branch(
    branch: &MaxwellBranch,
    cone: &Cone,
    reference: f64,
    z: [f64; 2],
    scale: f64,
    volume: f64,
    i: usize,
    active: bool,
    out: &mut BranchForces,
) -> Result<(), DynamicsError> {
    let l1 = cone.radial_stretch;
    let rho = l1.ln() - reference;
    let d_rho = cone.d_radial_stretch / l1;
    let (e1, e2) = ((rho - z[0]).exp(), (-z[1]).exp());
    let st = branch.state(e1, e2)?;
    let [s1, s2] = st.stresses;
    let k = scale / cone.hoop_stretch;
    let st_ = cone.sin_theta;
    out.force += k * s1 * st_ / l1;
    out.d_position += k
        * (st.stiffness[0][0] * d_rho * st_ / l1 - s1 * cone.d_radial_stretch * st_ / (l1 * l1)
            + s1 * cone.d_sin_theta / l1);
    out.d_internal[i] = -k * st.stiffness[0][0] * st_ / l1;
    out.d_internal[i + 1] = -k * st.stiffness[0][1] * st_ / l1;
    let r = branch.rates_of(st.stresses);
    // d r / d σ = [[2, −1], [−1, 2]] / 6η.
    let c = 1.0 / (6.0 * branch.viscosity());
    let dr = |ds: [f64; 2]| [c * (2.0 * ds[0] - ds[1]), c * (2.0 * ds[1] - ds[0])];
    let by_d = dr([st.stiffness[0][0] * d_rho, st.stiffness[1][0] * d_rho]);
    let by_z1 = dr([-st.stiffness[0][0], -st.stiffness[1][0]]);
    let by_z2 = dr([-st.stiffness[0][1], -st.stiffness[1][1]]);
    out.rates[i] = r[0];
    out.rates[i + 1] = r[1];
    out.rates_d_position[i] = by_d[0];
    out.rates_d_position[i + 1] = by_d[1];
    out.rates_d_internal[i] = [by_z1[0], by_z2[0]];
    out.rates_d_internal[i + 1] = [by_z1[1], by_z2[1]];
    if active {
        out.active_hoop_stress += s2;
    }
    out.energy += volume * branch.energy(e1, e2)?;
    out.dissipation += volume * branch.dissipation(r);
    Ok(())
}
