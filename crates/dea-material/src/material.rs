//! A dielectric elastomer: elastic law, permittivity and breakdown law, with the film stresses
//! and the two failure voltages of the paper.
//!
//! For an incompressible film with in-plane stretches λ1, λ2, reference thickness H0 and voltage
//! Φ, the current thickness is h = H0 / (λ1 λ2) and the true field is E = Φ λ1 λ2 / H0. The Cauchy
//! stresses (Eq. 3, A3, A4, with the invariant printed correctly; see docs/errata.md) are
//!
//! ```text
//! σi = λi ∂W/∂λi − ε E²,     ε = ε_r ε0
//! ```
//!
//! Loss of tension (Eq. 9) is the voltage at which the hoop stress σ2 reaches zero,
//!
//! ```text
//! Φ_LT = (H0 / (λ1 λ2)) √(λ2 ∂W/∂λ2 / ε)
//! ```
//!
//! which for Gent is exactly the paper's Eq. 9, and breakdown (Eq. 10) is the stretch-dependent
//! law Φ_EB = E_B H0 (λ1 λ2)^(−n), equivalent to a true breakdown field E_B (λ1 λ2)^(1−n).

use serde::{Deserialize, Serialize};

use crate::energy::{check_positive, check_stretch};
use crate::{ElasticModel, Gent, MaterialError, StrainEnergy};

/// The permittivity of vacuum ε0, in F/m (CODATA 2018).
pub const VACUUM_PERMITTIVITY: f64 = 8.854_187_812_8e-12;

/// The stretch-dependent breakdown law of Eq. 10: Φ_EB = E_B H0 (λ1 λ2)^(−n).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BreakdownParameters", into = "BreakdownParameters")]
pub struct BreakdownLaw {
    strength: f64,
    exponent: f64,
}

/// The unchecked fields of a [`BreakdownLaw`], as read from a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BreakdownParameters {
    /// E_B, the breakdown strength of the unstretched film, in V/m.
    pub breakdown_strength: f64,
    /// n, the exponent of Eq. 10, dimensionless.
    pub breakdown_exponent: f64,
}

impl TryFrom<BreakdownParameters> for BreakdownLaw {
    type Error = MaterialError;
    fn try_from(p: BreakdownParameters) -> Result<Self, Self::Error> {
        BreakdownLaw::new(p.breakdown_strength, p.breakdown_exponent)
    }
}

impl From<BreakdownLaw> for BreakdownParameters {
    fn from(b: BreakdownLaw) -> Self {
        Self {
            breakdown_strength: b.strength,
            breakdown_exponent: b.exponent,
        }
    }
}

impl BreakdownLaw {
    /// A breakdown law with strength E_B (`breakdown_strength`, V/m, finite and positive) and
    /// exponent n (`breakdown_exponent`, finite; the paper's 0.52 for OPPO Band 8003).
    pub fn new(strength: f64, exponent: f64) -> Result<Self, MaterialError> {
        check_positive("breakdown_strength", strength)?;
        dea_numerics::check::finite("breakdown_exponent", exponent)?;
        Ok(Self { strength, exponent })
    }

    /// E_B, the breakdown strength of the unstretched film, in V/m.
    #[must_use]
    pub fn strength(&self) -> f64 {
        self.strength
    }

    /// n, the exponent of Eq. 10.
    #[must_use]
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// The true field at breakdown, E_B (λ1 λ2)^(1−n), in V/m.
    pub fn critical_field(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        let a = check_stretch("stretch_1", stretch_1)? * check_stretch("stretch_2", stretch_2)?;
        finite_state(
            "critical_field",
            self.strength * a.powf(1.0 - self.exponent),
        )
    }

    /// The breakdown voltage of Eq. 10, Φ_EB = E_B H0 (λ1 λ2)^(−n), in V, for a film of
    /// reference thickness H0 (`thickness`, m).
    pub fn voltage(
        &self,
        thickness: f64,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<f64, MaterialError> {
        let h0 = check_stretch("thickness", thickness)?;
        let a = check_stretch("stretch_1", stretch_1)? * check_stretch("stretch_2", stretch_2)?;
        finite_state(
            "breakdown_voltage",
            self.strength * h0 * a.powf(-self.exponent),
        )
    }

    /// An upper bound on (λ1 λ2)^(2n) = (E_B H0 / Φ_EB)² without a power of a fraction:
    /// a^(2n) = a^m a^f ≤ a^m (1 + f (a − 1)) for the area stretch a (`area`, > 0), m = ⌊2n⌋
    /// and f = 2n − m in [0, 1) (Bernoulli's inequality; the bound exceeds the power by 2.5 %
    /// for the paper's film at a = 2.7). None where m is beyond ±64 or the bound is not finite.
    fn squared_power_bound(&self, area: f64) -> Option<f64> {
        let e = 2.0 * self.exponent;
        // n is finite (`BreakdownLaw::new`), and so is m.
        let m = e.floor();
        if m.abs() > 64.0 {
            return None;
        }
        // |m| ≤ 64, an integer: exact as i32.
        #[allow(clippy::cast_possible_truncation)]
        let bound = area.powi(m as i32) * (1.0 + (e - m) * (area - 1.0));
        bound.is_finite().then_some(bound)
    }
}

/// The relative margin by which [`Material::holds`] asks each critical voltage's square to
/// exceed Φ²: far above the few units of 10⁻¹⁶ by which the voltages' formulas round.
const HOLD_MARGIN: f64 = 1e-9;

fn finite_state(name: &'static str, value: f64) -> Result<f64, MaterialError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MaterialError::InvalidState { name, value })
    }
}

/// A dielectric elastomer: its elastic law, relative permittivity and breakdown law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MaterialParameters", into = "MaterialParameters")]
pub struct Material {
    elastic: ElasticModel,
    relative_permittivity: f64,
    breakdown: BreakdownLaw,
}

/// The unchecked fields of a [`Material`], as read from a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MaterialParameters {
    /// The elastic law.
    pub elastic: ElasticModel,
    /// ε_r, dimensionless.
    pub relative_permittivity: f64,
    /// The breakdown law.
    #[serde(flatten)]
    pub breakdown: BreakdownParameters,
}

impl TryFrom<MaterialParameters> for Material {
    type Error = MaterialError;
    fn try_from(p: MaterialParameters) -> Result<Self, Self::Error> {
        Material::new(
            p.elastic,
            p.relative_permittivity,
            BreakdownLaw::try_from(p.breakdown)?,
        )
    }
}

impl From<Material> for MaterialParameters {
    fn from(m: Material) -> Self {
        Self {
            elastic: m.elastic,
            relative_permittivity: m.relative_permittivity,
            breakdown: m.breakdown.into(),
        }
    }
}

impl Material {
    /// A material from its elastic law, relative permittivity ε_r (`relative_permittivity`,
    /// finite and at least 1) and breakdown law.
    pub fn new(
        elastic: ElasticModel,
        relative_permittivity: f64,
        breakdown: BreakdownLaw,
    ) -> Result<Self, MaterialError> {
        dea_numerics::check::at_least(
            "relative_permittivity",
            relative_permittivity,
            1.0,
            "finite and at least 1",
        )?;
        Ok(Self {
            elastic,
            relative_permittivity,
            breakdown,
        })
    }

    /// OPPO Band 8003, the natural-rubber film of the paper: Gent with μ = 620 kPa and
    /// J_lim = 538, ε_r = 2.7, E_B = 97 MV/m and n = 0.52 (the paper's section 3, which takes
    /// them from its refs. 42–43).
    ///
    /// # Example
    /// ```
    /// use dea_material::{Material, StrainEnergy};
    /// use approx::assert_relative_eq;
    /// let m = Material::oppo_band_8003();
    /// assert_relative_eq!(m.elastic().shear_modulus(), 620e3);
    /// assert_relative_eq!(m.permittivity(), 2.7 * 8.8541878128e-12);
    /// ```
    #[must_use]
    pub fn oppo_band_8003() -> Self {
        Self {
            elastic: ElasticModel::Gent(Gent {
                shear_modulus: 620e3,
                limiting_stretch: 538.0,
            }),
            relative_permittivity: 2.7,
            breakdown: BreakdownLaw {
                strength: 97e6,
                exponent: 0.52,
            },
        }
    }

    /// 3M VHB 4910, the acrylic most DEA work uses, with representative values:
    /// Gent with μ = 45 kPa and J_lim = 120 (the values of the Gent fits common in the DEA
    /// literature, e.g. Z. Suo, "Theory of dielectric elastomers", Acta Mech. Solida Sin. 23
    /// (2010) 549–578), ε_r = 4.7, and a breakdown law fitted to the strengths reported by
    /// G. Kofod et al., "Actuation response of polyacrylate dielectric elastomers",
    /// J. Intell. Mater. Syst. Struct. 14 (2003) 787–793: about 18 MV/m unstretched and about
    /// 218 MV/m at an equal-biaxial stretch of 5, which Eq. 10 matches with E_B = 18 MV/m and
    /// n = 1 − ln(218/18)/ln 25 ≈ 0.225. VHB is strongly viscoelastic and this is an elastic
    /// model: treat the preset as a starting point and fit your own film.
    #[must_use]
    pub fn vhb_4910() -> Self {
        Self {
            elastic: ElasticModel::Gent(Gent {
                shear_modulus: 45e3,
                limiting_stretch: 120.0,
            }),
            relative_permittivity: 4.7,
            breakdown: BreakdownLaw {
                strength: 18e6,
                exponent: 1.0 - (218.0_f64 / 18.0).ln() / 25.0_f64.ln(),
            },
        }
    }

    /// The equilibrium (long-time) spring of VHB 4905/4910 in the viscoelastic fit of
    /// S. Wang, M. Decker, D. L. Henann & S. A. Chester, "Modeling of dielectric
    /// viscoelastomers with application to electromechanical instabilities", J. Mech. Phys.
    /// Solids 95 (2016) 213–229 (the parameters of the authors' published Abaqus input,
    /// github.com/HenannResearchGroup/DielectricViscoelastomer, `PullIn.inp`): an
    /// Arruda–Boyce spring of μ = 15.36 kPa and locking stretch λL = 5.99, taken here as the
    /// Gent spring of the same small-strain modulus that locks at the same invariant,
    /// J_lim = 3 (λL² − 1) = 104.6 (the Gent–Arruda–Boyce correspondence of Horgan &
    /// Saccomandi, Rubber Chem. Technol. 75 (2002)); ε_r and the breakdown law as
    /// [`Material::vhb_4910`]. Its three Maxwell branches are
    /// [`crate::viscous::vhb_4910_branches`]; alone it is the relaxed film.
    #[must_use]
    pub fn vhb_4910_viscoelastic() -> Self {
        let lambda_lock: f64 = 5.99;
        Self {
            elastic: ElasticModel::Gent(Gent {
                shear_modulus: 15.36e3,
                limiting_stretch: 3.0 * (lambda_lock * lambda_lock - 1.0),
            }),
            ..Self::vhb_4910()
        }
    }

    /// The names of the presets [`Material::preset`] knows, as scene files spell them.
    pub const PRESETS: [&'static str; 3] = ["oppo-band-8003", "vhb-4910", "vhb-4910-viscoelastic"];

    /// The preset of that name ([`Material::PRESETS`]), or `None`.
    ///
    /// # Example
    /// ```
    /// use dea_material::Material;
    /// assert_eq!(Material::preset("vhb-4910"), Some(Material::vhb_4910()));
    /// assert!(Material::PRESETS.iter().all(|n| Material::preset(n).is_some()));
    /// assert_eq!(Material::preset("silicone"), None);
    /// ```
    #[must_use]
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "oppo-band-8003" => Some(Self::oppo_band_8003()),
            "vhb-4910" => Some(Self::vhb_4910()),
            "vhb-4910-viscoelastic" => Some(Self::vhb_4910_viscoelastic()),
            _ => None,
        }
    }

    /// The elastic law.
    #[must_use]
    pub fn elastic(&self) -> &ElasticModel {
        &self.elastic
    }

    /// ε_r, dimensionless.
    #[must_use]
    pub fn relative_permittivity(&self) -> f64 {
        self.relative_permittivity
    }

    /// ε = ε_r ε0, in F/m.
    #[must_use]
    pub fn permittivity(&self) -> f64 {
        self.relative_permittivity * VACUUM_PERMITTIVITY
    }

    /// The breakdown law (Eq. 10).
    #[must_use]
    pub fn breakdown(&self) -> &BreakdownLaw {
        &self.breakdown
    }

    /// The true field E = Φ λ1 λ2 / H0 in V/m across a film of reference thickness H0
    /// (`thickness`, m) at voltage Φ (`voltage`, V).
    pub fn true_field(
        &self,
        voltage: f64,
        thickness: f64,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<f64, MaterialError> {
        if !voltage.is_finite() {
            return Err(MaterialError::InvalidState {
                name: "voltage",
                value: voltage,
            });
        }
        let h0 = check_stretch("thickness", thickness)?;
        let a = check_stretch("stretch_1", stretch_1)? * check_stretch("stretch_2", stretch_2)?;
        finite_state("true_field", voltage * a / h0)
    }

    /// The Cauchy stresses (σ1, σ2) in Pa of the film at stretches (λ1, λ2) under true field E
    /// (`field`, V/m): σi = λi ∂W/∂λi − ε E² (Eq. 3, A3, A4).
    ///
    /// # Example
    /// ```
    /// use dea_material::Material;
    /// use approx::assert_relative_eq;
    /// let m = Material::oppo_band_8003();
    /// // Equal-biaxial stretch: equal stresses, lowered equally by the Maxwell stress.
    /// let [s1, s2] = m.cauchy_stresses(1.5, 1.5, 0.0)?;
    /// let [e1, e2] = m.cauchy_stresses(1.5, 1.5, 20e6)?;
    /// assert_relative_eq!(s1, s2, max_relative = 1e-12);
    /// assert_relative_eq!(s1 - e1, m.permittivity() * 20e6 * 20e6, max_relative = 1e-12);
    /// # Ok::<(), dea_material::MaterialError>(())
    /// ```
    pub fn cauchy_stresses(
        &self,
        stretch_1: f64,
        stretch_2: f64,
        field: f64,
    ) -> Result<[f64; 2], MaterialError> {
        if !field.is_finite() {
            return Err(MaterialError::InvalidState {
                name: "field",
                value: field,
            });
        }
        let [w1, w2] = self.elastic.gradient(stretch_1, stretch_2)?;
        let maxwell = self.permittivity() * field * field;
        Ok([
            finite_state("stress_1", stretch_1 * w1 - maxwell)?,
            finite_state("stress_2", stretch_2 * w2 - maxwell)?,
        ])
    }

    /// The loss-of-tension voltage (Eq. 9) in V: the voltage at which the stress along λ2
    /// (`stretch_2`, the hoop direction of the cone) falls to zero, for a film of reference
    /// thickness H0 (`thickness`, m). A film with no tension along λ2 even without voltage
    /// (possible only with a stretch below one) has a loss-of-tension voltage of zero.
    ///
    /// # Example
    /// ```
    /// use dea_material::Material;
    /// use approx::assert_relative_eq;
    /// let m = Material::oppo_band_8003();
    /// let (h0, lr, lc) = (0.224e-3, 1.7, 1.5);
    /// let phi = m.loss_of_tension_voltage(h0, lr, lc)?;
    /// let field = m.true_field(phi, h0, lr, lc)?;
    /// assert_relative_eq!(m.cauchy_stresses(lr, lc, field)?[1], 0.0, epsilon = 1e-6);
    /// # Ok::<(), dea_material::MaterialError>(())
    /// ```
    pub fn loss_of_tension_voltage(
        &self,
        thickness: f64,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<f64, MaterialError> {
        let h0 = check_stretch("thickness", thickness)?;
        let [_, w2] = self.elastic.gradient(stretch_1, stretch_2)?;
        let tension = stretch_2 * w2;
        if tension <= 0.0 {
            return Ok(0.0);
        }
        finite_state(
            "loss_of_tension_voltage",
            h0 / (stretch_1 * stretch_2) * (tension / self.permittivity()).sqrt(),
        )
    }

    /// Whether |Φ| (`voltage`, V) is certainly below both [`Material::loss_of_tension_voltage`]
    /// and [`Material::breakdown_voltage`] of a film of reference thickness H0 (`thickness`,
    /// m) at stretches (λ1, λ2), decided from their squares, Φ_LT² = H0² λ2 ∂W/∂λ2 / (ε (λ1
    /// λ2)²) and Φ_EB² ≥ (E_B H0)² / b with b ≥ (λ1 λ2)^(2n) from an integer power
    /// (`BreakdownLaw::squared_power_bound`), without the square root and the power: true only
    /// where Φ_LT² and that bound on Φ_EB² exceed Φ² by a relative 10⁻⁹.
    /// False says nothing: the voltages may still be above |Φ| (within the bound's few per
    /// cent of Φ_EB), or the state may not be valid (the two methods then say why).
    ///
    /// # Example
    /// ```
    /// use dea_material::Material;
    /// let m = Material::oppo_band_8003();
    /// let (h0, l1, l2) = (0.224e-3, 1.8, 1.5);
    /// let lower = m
    ///     .loss_of_tension_voltage(h0, l1, l2)?
    ///     .min(m.breakdown_voltage(h0, l1, l2)?);
    /// assert!(m.holds(h0, l1, l2, -0.95 * lower));
    /// assert!(!m.holds(h0, l1, l2, lower));
    /// # Ok::<(), dea_material::MaterialError>(())
    /// ```
    #[must_use]
    pub fn holds(&self, thickness: f64, stretch_1: f64, stretch_2: f64, voltage: f64) -> bool {
        let Ok([_, w2]) = self.elastic.gradient(stretch_1, stretch_2) else {
            return false;
        };
        let area = stretch_1 * stretch_2;
        let Some(power) = self.breakdown.squared_power_bound(area) else {
            return false;
        };
        let (v2, h2) = (voltage * voltage, thickness * thickness);
        let keep = (1.0 - HOLD_MARGIN) * h2;
        let strength = self.breakdown.strength;
        // A tension at or below zero, and NaN anywhere, fail the first test.
        thickness > 0.0
            && v2 * self.permittivity() * area * area < keep * stretch_2 * w2
            && v2 * power < keep * strength * strength
    }

    /// The breakdown voltage of Eq. 10 in V for a film of reference thickness H0
    /// (`thickness`, m); see [`BreakdownLaw::voltage`].
    pub fn breakdown_voltage(
        &self,
        thickness: f64,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<f64, MaterialError> {
        self.breakdown.voltage(thickness, stretch_1, stretch_2)
    }
}
