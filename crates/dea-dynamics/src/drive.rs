//! Voltage drives Φ(t) and damping laws ζ.
//!
//! Drives (V, s, Hz):
//!
//! ```text
//! constant:  Φ(t) = Φdc
//! sine:      Φ(t) = Φdc + Φac sin(2π f t)                         (Fig. 6, Fig. 8a; Eq. 11 with Φdc = 0)
//! sweep:     Φ(t) = Φdc + Φac sin(2π (f0 t + k t² / 2)),  f(t) = f0 + k t   (Fig. 7c)
//! custom:    any function of time
//! ```
//!
//! Damping (N s/m): a constant ζ, or ζ(f) = c0 + c1 f + c2 f² + ... in the drive frequency f in
//! Hz, the paper's Eq. 12 being c = [68.1729, −5.7839, 0.1229]. For a sweep ζ follows the
//! instantaneous frequency f(t) = f0 + k t: the paper identified ζ(f) from steady responses at
//! fixed frequencies, and a sweep at 1 Hz/s is slow next to the block's response time, so the
//! damping at each instant is taken to be that of the steady drive at the frequency then.

use dea_numerics::turns::sin_turns;
use dea_numerics::{ParameterError, check};
use std::fmt;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::DynamicsError;

/// A user's voltage function of time: Φ(t) in V for t in s.
pub type VoltageFn = Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// A voltage drive Φ(t).
#[derive(Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Drive {
    /// A constant voltage, in V.
    Constant {
        /// Φdc, in V.
        voltage: f64,
    },
    /// Φdc + Φac sin(2π f t).
    Sine {
        /// Φdc, in V.
        bias: f64,
        /// Φac, in V.
        amplitude: f64,
        /// f, in Hz (> 0).
        frequency: f64,
    },
    /// A linear sweep: Φdc + Φac sin(2π (f0 t + k t²/2)), instantaneous frequency f0 + k t.
    Sweep {
        /// Φdc, in V.
        bias: f64,
        /// Φac, in V.
        amplitude: f64,
        /// f0, the frequency at t = 0, in Hz (≥ 0).
        start_frequency: f64,
        /// k, the sweep rate, in Hz/s.
        rate: f64,
    },
    /// Any function of time. It has no frequency, so it cannot drive a frequency-dependent
    /// damping law.
    #[serde(skip)]
    Custom(VoltageFn),
}

impl fmt::Debug for Drive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Constant { voltage } => f
                .debug_struct("Constant")
                .field("voltage", voltage)
                .finish(),
            Self::Sine {
                bias,
                amplitude,
                frequency,
            } => f
                .debug_struct("Sine")
                .field("bias", bias)
                .field("amplitude", amplitude)
                .field("frequency", frequency)
                .finish(),
            Self::Sweep {
                bias,
                amplitude,
                start_frequency,
                rate,
            } => f
                .debug_struct("Sweep")
                .field("bias", bias)
                .field("amplitude", amplitude)
                .field("start_frequency", start_frequency)
                .field("rate", rate)
                .finish(),
            Self::Custom(_) => f.write_str("Custom(..)"),
        }
    }
}

/// The two voltages of a sine drive, by name: Φdc (`bias`) and Φac (`amplitude`), in V. The
/// constructors that take both take this, so that neither can stand in the other's place.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineVoltages {
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
}

impl Drive {
    /// The paper's swept-sine test of Fig. 7c: 0.1 Hz rising at 1 Hz/s (to 50.1 Hz after 50 s),
    /// with the given bias and amplitude.
    #[must_use]
    pub fn paper_sweep(voltages: SineVoltages) -> Self {
        Self::Sweep {
            bias: voltages.bias,
            amplitude: voltages.amplitude,
            start_frequency: 0.1,
            rate: 1.0,
        }
    }

    /// Checks the drive's parameters: finite voltages, a positive sine frequency, a
    /// non-negative start frequency.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        match *self {
            Self::Constant { voltage } => {
                check::finite("voltage", voltage)?;
            }
            Self::Sine {
                bias,
                amplitude,
                frequency,
            } => {
                check::finite("bias", bias)?;
                check::finite("amplitude", amplitude)?;
                check::positive("frequency", frequency)?;
            }
            Self::Sweep {
                bias,
                amplitude,
                start_frequency,
                rate,
            } => {
                for (name, v) in [("bias", bias), ("amplitude", amplitude), ("rate", rate)] {
                    check::finite(name, v)?;
                }
                check::non_negative("start_frequency", start_frequency)?;
            }
            Self::Custom(_) => {}
        }
        Ok(())
    }

    /// Φ(t), in V. The sines take their phase in turns ([`sin_turns`]), which reduces it
    /// exactly.
    #[must_use]
    pub fn voltage(&self, time: f64) -> f64 {
        match self {
            Self::Constant { voltage } => *voltage,
            Self::Sine {
                bias,
                amplitude,
                frequency,
            } => bias + amplitude * sin_turns(frequency * time),
            Self::Sweep {
                bias,
                amplitude,
                start_frequency,
                rate,
            } => bias + amplitude * sin_turns(start_frequency * time + 0.5 * rate * time * time),
            Self::Custom(f) => f(time),
        }
    }

    /// The drive frequency at time t in Hz, where the drive has one: f for a sine, f0 + k t for
    /// a sweep; `None` for a constant or custom drive.
    #[must_use]
    pub fn frequency(&self, time: f64) -> Option<f64> {
        match *self {
            Self::Sine { frequency, .. } => Some(frequency),
            Self::Sweep {
                start_frequency,
                rate,
                ..
            } => Some(start_frequency + rate * time),
            Self::Constant { .. } | Self::Custom(_) => None,
        }
    }

    /// The largest |Φ(t)| the drive can reach, in V, where that is known (`None` for custom).
    #[must_use]
    pub fn peak_voltage(&self) -> Option<f64> {
        match *self {
            Self::Constant { voltage } => Some(voltage.abs()),
            Self::Sine {
                bias, amplitude, ..
            }
            | Self::Sweep {
                bias, amplitude, ..
            } => Some(bias.abs() + amplitude.abs()),
            Self::Custom(_) => None,
        }
    }
}

/// A linear damping law ζ, in N s/m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Damping {
    /// A constant coefficient ζ, in N s/m (≥ 0).
    Constant(f64),
    /// ζ(f) = Σ cᵢ fⁱ with f the drive frequency in Hz; the coefficients in ascending order.
    Polynomial(Vec<f64>),
}

impl Damping {
    /// The paper's Eq. 12: ζ = 0.1229 f² − 5.7839 f + 68.1729.
    #[must_use]
    pub fn paper_eq12() -> Self {
        Self::Polynomial(vec![68.1729, -5.7839, 0.1229])
    }

    /// Checks the law: a finite, non-negative constant or finite coefficients.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        match self {
            Self::Constant(z) => {
                check::non_negative("coefficient", *z).map_err(DynamicsError::Damping)?;
                Ok(())
            }
            Self::Polynomial(c) => {
                if c.is_empty() {
                    return Err(DynamicsError::Damping(ParameterError::count(
                        "polynomial",
                        0,
                        "a list of at least one coefficient (the value given is its length)",
                    )));
                }
                for &x in c {
                    check::finite("polynomial", x).map_err(DynamicsError::Damping)?;
                }
                Ok(())
            }
        }
    }

    /// ζ at drive frequency f (`frequency`, Hz), in N s/m; a constant law ignores f.
    #[must_use]
    pub fn at_frequency(&self, frequency: f64) -> f64 {
        match self {
            Self::Constant(z) => *z,
            Self::Polynomial(c) => c.iter().rev().fold(0.0, |acc, &ci| acc * frequency + ci),
        }
    }

    /// Whether the law depends on the drive frequency.
    #[must_use]
    pub fn depends_on_frequency(&self) -> bool {
        matches!(self, Self::Polynomial(c) if c.len() > 1)
    }

    /// The smallest ζ over drive frequencies in [lo, hi] (Hz): exact for laws up to quadratic
    /// (the ends and the vertex), on a grid of 1000 intervals plus the ends otherwise. Used to
    /// reject laws that turn negative over a run.
    #[must_use]
    pub fn minimum_over(&self, lo: f64, hi: f64) -> f64 {
        let ends = self.at_frequency(lo).min(self.at_frequency(hi));
        match self {
            Self::Constant(z) => *z,
            Self::Polynomial(c) if c.len() <= 3 => {
                let vertex = if c.len() == 3 && c[2] != 0.0 {
                    -c[1] / (2.0 * c[2])
                } else {
                    lo
                };
                if vertex > lo && vertex < hi {
                    ends.min(self.at_frequency(vertex))
                } else {
                    ends
                }
            }
            Self::Polynomial(_) => (0..=1000)
                .map(|i| self.at_frequency(lo + (hi - lo) * f64::from(i) / 1000.0))
                .fold(ends, f64::min),
        }
    }
}
