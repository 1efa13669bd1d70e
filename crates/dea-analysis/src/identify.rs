//! Damping identification: the constant damping coefficient at which the steady-state
//! amplitude equals a measured one, the step behind the paper's Eq. 12, which matched
//! measured amplitudes at five frequencies.
//!
//! The amplitude falls monotonically as ζ grows, so ζ is found by bisection on ln ζ within a
//! bracket that the options set.

use dea_dynamics::{Damping, Model};
use dea_numerics::roots::bisect;
use dea_numerics::{ParameterError, check};
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::forcing::SineForcing;
use crate::shooting::{ShootingOptions, periodic_orbit};

/// Options of the identification.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IdentifyOptions {
    /// The steady states, by shooting.
    pub shooting: ShootingOptions,
    /// The smallest ζ searched, in N s/m (> 0).
    pub lower: f64,
    /// The largest ζ searched, in N s/m (> `lower`).
    pub upper: f64,
    /// The bisection stops when the bracket on ln ζ is narrower than this: a relative
    /// tolerance on ζ.
    pub tolerance: f64,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            shooting: ShootingOptions::default(),
            lower: 1e-6,
            upper: 1e4,
            tolerance: 1e-9,
        }
    }
}

impl IdentifyOptions {
    /// Checks every option.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.shooting.validate()?;
        check::positive("lower", self.lower)?;
        if !(self.upper.is_finite() && self.upper > self.lower) {
            return Err(
                ParameterError::new("upper", self.upper, "finite and greater than lower").into(),
            );
        }
        check::positive("tolerance", self.tolerance)?;
        Ok(())
    }
}

/// The constant damping coefficient ζ (N s/m) at which the steady-state amplitude of `model`
/// under `forcing` equals `measured_amplitude` (m). Errors when the amplitude lies outside
/// those at the ends of the bracket.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::identify::{identify_damping, IdentifyOptions};
/// use dea_analysis::shooting::periodic_orbit;
/// use dea_dynamics::{Damping, Model};
/// let forcing = SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 20.0 })?;
/// let options = IdentifyOptions::default();
/// // The amplitude of a model with ζ = 0.5 N s/m gives ζ = 0.5 back.
/// let truth = Model::paper().with_damping(Damping::Constant(0.5))?;
/// let measured = periodic_orbit(&truth, &forcing, None, &options.shooting)?.amplitude;
/// let zeta = identify_damping(&Model::paper(), &forcing, measured, &options)?;
/// assert!((zeta / 0.5 - 1.0).abs() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn identify_damping(
    model: &Model,
    forcing: &SineForcing,
    measured_amplitude: f64,
    options: &IdentifyOptions,
) -> Result<f64, AnalysisError> {
    options.validate()?;
    let target = check::positive("measured_amplitude", measured_amplitude)?;
    let mut guess = None;
    let mut amplitude_at = |ln_zeta: f64| -> Result<f64, AnalysisError> {
        let m = model.with_damping(Damping::Constant(ln_zeta.exp()))?;
        let o = periodic_orbit(&m, forcing, guess, &options.shooting)?;
        guess = Some(o.start);
        Ok(o.amplitude)
    };
    let (lo, hi) = (options.lower.ln(), options.upper.ln());
    let a_lo = amplitude_at(lo)?;
    let a_hi = amplitude_at(hi)?;
    if !(a_hi <= target && target <= a_lo) {
        return Err(ParameterError::new(
            "measured_amplitude",
            target,
            "between the amplitudes at the bracket's ends, zeta = upper and zeta = lower",
        )
        .into());
    }
    let (lo, hi) = bisect(
        |x| Ok::<_, AnalysisError>(amplitude_at(x)? - target),
        (lo, hi),
        a_lo - target,
        options.tolerance,
        f64::INFINITY,
    )?;
    Ok((0.5 * (lo + hi)).exp())
}
