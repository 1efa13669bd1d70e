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

use std::cell::RefCell;

use dea_material::{ElasticModel, Material, MaterialError, StrainEnergy};
use dea_numerics::{ParameterError, check};
use dea_ode::{End, Ode, Settings, StepError, rk8};
use thiserror::Error;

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

/// One film between the block's rim (radius A) and the frame (radius B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneFilm {
    elastic: ElasticModel,
    permittivity: f64,
    thickness: f64,
    prestretch: f64,
    inner: f64,
    outer: f64,
}

/// The state along the meridian, in ρ = R/R_b (R_b = B/λ, the frame's reference radius):
/// λ1, λ2, φ, the drop ∫ λ1 sin φ dρ (in units of R_b) and the energy ∫ ρ W̃/μ dρ.
const STATES: usize = 5;

/// The membrane equations of a film at one voltage, in ρ.
struct Meridian<'f> {
    film: &'f MembraneFilm,
    /// ε Φ² / H0², in Pa.
    maxwell: f64,
    failed: RefCell<Option<Slack>>,
}

/// The nominal stresses (s1, s2) and ∂s1/∂λ1, ∂s1/∂λ2 of W̃ at (λ1, λ2).
fn stresses(
    elastic: &ElasticModel,
    maxwell: f64,
    l1: f64,
    l2: f64,
) -> Result<[f64; 4], MaterialError> {
    let [w1, w2] = elastic.gradient(l1, l2)?;
    let w11 = elastic.second_derivative_11(l1, l2)?;
    let w12 = elastic.second_derivative_12(l1, l2)?;
    Ok([
        w1 - maxwell * l1 * l2 * l2,
        w2 - maxwell * l1 * l1 * l2,
        w11 - maxwell * l2 * l2,
        w12 - 2.0 * maxwell * l1 * l2,
    ])
}

impl Meridian<'_> {
    fn fail(&self, why: Slack) {
        let mut failed = self.failed.borrow_mut();
        if failed.is_none() {
            *failed = Some(why);
        }
    }
}

impl Ode<STATES> for Meridian<'_> {
    fn derivative(&self, rho: f64, y: &[f64; STATES], dy: &mut [f64; STATES]) {
        let [l1, l2, phi, _, _] = *y;
        let film = self.film;
        let [s1, s2, s11, s12] = match stresses(&film.elastic, self.maxwell, l1, l2) {
            Ok(s) => s,
            Err(e) => {
                self.fail(Slack::Material(e));
                *dy = [0.0; STATES];
                return;
            }
        };
        if s1 <= 0.0 {
            self.fail(Slack::MeridionalStress);
        } else if s11 <= 0.0 {
            self.fail(Slack::MeridionalStiffness);
        }
        let w = film.elastic.energy(l1, l2).unwrap_or(0.0);
        let (sin, cos) = phi.sin_cos();
        let dl2 = (l1 * cos - l2) / rho;
        let dl1 = (s2 * cos - s1 - rho * s12 * dl2) / (rho * s11);
        let mu = film.elastic.shear_modulus();
        *dy = [
            dl1,
            dl2,
            -s2 * sin / (rho * s1),
            l1 * sin,
            rho * (w - 0.5 * self.maxwell * (l1 * l2).powi(2)) / mu,
        ];
    }

    fn roots(&self, _: f64, _: &[f64; STATES], _: &mut [f64]) {}

    fn failed(&self) -> bool {
        self.failed.borrow().is_some()
    }
}

/// What one shot from the block's rim gives at the frame.
struct Shot {
    /// λ2 at the frame less λ, and D/R_b less the drop.
    residual: [f64; 2],
    /// The energy integral ∫ ρ W̃/μ dρ.
    energy: f64,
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
        let [s1, ..] = stresses(&self.elastic, self.maxwell(voltage), l, l).map_err(|e| {
            MembraneError::NoTautMembrane {
                deflection: 0.0,
                voltage,
                reason: Slack::Material(e),
            }
        })?;
        Ok(s1 * self.thickness / l)
    }

    fn settings(tolerance: f64) -> Settings {
        Settings {
            rtol: tolerance,
            atol: tolerance,
            max_steps: 100_000,
            ..Settings::default()
        }
    }

    /// The state at the block's rim for the unknowns `start`.
    fn initial(&self, start: Start) -> [f64; STATES] {
        [
            start.meridional_stretch,
            self.prestretch,
            start.slope,
            0.0,
            0.0,
        ]
    }

    /// Integrates from the block's rim to the frame, handing the state at each ρ of
    /// `samples` (increasing, inside the span) to `sample`.
    fn integrate(
        &self,
        deflection: f64,
        voltage: f64,
        start: Start,
        tolerance: f64,
        samples: &[f64],
        sample: &mut dyn FnMut(f64, [f64; STATES]),
    ) -> Result<[f64; STATES], MembraneError> {
        let ode = Meridian {
            film: self,
            maxwell: self.maxwell(voltage),
            failed: RefCell::new(None),
        };
        let y0 = self.initial(start);
        let mut last = y0;
        let mut next = 0;
        let (end, _) = rk8::integrate(
            &ode,
            &Self::settings(tolerance),
            y0,
            self.rho_inner(),
            1.0,
            &mut |rho, at| {
                while next < samples.len() && samples[next] <= rho {
                    sample(samples[next], at(samples[next]));
                    next += 1;
                }
                last = at(rho);
            },
        )?;
        if let Some(reason) = ode.failed.into_inner() {
            return Err(MembraneError::NoTautMembrane {
                deflection,
                voltage,
                reason,
            });
        }
        match end {
            End::Reached => Ok(last),
            End::Failed { .. } | End::Root { .. } | End::Paused { .. } => {
                Err(MembraneError::NoTautMembrane {
                    deflection,
                    voltage,
                    reason: Slack::MeridionalStress,
                })
            }
        }
    }

    fn shoot(
        &self,
        deflection: f64,
        voltage: f64,
        start: Start,
        tolerance: f64,
    ) -> Result<Shot, MembraneError> {
        let y = self.integrate(deflection, voltage, start, tolerance, &[], &mut |_, _| {})?;
        Ok(Shot {
            residual: [
                y[1] - self.prestretch,
                deflection / self.reference_outer() - y[3],
            ],
            energy: y[4],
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
        match self.newton(deflection, voltage, options, first) {
            Ok(e) => Ok(e),
            Err(e) if start.is_some() => Err(e),
            Err(_) => self.continued(deflection, voltage, options),
        }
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

    /// Newton's method on the two shooting unknowns from `start`: with its Jacobian where it
    /// carries one (a neighbour's), else with one by forward differences, renewed where a
    /// step does not reduce the residual.
    fn newton(
        &self,
        deflection: f64,
        voltage: f64,
        options: &MembraneOptions,
        start: Start,
    ) -> Result<MembraneEquilibrium, MembraneError> {
        let tol = options.tolerance;
        let norm = |r: [f64; 2]| r[0].abs().max(r[1].abs());
        let shoot = |u: Start| self.shoot(deflection, voltage, u, tol);
        let mut u = start;
        let mut shot = shoot(u)?;
        if norm(shot.residual) <= tol {
            return Ok(self.equilibrium(deflection, voltage, u, &shot, 0));
        }
        // Differences well above the integrator's own noise (its tolerance), well below the
        // unknowns' scale.
        let h = tol.sqrt().max(1e-7);
        let mut jacobian = u.jacobian;
        for iteration in 1..=options.max_iterations {
            let j = match jacobian {
                Some(j) => j,
                None => {
                    let d1 = h * u.meridional_stretch;
                    let a = shoot(u.moved(d1, 0.0))?.residual;
                    let b = shoot(u.moved(0.0, h))?.residual;
                    let r = shot.residual;
                    [
                        [(a[0] - r[0]) / d1, (b[0] - r[0]) / h],
                        [(a[1] - r[1]) / d1, (b[1] - r[1]) / h],
                    ]
                }
            };
            let fresh = jacobian.is_none();
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if !(det.is_finite() && det != 0.0) {
                break;
            }
            let r = shot.residual;
            let du = [
                (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                (j[0][0] * r[1] - j[1][0] * r[0]) / det,
            ];
            // Damped: halve the step until the residual falls (at most 8 times); a carried
            // Jacobian that does not reduce it at the full step is renewed instead.
            let mut step = 1.0;
            let mut accepted = None;
            for _ in 0..if fresh { 8 } else { 1 } {
                let mut trial = u.moved(-step * du[0], -step * du[1]);
                trial.jacobian = Some(j);
                if let Ok(s) = shoot(trial)
                    && norm(s.residual) < norm(r)
                {
                    accepted = Some((trial, s));
                    break;
                }
                step *= 0.5;
            }
            let Some((next, s)) = accepted else {
                if fresh {
                    break;
                }
                jacobian = None;
                continue;
            };
            let moved = (du[0].abs() / u.meridional_stretch).max(du[1].abs()) * step;
            u = next;
            shot = s;
            jacobian = Some(j);
            if norm(shot.residual) <= tol || moved <= tol {
                return Ok(self.equilibrium(deflection, voltage, u, &shot, iteration));
            }
        }
        Err(MembraneError::NotConverged {
            deflection,
            voltage,
            iterations: options.max_iterations,
            residual: norm(shot.residual),
        })
    }

    fn equilibrium(
        &self,
        deflection: f64,
        voltage: f64,
        u: Start,
        shot: &Shot,
        iterations: usize,
    ) -> MembraneEquilibrium {
        let maxwell = self.maxwell(voltage);
        let s1 = stresses(
            &self.elastic,
            maxwell,
            u.meridional_stretch,
            self.prestretch,
        )
        .map_or(f64::NAN, |s| s[0]);
        let rb = self.reference_outer();
        let tau = std::f64::consts::TAU;
        MembraneEquilibrium {
            deflection,
            voltage,
            // F = 2π H0 R s1 sin φ at R = A/λ, any R giving the same.
            force: tau * self.thickness * (self.inner / self.prestretch) * s1 * u.slope.sin(),
            energy: tau * self.thickness * self.elastic.shear_modulus() * rb * rb * shot.energy,
            start: u,
            iterations,
        }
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

    /// The meridian of `equilibrium` at `points` (at least 2) reference radii evenly spaced
    /// from the block's rim to the frame.
    ///
    /// # Errors
    /// As [`MembraneFilm::solve`]'s integration.
    pub fn profile(
        &self,
        equilibrium: &MembraneEquilibrium,
        points: usize,
        tolerance: f64,
    ) -> Result<Vec<MeridianPoint>, MembraneError> {
        let n = points.max(2);
        let a = self.rho_inner();
        #[allow(clippy::cast_precision_loss)]
        let rhos: Vec<f64> = (0..n)
            .map(|k| a + (1.0 - a) * k as f64 / (n - 1) as f64)
            .collect();
        let (d, v) = (equilibrium.deflection, equilibrium.voltage);
        let rb = self.reference_outer();
        let maxwell = self.maxwell(v);
        let mut out = Vec::with_capacity(n);
        let mut push = |rho: f64, y: [f64; STATES]| {
            let [l1, l2, ..] = y;
            let [s1, s2, ..] = stresses(&self.elastic, maxwell, l1, l2).unwrap_or([f64::NAN; 4]);
            out.push(MeridianPoint {
                reference_radius: rho * rb,
                radius: rho * rb * l2,
                height: d - rb * y[3],
                stretch_1: l1,
                stretch_2: l2,
                stress_1: l1 * s1,
                stress_2: l2 * s2,
                field: v * l1 * l2 / self.thickness,
            });
        };
        push(a, self.initial(equilibrium.start));
        self.integrate(d, v, equilibrium.start, tolerance, &rhos[1..], &mut push)?;
        Ok(out)
    }
}
