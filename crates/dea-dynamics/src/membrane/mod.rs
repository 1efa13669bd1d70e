//! One film as an axisymmetric membrane (He, Zhao & Suo, J. Appl. Phys. 106, 083522, 2009),
//! the shape the paper's cone (Eqs. 5–6) approximates.
//!
//! The material point at reference radius R of the unstretched annulus (A/λ ≤ R ≤ B/λ,
//! thickness H0, pre-stretch λ) moves to (r, z). Its stretches are λ1 = √(r′² + z′²) along the
//! meridian and λ2 = r/R around it (′ = d/dR); the film's free energy is
//!
//! ```text
//! Π = ∫ W̃(λ1, λ2) 2π R H0 dR,     W̃ = W(λ1, λ2) − (ε/2) (Φ λ1 λ2 / H0)²
//! ```
//!
//! with W the elastic law and the last term the Maxwell energy of the true field at the
//! voltage Φ (zero on a passive film). With s1 = ∂W̃/∂λ1, s2 = ∂W̃/∂λ2 the nominal stresses and
//! φ the angle of the meridian below the plane (r′ = λ1 cos φ, z′ = −λ1 sin φ), equilibrium
//! without pressure is
//!
//! ```text
//! d(R s1 cos φ)/dR = s2          (radial)
//! d(R s1 sin φ)/dR = 0           (axial: the force on the block, F = 2π H0 R s1 sin φ)
//! ```
//!
//! that is (R s1)′ = s2 cos φ and φ′ = −s2 sin φ / (R s1). With λ2′ = (λ1 cos φ − λ2)/R this
//! is a system in (λ1, λ2, φ), and the drop of the meridian and the energy ride along as
//! quadratures. The block's rim is at (A, D) and the frame at (B, 0): λ2 = λ at both ends,
//! and the drop from one to the other is D. [`MembraneFilm::solve`] shoots from the block's
//! rim with the crate's DOP853 ([`dea_ode::rk8`]), its two unknowns λ1 and φ there found by
//! Newton's method from a neighbouring solution ([`Start`]) or from the small-deflection
//! profile z = D ln(B/r)/ln(B/A).
//!
//! The stresses are σ1 = λ1 s1 and σ2 = λ2 s2 (true), the field E = Φ λ1 λ2 / H0. F is the
//! axial pull of the film on the block towards the frame's plane, positive for D > 0; it is
//! the derivative of the equilibrium energy Π in D.

use dea_material::{BreakdownLaw, ElasticModel, Material, MaterialError};
use dea_numerics::{ParameterError, check};
use dea_ode::StepError;
use thiserror::Error;

pub mod actuator;
mod films;
mod meridian;
mod newton;
mod scan;
pub mod surrogate;

pub use actuator::{MembraneActuator, MembraneBalance};
pub use films::MembraneFilms;
use meridian::nominal;
pub use surrogate::{MembraneSurrogate, SurrogateDomain};

/// Why a membrane has no equilibrium here.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MembraneError {
    /// A parameter is not finite or out of range (`thickness`, `deflection`, `tolerance`, …).
    #[error(transparent)]
    Invalid(#[from] ParameterError),
    /// The frame is not larger than the block.
    #[error("the frame radius {outer} m is not larger than the block radius {inner} m")]
    Annulus {
        /// A, in m.
        inner: f64,
        /// B, in m.
        outer: f64,
    },
    /// The elastic law cannot be evaluated on the way (Gent lock-up), or the meridional
    /// stress or its stiffness in λ1 is not positive somewhere (a slack or unstable film):
    /// the membrane equations have no solution of this kind.
    #[error("no taut membrane at D = {deflection} m, Φ = {voltage} V: {reason}")]
    NoTautMembrane {
        /// D, in m.
        deflection: f64,
        /// Φ, in V.
        voltage: f64,
        /// What failed.
        reason: Slack,
    },
    /// Newton's method on the shooting unknowns did not converge.
    #[error(
        "the membrane at D = {deflection} m, Φ = {voltage} V: Newton's method did not converge in {iterations} iterations (residual {residual:e})"
    )]
    NotConverged {
        /// D, in m.
        deflection: f64,
        /// Φ, in V.
        voltage: f64,
        /// The iterations made.
        iterations: usize,
        /// The last residual, scaled.
        residual: f64,
    },
    /// The surrogate reached its largest orders before its tolerance.
    #[error(
        "the membrane's surrogate did not reach its tolerance at orders {orders_d} in D and {orders_u} in Φ²: error {error:e} of the largest pull"
    )]
    SurrogateNotConverged {
        /// The order in D reached.
        orders_d: usize,
        /// The order in Φ² reached (1 for the passive film's series in D alone).
        orders_u: usize,
        /// Its error (or last coefficients' size), relative to the largest pull.
        error: f64,
    },
    /// The actuator's restoring force does not change sign inside the travel: no position of
    /// the block is in equilibrium under this voltage.
    #[error("no equilibrium of the membrane actuator inside the travel under Φ = {voltage} V")]
    NoEquilibrium {
        /// Φ, in V.
        voltage: f64,
    },
    /// The integrator could not go on.
    #[error(transparent)]
    Integration(#[from] StepError),
}

/// Why the membrane equations fail along the meridian.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Slack {
    /// The elastic law could not be evaluated (lock-up).
    #[error("{0}")]
    Material(MaterialError),
    /// The meridional stress s1 reached zero: the film is slack.
    #[error("the meridional stress reaches zero")]
    MeridionalStress,
    /// ∂s1/∂λ1 reached zero: the film is electromechanically unstable along the meridian.
    #[error("the meridional stiffness ∂s1/∂λ1 reaches zero")]
    MeridionalStiffness,
}

/// How accurately to solve: the integrator's relative tolerance (its absolute tolerance is
/// the same number, every state being of order one) and Newton's on the unknowns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneOptions {
    /// The tolerance, relative (from 1e-14 to 1e-3).
    pub tolerance: f64,
    /// Newton iterations at the most, per solve.
    pub max_iterations: usize,
}

impl Default for MembraneOptions {
    /// A tolerance of 1e-11 (the force to about 1e-10) and 30 iterations.
    fn default() -> Self {
        Self {
            tolerance: 1e-11,
            max_iterations: 30,
        }
    }
}

/// The shooting unknowns at the block's rim: a neighbouring solution's, to start from, with
/// the Jacobian of the shot there (so that a nearby solve needs no new one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    /// λ1 at the block's rim.
    pub meridional_stretch: f64,
    /// φ there, in rad.
    pub slope: f64,
    /// ∂(residuals)/∂(λ1, φ) where known.
    jacobian: Option<[[f64; 2]; 2]>,
}

impl Start {
    /// λ1 and φ (rad) at the block's rim.
    #[must_use]
    pub fn new(meridional_stretch: f64, slope: f64) -> Self {
        Self {
            meridional_stretch,
            slope,
            jacobian: None,
        }
    }

    fn moved(self, d_stretch: f64, d_slope: f64) -> Self {
        Self {
            meridional_stretch: self.meridional_stretch + d_stretch,
            slope: self.slope + d_slope,
            jacobian: None,
        }
    }
}

/// A membrane in equilibrium at one deflection and voltage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneEquilibrium {
    /// D, in m.
    pub deflection: f64,
    /// Φ, in V.
    pub voltage: f64,
    /// F, the film's axial pull on the block towards the frame's plane, in N.
    pub force: f64,
    /// Π, the film's free energy (elastic less the Maxwell term), in J.
    pub energy: f64,
    /// The unknowns found, to start a neighbouring solve from.
    pub start: Start,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// One point of the meridian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeridianPoint {
    /// R, in m, in the unstretched film.
    pub reference_radius: f64,
    /// r, in m.
    pub radius: f64,
    /// z, in m above the frame's plane.
    pub height: f64,
    /// λ1, meridional.
    pub stretch_1: f64,
    /// λ2 = r/R, hoop.
    pub stretch_2: f64,
    /// σ1, true, in Pa.
    pub stress_1: f64,
    /// σ2, true, in Pa.
    pub stress_2: f64,
    /// E = Φ λ1 λ2 / H0, true, in V/m.
    pub field: f64,
}

/// A place on the film: its radius in the unstretched film and now, in m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Place {
    /// R.
    pub reference_radius: f64,
    /// r.
    pub radius: f64,
}

/// How near one equilibrium is to failing anywhere along the meridian: the least true stress
/// (loss of tension where it reaches zero, in either direction) and the largest ratio of the
/// true field to the breakdown field E_B (λ1 λ2)^(1−n) of Eq. 10 applied pointwise
/// (breakdown where it reaches one), each with its place; and the same two limits as voltages
/// at the film's present stretches, the least over the meridian of each point's critical
/// voltage (as the cone's Eqs. 9–10 are at its uniform stretches).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalMargins {
    /// The least of σ1 and σ2 over the meridian, in Pa.
    pub least_stress: f64,
    /// Where it is.
    pub least_stress_at: Place,
    /// The largest E / (E_B (λ1 λ2)^(1−n)) over the meridian.
    pub breakdown_ratio: f64,
    /// Where it is.
    pub breakdown_at: Place,
    /// The least over the meridian of the voltage at which a true stress there would reach
    /// zero at its present stretches, H0/(λ1 λ2) √((min(σ1, σ2) + εE²)/ε), in V (zero where
    /// a stress is not positive even without the field). It equals Φ exactly where the least
    /// stress is zero.
    pub loss_of_tension_voltage: f64,
    /// Where it is.
    pub loss_of_tension_voltage_at: Place,
    /// The least over the meridian of the voltage at which the field there would reach the
    /// breakdown law at its present stretches, E_B (λ1 λ2)^(1−n) H0/(λ1 λ2), in V: Φ over the
    /// point's breakdown ratio, so it equals Φ exactly where the largest ratio is one.
    pub breakdown_voltage: f64,
    /// Where it is.
    pub breakdown_voltage_at: Place,
}

/// One film between the block's rim (radius A) and the frame (radius B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneFilm {
    elastic: ElasticModel,
    permittivity: f64,
    breakdown: BreakdownLaw,
    thickness: f64,
    prestretch: f64,
    inner: f64,
    outer: f64,
}

impl MembraneFilm {
    /// A film of `material`, unstretched thickness H0 (`thickness`, m), equal-biaxial
    /// pre-stretch λ (`prestretch`, at least 1) between the block's rim at A
    /// (`inner_radius`, m) and the frame at B > A (`outer_radius`, m).
    ///
    /// # Errors
    /// [`MembraneError::Invalid`] naming a parameter that is not finite and positive (the
    /// pre-stretch below 1), [`MembraneError::Annulus`] for B ≤ A.
    pub fn new(
        material: &Material,
        thickness: f64,
        prestretch: f64,
        inner_radius: f64,
        outer_radius: f64,
    ) -> Result<Self, MembraneError> {
        check::positive("thickness", thickness)?;
        check::at_least("prestretch", prestretch, 1.0, "finite and at least 1")?;
        check::positive("inner_radius", inner_radius)?;
        check::positive("outer_radius", outer_radius)?;
        if outer_radius <= inner_radius {
            return Err(MembraneError::Annulus {
                inner: inner_radius,
                outer: outer_radius,
            });
        }
        Ok(Self {
            elastic: *material.elastic(),
            permittivity: material.permittivity(),
            breakdown: *material.breakdown(),
            thickness,
            prestretch,
            inner: inner_radius,
            outer: outer_radius,
        })
    }

    /// R_b = B/λ, the frame's radius in the unstretched film, in m.
    fn reference_outer(&self) -> f64 {
        self.outer / self.prestretch
    }

    /// ρ at the block's rim, A/B.
    fn rho_inner(&self) -> f64 {
        self.inner / self.outer
    }

    fn maxwell(&self, voltage: f64) -> f64 {
        self.permittivity * (voltage / self.thickness).powi(2)
    }

    /// The tension of the flat, pre-stretched film at `voltage` (V), per unit length of the
    /// current film, in N/m: T = σ h = s1(λ, λ) H0/λ. Small deflections of any annulus carry
    /// it: F = 2π T D / ln(B/A) + O(D³).
    ///
    /// # Errors
    /// The elastic law's, at a locked pre-stretch.
    pub fn flat_tension(&self, voltage: f64) -> Result<f64, MembraneError> {
        let l = self.prestretch;
        let n = nominal(&self.elastic, self.maxwell(voltage), l, l).map_err(|e| {
            MembraneError::NoTautMembrane {
                deflection: 0.0,
                voltage,
                reason: Slack::Material(e),
            }
        })?;
        Ok(n.s1 * self.thickness / l)
    }

    /// Eq. 10's breakdown voltage of the flat, pre-stretched film, E_B H0 λ^(−2n), in V.
    ///
    /// # Errors
    /// The breakdown law's, for a stretch it cannot take.
    pub fn flat_breakdown_voltage(&self) -> Result<f64, MembraneError> {
        let l = self.prestretch;
        self.breakdown
            .voltage(self.thickness, l, l)
            .map_err(|e| MembraneError::NoTautMembrane {
                deflection: 0.0,
                voltage: 0.0,
                reason: Slack::Material(e),
            })
    }

    /// The small-deflection profile's unknowns at D: the meridian of z = D ln(B/r)/ln(B/A) at
    /// r = A, with the hoop stretch at λ.
    #[must_use]
    pub fn small_deflection_start(&self, deflection: f64) -> Start {
        let slope = (deflection / (self.inner * (self.outer / self.inner).ln())).atan();
        Start::new(self.prestretch / slope.cos(), slope)
    }

    /// The film in equilibrium with the block's rim at height D (`deflection`, m; below the
    /// frame's plane where negative)
    /// under `voltage` (V), by shooting from `start` (a neighbouring solution's unknowns) or,
    /// without one, from the small-deflection profile; where Newton's method does not
    /// converge from there, by continuation in D from the flat film.
    ///
    /// # Errors
    /// [`MembraneError::Invalid`] for a non-finite D or voltage, or a
    /// tolerance out of range; [`MembraneError::NoTautMembrane`] where the film would be
    /// slack, locked or unstable; [`MembraneError::NotConverged`].
    pub fn solve(
        &self,
        deflection: f64,
        voltage: f64,
        options: &MembraneOptions,
        start: Option<Start>,
    ) -> Result<MembraneEquilibrium, MembraneError> {
        check::finite("deflection", deflection)?;
        check::finite("voltage", voltage)?;
        if !(1e-14..=1e-3).contains(&options.tolerance) {
            return Err(
                ParameterError::new("tolerance", options.tolerance, "from 1e-14 to 1e-3").into(),
            );
        }
        let first = start.unwrap_or_else(|| self.small_deflection_start(deflection));
        // A start that Newton's method cannot follow (a neighbour too far, a guess that
        // crosses a slack film) leaves the continuation from the flat film, which answers
        // for itself.
        self.newton(deflection, voltage, options, first)
            .or_else(|_| self.continued(deflection, voltage, options))
    }

    /// Continuation in D from the flat film, in 16 steps, each started from the last two.
    fn continued(
        &self,
        deflection: f64,
        voltage: f64,
        options: &MembraneOptions,
    ) -> Result<MembraneEquilibrium, MembraneError> {
        const STEPS: u32 = 16;
        let mut previous: Option<Start> = None;
        let mut last = self.newton(0.0, voltage, options, self.small_deflection_start(0.0))?;
        for k in 1..=STEPS {
            let d = deflection * f64::from(k) / f64::from(STEPS);
            // A linear extrapolation from the last two solutions.
            let guess = match previous {
                Some(p) => last.start.moved(
                    last.start.meridional_stretch - p.meridional_stretch,
                    last.start.slope - p.slope,
                ),
                None => self.small_deflection_start(d),
            };
            previous = Some(last.start);
            last = self.newton(d, voltage, options, guess)?;
        }
        Ok(last)
    }

    /// ∂F/∂D at `equilibrium`, in N/m, by the central difference of two solves started from
    /// it, D ± 10⁻⁴ (B − A): with the force to about 10⁻¹⁰, to about 10⁻⁶ relative.
    ///
    /// # Errors
    /// As [`MembraneFilm::solve`].
    pub fn stiffness(
        &self,
        equilibrium: &MembraneEquilibrium,
        options: &MembraneOptions,
    ) -> Result<f64, MembraneError> {
        let step = 1e-4 * (self.outer - self.inner);
        let (d, v) = (equilibrium.deflection, equilibrium.voltage);
        let at = |x: f64| -> Result<f64, MembraneError> {
            Ok(self.solve(x, v, options, Some(equilibrium.start))?.force)
        };
        Ok((at(d + step)? - at(d - step)?) / (2.0 * step))
    }
}
