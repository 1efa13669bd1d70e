//! The push-pull force balance: the net axial force of the two films on the block, its
//! stiffness, its potential, the reference position and the exact static inverse.
//!
//! A film pulls the block along its generator with F = 2π A h σr, h = H0 / (λr λc) (Eq. 2).
//! With σr = λr ∂W/∂λr − ε E² and E = Φ λr λc / H0 (Eq. 3), the axial components are
//!
//! ```text
//! Fa sin θa = 2π A H0 [ W₁(λa(r), λa(p)) / λa(p) − ε Φ² λa(r) λa(p) / H0² ] sin θa
//! Fp sin θp = 2π A H0   W₁(λp(r), λp(p)) / λp(p)                          sin θp
//! ```
//!
//! (W₁ = ∂W/∂λ1; for Gent W₁/λc = μ f(λr, λc) with f as in the corrected Eq. 8). This module
//! works with the *restoring force* R(D, Φ) = Fa sin θa − Fp sin θp = M G(D, Φ), in N, which
//! pushes the block back towards smaller D; Eq. 1 is then M D̈ + ζ Ḋ + R(D, Φ) = 0 (Eq. 7).
//! R is affine in Φ²: R = r0(D) + Φ² r1(D), with r1 = −2π A ε λa(r) λa(p) sin θa / H0 ≤ 0, so
//! the voltage that holds the block at D is Φ(D) = √(−r0(D) / r1(D)) (the static inverse).
//!
//! R is the gradient of the potential
//!
//! ```text
//! Π(D, Φ) = Va W(λa(r), λa(p)) + Vp W(λp(r), λp(p)) − Va (ε/2) E²,   V = 2π A H0 w / λpre²
//! ```
//!
//! (R = ∂Π/∂D), so equilibria are the stationary points of Π and are stable where the
//! stiffness ∂R/∂D is positive. None of this needs a mass, a damping law or an ODE solver.

use dea_geometry::{Cone, Geometry};
use dea_material::{Material, MaterialError, StrainEnergy};
use serde::{Deserialize, Serialize};

use dea_numerics::roots::newton_bracketed;

use crate::DynamicsError;

/// A push-pull actuator: geometry and film material, with its admissible travel and reference
/// position computed once when it is built.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Actuator {
    geometry: Geometry,
    material: Material,
    #[serde(skip)]
    travel: (f64, f64),
    #[serde(skip)]
    reference_position: f64,
    #[serde(skip)]
    scales: Scales,
}

/// The constant factors of the force (kept: three divisions in each ODE right-hand side): the
/// pulls' 2π A H0 / λc of the active and the passive film, and the electrical part's
/// 2π A ε λa(p) / H0 (λc, the cone's hoop stretch, is its film's pre-stretch).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Scales {
    pull: [f64; 2],
    electrical: f64,
}

impl Scales {
    fn new(g: &Geometry, m: &Material) -> Self {
        let two_pi_a = 2.0 * std::f64::consts::PI * g.block_radius();
        let h0 = g.thickness();
        Self {
            pull: [g.active_prestretch(), g.passive_prestretch()].map(|pre| two_pi_a * h0 / pre),
            electrical: two_pi_a * m.permittivity() * g.active_prestretch() / h0,
        }
    }
}

/// The parts of the restoring force R = r0 + Φ² r1 and of its derivative in D at one position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceSplit {
    /// r0(D), the restoring force without voltage, in N.
    pub mechanical: f64,
    /// r1(D) ≤ 0, the electrostatic part per volt squared, in N/V².
    pub electrical: f64,
    /// dr0/dD, in N/m.
    pub d_mechanical: f64,
    /// dr1/dD, in N/(m V²).
    pub d_electrical: f64,
    /// The active film's cone.
    pub active: Cone,
    /// The passive film's cone.
    pub passive: Cone,
}

impl ForceSplit {
    /// R(D, Φ) = r0 + Φ² r1, in N.
    #[must_use]
    pub fn restoring_force(&self, voltage: f64) -> f64 {
        self.mechanical + voltage * voltage * self.electrical
    }

    /// The voltage that holds the block here, √(−r0/r1) in V, where one does: r0 > 0 (the
    /// films pull the block back down) and r1 < 0 (the active film is inclined).
    #[must_use]
    pub fn holding_voltage(&self) -> Option<f64> {
        (self.mechanical > 0.0 && self.electrical < 0.0)
            .then(|| (-self.mechanical / self.electrical).sqrt())
    }

    /// ∂R/∂D at voltage Φ, in N/m.
    #[must_use]
    pub fn stiffness(&self, voltage: f64) -> f64 {
        self.d_mechanical + voltage * voltage * self.d_electrical
    }
}

/// Relative tolerance on positions found by root finding, as a fraction of L0.
const POSITION_TOLERANCE: f64 = 1e-14;

impl Actuator {
    /// An actuator from a validated geometry and material. Fails where the films lock up
    /// everywhere on the travel (`NoAdmissiblePosition`).
    ///
    /// # Example
    /// ```
    /// use dea_dynamics::Actuator;
    /// use approx::assert_relative_eq;
    /// let paper = Actuator::paper();
    /// // Equal pre-stretches: the block rests half way, D0 = L0 / 2 = 14 mm.
    /// assert_relative_eq!(paper.reference_position(), 0.014, max_relative = 1e-12);
    /// ```
    pub fn new(geometry: Geometry, material: Material) -> Result<Self, DynamicsError> {
        let travel = admissible_travel(&geometry, &material)?;
        let mut actuator = Self {
            geometry,
            material,
            travel,
            reference_position: f64::NAN,
            scales: Scales::new(&geometry, &material),
        };
        actuator.reference_position = actuator.find_reference_position()?;
        Ok(actuator)
    }

    /// The paper's actuator: [`Geometry::paper`] with [`Material::oppo_band_8003`].
    #[must_use]
    pub fn paper() -> Self {
        // The paper's design is valid; the match keeps a panic off this path all the same.
        match Self::new(Geometry::paper(), Material::oppo_band_8003()) {
            Ok(a) => a,
            Err(_) => unreachable!("the paper's actuator is a valid design"),
        }
    }

    /// The geometry.
    #[must_use]
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The film material (both films are the same film).
    #[must_use]
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// The admissible travel (D_min, D_max), in m: the positions in [0, L0] at which neither
    /// film is at or past the Gent lock-up. The ends are excluded where a film locks up there.
    #[must_use]
    pub fn travel(&self) -> (f64, f64) {
        self.travel
    }

    /// The travel nudged inside by 10⁻⁹ of its length at each end where a film locks up, so
    /// that the force balance can be evaluated at both ends, in m.
    #[must_use]
    pub fn evaluable_travel(&self) -> (f64, f64) {
        let (lo, hi) = self.travel;
        let nudge = 1e-9 * (hi - lo);
        let lo = if self.split(lo).is_ok() {
            lo
        } else {
            lo + nudge
        };
        let hi = if self.split(hi).is_ok() {
            hi
        } else {
            hi - nudge
        };
        (lo, hi)
    }

    /// D0, the reference position of the block without voltage, in m.
    #[must_use]
    pub fn reference_position(&self) -> f64 {
        self.reference_position
    }

    /// The split R = r0 + Φ² r1 of the restoring force at block position D (`position`, m),
    /// with both derivatives. This is the hot path of every analysis: it allocates nothing.
    pub fn split(&self, position: f64) -> Result<ForceSplit, DynamicsError> {
        let g = &self.geometry;
        let active = g.active_cone(position)?;
        let passive = g.passive_cone(position)?;
        let elastic = self.material.elastic();
        let Scales {
            pull: [ka, kp],
            electrical: e,
        } = self.scales;

        // Axial pull of a film without voltage, 2π A H0 W₁ sin θ / λc, and its D-derivative.
        let pull = |c: &Cone, k: f64| -> Result<(f64, f64), MaterialError> {
            let [w1, w11] = elastic.radial_derivatives(c.radial_stretch, c.hoop_stretch)?;
            Ok((
                k * w1 * c.sin_theta,
                k * (w11 * c.d_radial_stretch * c.sin_theta + w1 * c.d_sin_theta),
            ))
        };
        let (fa, dfa) = pull(&active, ka)?;
        let (fp, dfp) = pull(&passive, kp)?;
        Ok(ForceSplit {
            mechanical: fa - fp,
            electrical: -e * active.radial_stretch * active.sin_theta,
            d_mechanical: dfa - dfp,
            d_electrical: -e
                * (active.d_radial_stretch * active.sin_theta
                    + active.radial_stretch * active.d_sin_theta),
            active,
            passive,
        })
    }

    /// (r0, r1) of R(D, Φ) = r0 + Φ² r1 at position D (m), in N and N/V²: the force of
    /// [`Actuator::split`] without its derivatives, bit for bit the same, for a right-hand side
    /// that needs no stiffness.
    pub fn force_terms(&self, position: f64) -> Result<(f64, f64), DynamicsError> {
        let g = &self.geometry;
        let active = g.active_cone(position)?;
        let passive = g.passive_cone(position)?;
        let elastic = self.material.elastic();
        let Scales {
            pull: [ka, kp],
            electrical: e,
        } = self.scales;
        let pull = |c: &Cone, k: f64| -> Result<f64, MaterialError> {
            let w1 = elastic.radial_gradient(c.radial_stretch, c.hoop_stretch)?;
            Ok(k * w1 * c.sin_theta)
        };
        let (fa, fp) = (pull(&active, ka)?, pull(&passive, kp)?);
        Ok((fa - fp, -e * active.radial_stretch * active.sin_theta))
    }

    /// R(D, Φ) = M G(D, Φ), the restoring force on the block in N (positive towards smaller
    /// D), at position D (`position`, m) and voltage Φ (`voltage`, V).
    ///
    /// # Example
    /// ```
    /// use dea_dynamics::Actuator;
    /// use approx::assert_relative_eq;
    /// let a = Actuator::paper();
    /// // No net force at the reference position without voltage.
    /// assert_relative_eq!(a.restoring_force(a.reference_position(), 0.0)?, 0.0, epsilon = 1e-12);
    /// # Ok::<(), dea_dynamics::DynamicsError>(())
    /// ```
    pub fn restoring_force(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError> {
        let v = check_voltage(voltage)?;
        Ok(self.split(position)?.restoring_force(v))
    }

    /// ∂R/∂D, the stiffness of the force balance in N/m at position D (`position`, m) and
    /// voltage Φ (`voltage`, V). An equilibrium is stable where it is positive.
    pub fn stiffness(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError> {
        let v = check_voltage(voltage)?;
        Ok(self.split(position)?.stiffness(v))
    }

    /// Π(D, Φ), the potential of the force balance in J, with R = ∂Π/∂D.
    pub fn potential(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError> {
        let v = check_voltage(voltage)?;
        let g = &self.geometry;
        let active = g.active_cone(position)?;
        let passive = g.passive_cone(position)?;
        let elastic = self.material.elastic();
        let va = g.reference_volume(active.hoop_stretch);
        let vp = g.reference_volume(passive.hoop_stretch);
        let field = self.material.true_field(
            v,
            g.thickness(),
            active.radial_stretch,
            active.hoop_stretch,
        )?;
        Ok(
            va * elastic.energy(active.radial_stretch, active.hoop_stretch)?
                + vp * elastic.energy(passive.radial_stretch, passive.hoop_stretch)?
                - va * 0.5 * self.material.permittivity() * field * field,
        )
    }

    /// Φ(D), the voltage in V that holds the block in equilibrium at D (`position`, m), exactly:
    /// Φ = √(−r0/r1). Defined from the reference position D0 (where it is 0) to the end of the
    /// admissible travel; below D0 it is `BelowReference`.
    ///
    /// # Example
    /// ```
    /// use dea_dynamics::Actuator;
    /// use approx::assert_relative_eq;
    /// let a = Actuator::paper();
    /// let phi = a.static_voltage(0.016)?;
    /// assert_relative_eq!(a.restoring_force(0.016, phi)?, 0.0, epsilon = 1e-12);
    /// # Ok::<(), dea_dynamics::DynamicsError>(())
    /// ```
    pub fn static_voltage(&self, position: f64) -> Result<f64, DynamicsError> {
        let s = self.split(position)?;
        let d0 = self.reference_position;
        if let Some(phi) = s.holding_voltage() {
            return Ok(phi);
        }
        // At D0 itself (to the root finder's tolerance) the voltage is zero.
        if (position - d0).abs() <= 4.0 * POSITION_TOLERANCE * self.geometry.support_length() {
            return Ok(0.0);
        }
        Err(if position < d0 {
            DynamicsError::BelowReference {
                position,
                reference: d0,
            }
        } else {
            DynamicsError::NoStaticVoltage {
                position,
                mechanical: s.mechanical,
            }
        })
    }

    /// D0 by a safeguarded Newton iteration on r0 inside the admissible travel, where r0 < 0 at
    /// the lower end (the passive film pulls the block up) and r0 > 0 at the upper end.
    ///
    /// Bisection halves the bracket when Newton's step is refused: 200 iterations shrink any
    /// travel below the tolerance.
    fn find_reference_position(&self) -> Result<f64, DynamicsError> {
        let tol = POSITION_TOLERANCE * self.geometry.support_length();
        newton_bracketed(
            |d| {
                let s = self.split(d)?;
                Ok((s.mechanical, s.d_mechanical))
            },
            self.travel,
            tol,
            200,
        )
    }

    /// The active film's capacitance C(D) and its slope dC/dD with the block at D (`position`,
    /// m): the capacitance whose ½ C Φ² is the electrostatic energy of the force balance's
    /// potential ([`Actuator::potential`]), so that the electrostatic part of the restoring
    /// force is exactly −½ Φ² dC/dD. With the film's reference volume Va (the cone model's
    /// annulus of width w at radius A) and its true thickness H0/(λ1 λ2),
    /// C = ε Va (λ1 λ2 / H0)², dC/dD = 2 ε Va λ1 λ2² (dλ1/dD) / H0².
    ///
    /// # Example
    /// ```
    /// use dea_dynamics::Actuator;
    /// let a = Actuator::paper();
    /// let c = a.capacitance(a.reference_position())?;
    /// // Under a nanofarad at rest, growing as the block moves away from the active frame.
    /// assert!(c.capacitance > 0.5e-9 && c.capacitance < 1.0e-9 && c.slope > 0.0);
    /// # Ok::<(), dea_dynamics::DynamicsError>(())
    /// ```
    pub fn capacitance(&self, position: f64) -> Result<Capacitance, DynamicsError> {
        let g = &self.geometry;
        let active = g.active_cone(position)?;
        let (l1, l2) = (active.radial_stretch, active.hoop_stretch);
        let h0 = g.thickness();
        let per_volume = self.material.permittivity() * g.reference_volume(l2) / (h0 * h0);
        Ok(Capacitance {
            capacitance: per_volume * (l1 * l2) * (l1 * l2),
            slope: 2.0 * per_volume * l1 * l2 * l2 * active.d_radial_stretch,
            voltage_slope: 0.0,
        })
    }

    /// The critical voltages of the active film with the block at D (`position`, m): loss of
    /// tension (Eq. 9) and electrical breakdown (Eq. 10). The one place that evaluates them
    /// along a path, for the failure walk, the ODE's failure events and the failure check of a
    /// periodic orbit.
    pub fn critical_voltages(&self, position: f64) -> Result<CriticalVoltages, DynamicsError> {
        self.critical_voltages_of(&self.geometry.active_cone(position)?)
    }

    /// [`Actuator::critical_voltages`] for the active film's cone already at hand (a
    /// [`ForceSplit`] carries it), without computing the cone again.
    #[inline]
    pub fn critical_voltages_of(&self, active: &Cone) -> Result<CriticalVoltages, DynamicsError> {
        let h0 = self.geometry.thickness();
        let (l1, l2) = (active.radial_stretch, active.hoop_stretch);
        let m = &self.material;
        Ok(CriticalVoltages {
            loss_of_tension: m.loss_of_tension_voltage(h0, l1, l2)?,
            breakdown: m.breakdown_voltage(h0, l1, l2)?,
        })
    }

    /// Whether |Φ| (`voltage`, V) is certainly below both of [`Actuator::critical_voltages`]
    /// with the block at D (`position`, m), by more than their round-off
    /// ([`Material::holds`]); false where it is not, or where D is outside the travel.
    #[must_use]
    pub fn holds(&self, position: f64, voltage: f64) -> bool {
        self.geometry.active_cone(position).is_ok_and(|c| {
            self.material.holds(
                self.geometry.thickness(),
                c.radial_stretch,
                c.hoop_stretch,
                voltage,
            )
        })
    }
}

/// The active film's capacitance at one block position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Capacitance {
    /// C, in F.
    pub capacitance: f64,
    /// ∂C/∂D, in F/m.
    pub slope: f64,
    /// ∂C/∂(Φ²), in F/V²: zero for the cone, whose stretches depend on D alone; a membrane's
    /// profile, and so its capacitance, changes with the voltage at a fixed D.
    pub voltage_slope: f64,
}

/// The active film's critical voltages at one block position, in V.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriticalVoltages {
    /// Φ_LT, where the hoop stress vanishes (Eq. 9).
    pub loss_of_tension: f64,
    /// Φ_EB, where the field reaches the breakdown law (Eq. 10).
    pub breakdown: f64,
}

impl CriticalVoltages {
    /// Whether a voltage of magnitude |Φ| (`voltage`, V) reaches either.
    #[must_use]
    pub fn reached_by(&self, voltage: f64) -> bool {
        let v = voltage.abs();
        v >= self.loss_of_tension || v >= self.breakdown
    }
}

fn check_voltage(voltage: f64) -> Result<f64, DynamicsError> {
    Ok(dea_numerics::check::finite("voltage", voltage)?)
}

/// The positions in [0, L0] at which neither film is at or past lock-up.
fn admissible_travel(g: &Geometry, m: &Material) -> Result<(f64, f64), DynamicsError> {
    let l0 = g.support_length();
    let elastic = m.elastic();
    // The highest admissible height of a cone of pre-stretch λ: where its radial stretch
    // reaches the lock-up stretch. A film already locked flat has no admissible height.
    let max_height = |pre: f64, film: &'static str| -> Result<f64, DynamicsError> {
        // The flat film must itself be below lock-up.
        elastic.energy(pre, pre).map_err(|e| match e {
            MaterialError::LockUp { invariant, limit } => DynamicsError::PrestretchLocked {
                film,
                prestretch: pre,
                invariant,
                limit,
            },
            other => other.into(),
        })?;
        Ok(match elastic.limit_stretch_1(pre) {
            None => f64::INFINITY,
            Some(limit) => g.height_at_radial_stretch(pre, limit).unwrap_or(0.0),
        })
    };
    let upper = max_height(g.active_prestretch(), "active")?.min(l0);
    let lower = (l0 - max_height(g.passive_prestretch(), "passive")?).max(0.0);
    if lower < upper {
        Ok((lower, upper))
    } else {
        Err(DynamicsError::NoAdmissiblePosition { lower, upper })
    }
}
