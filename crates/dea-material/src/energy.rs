//! Strain-energy densities of an incompressible elastomer under in-plane stretches (λ1, λ2).
//!
//! With the thickness stretch λ3 = λ1⁻¹λ2⁻¹ (incompressibility), the first invariant minus three is
//!
//! ```text
//! I(λ1, λ2) = λ1² + λ2² + λ1⁻²λ2⁻² − 3
//! ```
//!
//! and the two models offered are
//!
//! ```text
//! Gent (Eq. 4 of the paper):  W = −(μ J_lim / 2) ln(1 − I / J_lim)     defined while I < J_lim
//! neo-Hookean:                W = (μ / 2) I                              (the J_lim → ∞ limit of Gent)
//! ```
//!
//! Both are behind the [`StrainEnergy`] trait, and [`ElasticModel`] is the serialisable choice
//! between them. Energies are per unit reference (undeformed) volume, in J/m³ = Pa.

use serde::{Deserialize, Serialize};

use crate::MaterialError;

/// The first invariant of the left Cauchy–Green tensor minus three, for an incompressible film
/// with in-plane stretches λ1, λ2: I = λ1² + λ2² + λ1⁻²λ2⁻² − 3 (dimensionless).
///
/// It is evaluated as (x² + xy + y² + xy(x + y)) / ((1 + x)(1 + y)) with x = λ1² − 1 and
/// y = λ2² − 1, an exact rearrangement with no cancellation for stretches at or above one, so
/// that small strains keep their full relative precision (the textbook form loses half the
/// digits of I at a strain of 10⁻⁸).
#[must_use]
pub fn invariant(stretch_1: f64, stretch_2: f64) -> f64 {
    let (_, _, n, p) = invariant_parts(stretch_1, stretch_2);
    let i = n / p;
    // Stretches so large that the quotient overflows (∞/∞) have an infinite invariant.
    if i.is_nan() && !(stretch_1.is_nan() || stretch_2.is_nan()) {
        f64::INFINITY
    } else {
        i
    }
}

/// The parts of [`invariant`]: (x, y, n, p) with x = λ1² − 1, y = λ2² − 1, p = λ1² λ2² and
/// I − 3 = n / p.
fn invariant_parts(stretch_1: f64, stretch_2: f64) -> (f64, f64, f64, f64) {
    let x = (stretch_1 - 1.0) * (stretch_1 + 1.0);
    let y = (stretch_2 - 1.0) * (stretch_2 + 1.0);
    let n = x * x + x * y + y * y + x * y * (x + y);
    (x, y, n, (1.0 + x) * (1.0 + y))
}

/// Checks that a stretch is finite and positive, naming it in the error.
pub(crate) fn check_stretch(name: &'static str, value: f64) -> Result<f64, MaterialError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MaterialError::InvalidState { name, value })
    }
}

/// W with its first and the second derivatives a membrane's meridian needs, at one pair of
/// stretches ([`StrainEnergy::energy_and_derivatives`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyDerivatives {
    /// W, in J/m³ of reference volume.
    pub energy: f64,
    /// (∂W/∂λ1, ∂W/∂λ2), in Pa.
    pub gradient: [f64; 2],
    /// ∂²W/∂λ1², in Pa.
    pub second_11: f64,
    /// ∂²W/∂λ1∂λ2, in Pa.
    pub second_12: f64,
}

/// A hyperelastic law for an incompressible film in plane stress, in terms of its two in-plane
/// principal stretches.
///
/// Every method returns an error for stretches that are not finite and positive, and for
/// stretches at which the energy is undefined (Gent lock-up); it never returns NaN.
pub trait StrainEnergy {
    /// The small-strain shear modulus μ, in Pa.
    fn shear_modulus(&self) -> f64;

    /// The energy density W(λ1, λ2), in J/m³ of reference volume.
    fn energy(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError>;

    /// The partial derivatives (∂W/∂λ1, ∂W/∂λ2), in Pa.
    fn gradient(&self, stretch_1: f64, stretch_2: f64) -> Result<[f64; 2], MaterialError>;

    /// The second derivative ∂²W/∂λ1², in Pa, used for the stiffness of the force balance.
    fn second_derivative_11(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError>;

    /// The mixed second derivative ∂²W/∂λ1∂λ2, in Pa: with [`StrainEnergy::second_derivative_11`]
    /// what a film whose two stretches both vary along it (an axisymmetric membrane) needs.
    fn second_derivative_12(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError>;

    /// The largest λ1 at which the energy is still defined for the given λ2, or `None` where the
    /// law has no limit. The energy is defined for λ1 strictly below this value.
    fn limit_stretch_1(&self, stretch_2: f64) -> Option<f64>;

    /// W, its gradient and ∂²W/∂λ1², ∂²W/∂λ1∂λ2 together: what an axisymmetric membrane needs
    /// at every step along its meridian. Laws override it to share the work; each value is
    /// that of its own method.
    fn energy_and_derivatives(
        &self,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<EnergyDerivatives, MaterialError> {
        Ok(EnergyDerivatives {
            energy: self.energy(stretch_1, stretch_2)?,
            gradient: self.gradient(stretch_1, stretch_2)?,
            second_11: self.second_derivative_11(stretch_1, stretch_2)?,
            second_12: self.second_derivative_12(stretch_1, stretch_2)?,
        })
    }

    /// ∂W/∂λ1 alone, in Pa, bit for bit the first of [`StrainEnergy::radial_derivatives`]:
    /// what a right-hand side needs of each film when it needs no stiffness.
    fn radial_gradient(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        Ok(self.radial_derivatives(stretch_1, stretch_2)?[0])
    }

    /// (∂W/∂λ1, ∂²W/∂λ1²) together, in Pa: what the force balance needs of each film at every
    /// ODE step. Laws override it to share the work of the two.
    fn radial_derivatives(
        &self,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<[f64; 2], MaterialError> {
        Ok([
            self.gradient(stretch_1, stretch_2)?[0],
            self.second_derivative_11(stretch_1, stretch_2)?,
        ])
    }
}

/// The Gent model (Eq. 4): a neo-Hookean network whose chains lock at I = J_lim.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GentParameters", into = "GentParameters")]
pub struct Gent {
    pub(crate) shear_modulus: f64,
    pub(crate) limiting_stretch: f64,
}

/// The unchecked fields of a [`Gent`] law, as read from a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GentParameters {
    /// μ, in Pa.
    pub shear_modulus: f64,
    /// J_lim, dimensionless.
    pub limiting_stretch: f64,
}

impl TryFrom<GentParameters> for Gent {
    type Error = MaterialError;
    fn try_from(p: GentParameters) -> Result<Self, Self::Error> {
        Gent::new(p.shear_modulus, p.limiting_stretch)
    }
}

impl From<Gent> for GentParameters {
    fn from(g: Gent) -> Self {
        Self {
            shear_modulus: g.shear_modulus,
            limiting_stretch: g.limiting_stretch,
        }
    }
}

/// Checks that a modulus is finite and positive.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64, MaterialError> {
    Ok(dea_numerics::check::positive(name, value)?)
}

impl Gent {
    /// A Gent law with shear modulus μ (`shear_modulus`, Pa) and limiting-stretch constant
    /// J_lim (`limiting_stretch`, dimensionless). Both must be finite and positive.
    ///
    /// # Example
    /// ```
    /// use dea_material::{Gent, StrainEnergy};
    /// use approx::assert_relative_eq;
    /// let gent = Gent::new(620e3, 538.0)?;
    /// // Unstretched, the film stores no energy and carries no stress.
    /// assert_relative_eq!(gent.energy(1.0, 1.0)?, 0.0, epsilon = 1e-9);
    /// assert_relative_eq!(gent.gradient(1.0, 1.0)?[0], 0.0, epsilon = 1e-9);
    /// # Ok::<(), dea_material::MaterialError>(())
    /// ```
    pub fn new(shear_modulus: f64, limiting_stretch: f64) -> Result<Self, MaterialError> {
        Ok(Self {
            shear_modulus: check_positive("shear_modulus", shear_modulus)?,
            limiting_stretch: check_positive("limiting_stretch", limiting_stretch)?,
        })
    }

    /// J_lim, dimensionless.
    #[must_use]
    pub fn limiting_stretch(&self) -> f64 {
        self.limiting_stretch
    }

    /// 1 − I/J_lim, or the lock-up error where it is not positive.
    fn margin(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        check_stretch("stretch_1", stretch_1)?;
        check_stretch("stretch_2", stretch_2)?;
        let i = invariant(stretch_1, stretch_2);
        let q = 1.0 - i / self.limiting_stretch;
        if q > 0.0 && i.is_finite() {
            Ok(q)
        } else {
            Err(MaterialError::LockUp {
                invariant: i,
                limit: self.limiting_stretch,
            })
        }
    }
}

/// The Gent law's (∂W/∂λ1, ∂W/∂λ2) from the stretches' [`invariant_parts`] (x, y, n, p):
/// ∂W/∂λ1 = μ (λ1 − 1/(λ1 p)) / (1 − (I − 3)/J) = μ J a1 / (λ1 (J p − n)) with
/// a1 = λ1² p − 1 = x (2 + x)(1 + y) + y (no cancellation at stretches above one), and
/// ∂W/∂λ2 likewise; or the lock-up error where J p − n, the margin 1 − (I − 3)/J times J p,
/// is not positive. The right-hand side of every ODE step asks for ∂W/∂λ1 of two films, and
/// this takes one division for each where [`Gent::margin`] and [`half_di_d1`] took four.
fn gent_gradient(gent: &Gent, stretch_1: f64, stretch_2: f64) -> Result<[f64; 2], MaterialError> {
    check_stretch("stretch_1", stretch_1)?;
    check_stretch("stretch_2", stretch_2)?;
    let (x, y, n, p) = invariant_parts(stretch_1, stretch_2);
    let j = gent.limiting_stretch;
    let den = j * p - n;
    if !(den > 0.0 && n.is_finite()) {
        return Err(MaterialError::LockUp {
            invariant: invariant(stretch_1, stretch_2),
            limit: j,
        });
    }
    let c = gent.shear_modulus * j;
    Ok([
        c * (x * (2.0 + x) * (1.0 + y) + y) / (stretch_1 * den),
        c * (y * (2.0 + y) * (1.0 + x) + x) / (stretch_2 * den),
    ])
}

/// ∂I/∂λ1 / 2 = λ1 − λ1⁻³λ2⁻².
fn half_di_d1(stretch_1: f64, stretch_2: f64) -> f64 {
    stretch_1 - 1.0 / (stretch_1.powi(3) * stretch_2 * stretch_2)
}

impl StrainEnergy for Gent {
    fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }

    fn energy(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        let q = self.margin(stretch_1, stretch_2)?;
        // ln_1p keeps full precision for small strains, where I/J_lim is tiny.
        let i = invariant(stretch_1, stretch_2);
        let log = if q > 0.5 {
            (-i / self.limiting_stretch).ln_1p()
        } else {
            q.ln()
        };
        Ok(-0.5 * self.shear_modulus * self.limiting_stretch * log)
    }

    fn gradient(&self, stretch_1: f64, stretch_2: f64) -> Result<[f64; 2], MaterialError> {
        gent_gradient(self, stretch_1, stretch_2)
    }

    fn second_derivative_11(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        let q = self.margin(stretch_1, stretch_2)?;
        let g = half_di_d1(stretch_1, stretch_2);
        let dg = 1.0 + 3.0 / (stretch_1.powi(4) * stretch_2 * stretch_2);
        Ok(self.shear_modulus * (dg / q + 2.0 * g * g / (self.limiting_stretch * q * q)))
    }

    fn second_derivative_12(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        // ∂W/∂λ1 = μ g1 / q with g1 = ∂I/∂λ1 / 2 and q = 1 − I/J_lim, so
        // ∂²W/∂λ1∂λ2 = μ (∂g1/∂λ2 / q + 2 g1 g2 / (J_lim q²)), ∂g1/∂λ2 = 2 λ1⁻³ λ2⁻³.
        let q = self.margin(stretch_1, stretch_2)?;
        let g1 = half_di_d1(stretch_1, stretch_2);
        let g2 = half_di_d1(stretch_2, stretch_1);
        let dg = 2.0 / (stretch_1 * stretch_2).powi(3);
        Ok(self.shear_modulus * (dg / q + 2.0 * g1 * g2 / (self.limiting_stretch * q * q)))
    }

    fn energy_and_derivatives(
        &self,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<EnergyDerivatives, MaterialError> {
        // One invariant and one margin for all four (the gradient's own form, which checks
        // the stretches and the lock-up, keeps its precision at small strains).
        let gradient = gent_gradient(self, stretch_1, stretch_2)?;
        let j = self.limiting_stretch;
        let i = invariant(stretch_1, stretch_2);
        let q = 1.0 - i / j;
        let log = if q > 0.5 { (-i / j).ln_1p() } else { q.ln() };
        let g1 = half_di_d1(stretch_1, stretch_2);
        let g2 = half_di_d1(stretch_2, stretch_1);
        let dg11 = 1.0 + 3.0 / (stretch_1.powi(4) * stretch_2 * stretch_2);
        let dg12 = 2.0 / (stretch_1 * stretch_2).powi(3);
        let mu = self.shear_modulus;
        Ok(EnergyDerivatives {
            energy: -0.5 * mu * j * log,
            gradient,
            second_11: mu * (dg11 / q + 2.0 * g1 * g1 / (j * q * q)),
            second_12: mu * (dg12 / q + 2.0 * g1 * g2 / (j * q * q)),
        })
    }

    fn radial_derivatives(
        &self,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<[f64; 2], MaterialError> {
        let q = self.margin(stretch_1, stretch_2)?;
        let g = half_di_d1(stretch_1, stretch_2);
        let dg = 1.0 + 3.0 / (stretch_1.powi(4) * stretch_2 * stretch_2);
        let c = self.shear_modulus / q;
        Ok([
            self.radial_gradient(stretch_1, stretch_2)?,
            c * (dg + 2.0 * g * g / (self.limiting_stretch * q)),
        ])
    }

    fn radial_gradient(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        Ok(gent_gradient(self, stretch_1, stretch_2)?[0])
    }

    fn limit_stretch_1(&self, stretch_2: f64) -> Option<f64> {
        // I < J_lim with x = λ1²: x + λ2⁻²/x < K, K = J_lim + 3 − λ2². The larger root of
        // x² − K x + λ2⁻² = 0 bounds x from above (the smaller bounds it from below, at stretches
        // below one that the actuator never reaches).
        let k = self.limiting_stretch + 3.0 - stretch_2 * stretch_2;
        let c = 1.0 / (stretch_2 * stretch_2);
        let disc = k * k - 4.0 * c;
        if k <= 0.0 || disc <= 0.0 {
            return Some(0.0);
        }
        Some((0.5 * (k + disc.sqrt())).sqrt())
    }
}

/// The neo-Hookean model, W = (μ/2) I: Gent without a locking limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "NeoHookeanParameters", into = "NeoHookeanParameters")]
pub struct NeoHookean {
    pub(crate) shear_modulus: f64,
}

/// The unchecked fields of a [`NeoHookean`] law, as read from a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeoHookeanParameters {
    /// μ, in Pa.
    pub shear_modulus: f64,
}

impl TryFrom<NeoHookeanParameters> for NeoHookean {
    type Error = MaterialError;
    fn try_from(p: NeoHookeanParameters) -> Result<Self, Self::Error> {
        NeoHookean::new(p.shear_modulus)
    }
}

impl From<NeoHookean> for NeoHookeanParameters {
    fn from(n: NeoHookean) -> Self {
        Self {
            shear_modulus: n.shear_modulus,
        }
    }
}

impl NeoHookean {
    /// A neo-Hookean law with shear modulus μ (`shear_modulus`, Pa), finite and positive.
    pub fn new(shear_modulus: f64) -> Result<Self, MaterialError> {
        Ok(Self {
            shear_modulus: check_positive("shear_modulus", shear_modulus)?,
        })
    }
}

impl StrainEnergy for NeoHookean {
    fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }

    fn energy(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        check_stretch("stretch_1", stretch_1)?;
        check_stretch("stretch_2", stretch_2)?;
        finite_or_lockup(0.5 * self.shear_modulus * invariant(stretch_1, stretch_2))
    }

    fn gradient(&self, stretch_1: f64, stretch_2: f64) -> Result<[f64; 2], MaterialError> {
        check_stretch("stretch_1", stretch_1)?;
        check_stretch("stretch_2", stretch_2)?;
        let g = [
            self.shear_modulus * half_di_d1(stretch_1, stretch_2),
            self.shear_modulus * half_di_d1(stretch_2, stretch_1),
        ];
        finite_or_lockup(g[0])?;
        finite_or_lockup(g[1])?;
        Ok(g)
    }

    fn second_derivative_11(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        check_stretch("stretch_1", stretch_1)?;
        check_stretch("stretch_2", stretch_2)?;
        finite_or_lockup(
            self.shear_modulus * (1.0 + 3.0 / (stretch_1.powi(4) * stretch_2 * stretch_2)),
        )
    }

    fn second_derivative_12(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        check_stretch("stretch_1", stretch_1)?;
        check_stretch("stretch_2", stretch_2)?;
        finite_or_lockup(self.shear_modulus * 2.0 / (stretch_1 * stretch_2).powi(3))
    }

    fn limit_stretch_1(&self, _stretch_2: f64) -> Option<f64> {
        None
    }
}

/// A neo-Hookean value overflows only for absurd stretches; it is reported as a lock-up at an
/// infinite limit rather than handed back as an infinity.
fn finite_or_lockup(value: f64) -> Result<f64, MaterialError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MaterialError::LockUp {
            invariant: value,
            limit: f64::INFINITY,
        })
    }
}

/// The elastic law of a film: the serialisable choice between the models of this module.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum ElasticModel {
    /// The Gent law (Eq. 4 of the paper).
    Gent(Gent),
    /// The neo-Hookean law, the J_lim → ∞ limit of Gent.
    NeoHookean(NeoHookean),
}

macro_rules! dispatch {
    ($self:ident, $m:ident => $e:expr) => {
        match $self {
            ElasticModel::Gent($m) => $e,
            ElasticModel::NeoHookean($m) => $e,
        }
    };
}

impl StrainEnergy for ElasticModel {
    fn shear_modulus(&self) -> f64 {
        dispatch!(self, m => m.shear_modulus())
    }
    fn energy(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        dispatch!(self, m => m.energy(stretch_1, stretch_2))
    }
    fn gradient(&self, stretch_1: f64, stretch_2: f64) -> Result<[f64; 2], MaterialError> {
        dispatch!(self, m => m.gradient(stretch_1, stretch_2))
    }
    fn second_derivative_11(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        dispatch!(self, m => m.second_derivative_11(stretch_1, stretch_2))
    }
    fn second_derivative_12(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        dispatch!(self, m => m.second_derivative_12(stretch_1, stretch_2))
    }
    fn energy_and_derivatives(
        &self,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<EnergyDerivatives, MaterialError> {
        dispatch!(self, m => m.energy_and_derivatives(stretch_1, stretch_2))
    }
    fn limit_stretch_1(&self, stretch_2: f64) -> Option<f64> {
        dispatch!(self, m => m.limit_stretch_1(stretch_2))
    }
    fn radial_derivatives(
        &self,
        stretch_1: f64,
        stretch_2: f64,
    ) -> Result<[f64; 2], MaterialError> {
        dispatch!(self, m => m.radial_derivatives(stretch_1, stretch_2))
    }
    fn radial_gradient(&self, stretch_1: f64, stretch_2: f64) -> Result<f64, MaterialError> {
        dispatch!(self, m => m.radial_gradient(stretch_1, stretch_2))
    }
}
