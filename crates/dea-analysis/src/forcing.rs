//! The sine drive of the periodic analyses as a type: Φ(t) = Φdc + Φac sin(2πft), validated
//! once.
//!
//! [`SineDrive`] is the drive without its frequency (Φdc, Φac), what a frequency response
//! sweeps; [`SineForcing`] adds the frequency f > 0 and knows its period: 1/f, or 1/(2f)
//! without bias, because the force goes with Φ². Every periodic analysis (shooting, harmonic
//! balance, damping identification, Poincaré sections) takes a `SineForcing`, so a drive of
//! the wrong kind does not compile. Each is made from its values by name ([`Sine`],
//! [`SineVoltages`]), so a bias cannot take a frequency's or an amplitude's place unseen.

use dea_dynamics::Drive;
pub use dea_dynamics::SineVoltages;
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::films::SteadyFilms;

/// A sine drive without its frequency: the bias Φdc and the amplitude Φac, in V, both finite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SineVoltages")]
pub struct SineDrive {
    bias: f64,
    amplitude: f64,
}

impl TryFrom<SineVoltages> for SineDrive {
    type Error = AnalysisError;
    fn try_from(v: SineVoltages) -> Result<Self, AnalysisError> {
        Self::new(v)
    }
}

/// The values of a [`SineForcing`] by name, unvalidated: Φdc (`bias`, V), Φac (`amplitude`,
/// V) and f (`frequency`, Hz).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sine {
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// f, in Hz.
    pub frequency: f64,
}

impl SineDrive {
    /// Φdc (`bias`, V) and Φac (`amplitude`, V), each finite.
    pub fn new(voltages: SineVoltages) -> Result<Self, AnalysisError> {
        Ok(Self {
            bias: check::finite("bias", voltages.bias)?,
            amplitude: check::finite("amplitude", voltages.amplitude)?,
        })
    }

    /// Φdc, in V.
    #[must_use]
    pub fn bias(&self) -> f64 {
        self.bias
    }

    /// Φac, in V.
    #[must_use]
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// The peak voltage |Φdc| + |Φac|, in V.
    #[must_use]
    pub fn peak_voltage(&self) -> f64 {
        self.bias.abs() + self.amplitude.abs()
    }

    /// The root-mean-square voltage √(Φdc² + Φac²/2), in V: the constant voltage with the same
    /// mean force.
    #[must_use]
    pub fn rms_voltage(&self) -> f64 {
        (self.bias * self.bias + 0.5 * self.amplitude * self.amplitude).sqrt()
    }

    /// This drive at frequency f (`frequency`, Hz, finite and positive).
    pub fn at(&self, frequency: f64) -> Result<SineForcing, AnalysisError> {
        let frequency = check::positive("frequency", frequency)?;
        let period = if self.bias == 0.0 {
            0.5 / frequency
        } else {
            1.0 / frequency
        };
        Ok(SineForcing {
            drive: *self,
            frequency,
            period,
        })
    }
}

/// A sine drive Φdc + Φac sin(2πft) with its frequency, validated, and its forcing period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SineForcing {
    drive: SineDrive,
    frequency: f64,
    period: f64,
}

impl SineForcing {
    /// Φdc (`bias`, V), Φac (`amplitude`, V) and f (`frequency`, Hz), by name: finite
    /// voltages and a finite, positive frequency.
    ///
    /// # Example
    /// ```
    /// use dea_analysis::forcing::{Sine, SineForcing};
    /// use approx::assert_relative_eq;
    /// // Without bias the force goes with sin², so the forcing period is 1/(2f).
    /// let f = SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 24.1 })?;
    /// assert_relative_eq!(f.period(), 0.5 / 24.1);
    /// assert!(SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 0.0 }).is_err());
    /// # Ok::<(), dea_analysis::AnalysisError>(())
    /// ```
    pub fn new(sine: Sine) -> Result<Self, AnalysisError> {
        let Sine {
            bias,
            amplitude,
            frequency,
        } = sine;
        SineDrive::new(SineVoltages { bias, amplitude })?.at(frequency)
    }

    /// The drive without its frequency.
    #[must_use]
    pub fn drive(&self) -> SineDrive {
        self.drive
    }

    /// Φdc, in V.
    #[must_use]
    pub fn bias(&self) -> f64 {
        self.drive.bias
    }

    /// Φac, in V.
    #[must_use]
    pub fn amplitude(&self) -> f64 {
        self.drive.amplitude
    }

    /// f, in Hz.
    #[must_use]
    pub fn frequency(&self) -> f64 {
        self.frequency
    }

    /// The period of the forcing: 1/f, or 1/(2f) without bias, in s.
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The drive as the ODE layer takes it.
    #[must_use]
    pub fn to_drive(&self) -> Drive {
        Drive::Sine {
            bias: self.drive.bias,
            amplitude: self.drive.amplitude,
            frequency: self.frequency,
        }
    }

    /// Fails with `PastFailure` when the peak voltage reaches the static failure voltage of
    /// `films`: what every steady-state method checks first.
    pub(crate) fn check_below_failure<F: SteadyFilms>(
        &self,
        films: &F,
    ) -> Result<(), AnalysisError> {
        films.static_failure()?.admit(self.drive.peak_voltage())
    }

    /// The equilibrium position under the root-mean-square voltage, in m: the steady-state
    /// methods' default starting point.
    pub(crate) fn rms_position<F: SteadyFilms>(&self, films: &F) -> Result<f64, AnalysisError> {
        films.equilibrium_position(self.drive.rms_voltage())
    }
}
