//! What a fit is fitted to: the rows of a data file, and the drive they were measured under.

use dea_analysis::forcing::{SineDrive, SineVoltages};
use dea_dynamics::Drive;

use crate::SceneError;

/// What was measured: the rows of the data file.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured {
    /// (Φ, D − D0) pairs, in V and m.
    Static(Vec<[f64; 2]>),
    /// (f, amplitude) pairs, in Hz and m, under Φac = `amplitude` and Φdc = `bias` (V).
    Amplitudes {
        /// The points.
        points: Vec<[f64; 2]>,
        /// Φac, in V.
        amplitude: f64,
        /// Φdc, in V.
        bias: f64,
    },
    /// (t, D − D0) pairs, in s and m, of a run from rest at D0 under Φdc + Φac sin(2πft)
    /// (`bias`, `amplitude`, V; `frequency`, Hz), or without a frequency a step to Φdc.
    Transient {
        /// The points.
        points: Vec<[f64; 2]>,
        /// Φdc, in V.
        bias: f64,
        /// Φac, in V (unused for a step).
        amplitude: f64,
        /// f, in Hz; `None` for a step.
        frequency: Option<f64>,
    },
}

impl Measured {
    /// The measurements of a data file from its header and rows: `voltage,displacement`,
    /// `frequency,amplitude` (needs `amplitude`, Φac in V) or `time,displacement` (a step to
    /// Φdc = `bias` without `amplitude`, else a sine that needs `frequency`). Errors name
    /// `data` (the header) or the missing `amplitude` or `frequency`.
    pub fn from_data(
        header: &[String; 2],
        points: Vec<[f64; 2]>,
        bias: f64,
        amplitude: Option<f64>,
        frequency: Option<f64>,
    ) -> Result<Self, SceneError> {
        Ok(match (header[0].as_str(), header[1].as_str()) {
            ("voltage", "displacement") => Self::Static(points),
            ("frequency", "amplitude") => Self::Amplitudes {
                points: crate::data::check_amplitudes(points, "data")?,
                amplitude: amplitude.ok_or_else(|| {
                    SceneError::missing(
                        "amplitude",
                        "amplitude data need the Φac they were measured at",
                    )
                })?,
                bias,
            },
            ("time", "displacement") => {
                let amplitude = amplitude.unwrap_or(0.0);
                let frequency = if amplitude == 0.0 {
                    None
                } else {
                    Some(frequency.ok_or_else(|| {
                        SceneError::missing(
                            "frequency",
                            "transient data under a sine need its frequency",
                        )
                    })?)
                };
                Self::Transient {
                    points,
                    bias,
                    amplitude,
                    frequency,
                }
            }
            _ => {
                return Err(SceneError::invalid(
                    "data",
                    format!("(the header {:?})", header.join(",")),
                    "a header of voltage,displacement, frequency,amplitude or time,displacement",
                ));
            }
        })
    }

    /// The names of the abscissa and the ordinate, as the data file's header has them.
    #[must_use]
    pub fn header(&self) -> [&'static str; 2] {
        match self {
            Self::Static(_) => ["voltage", "displacement"],
            Self::Amplitudes { .. } => ["frequency", "amplitude"],
            Self::Transient { .. } => ["time", "displacement"],
        }
    }

    /// The measured points.
    #[must_use]
    pub fn points(&self) -> &[[f64; 2]] {
        match self {
            Self::Static(p)
            | Self::Amplitudes { points: p, .. }
            | Self::Transient { points: p, .. } => p,
        }
    }
}

/// The sine drive of measured amplitudes (Φdc, Φac), or the analysis's refusal.
pub(super) fn sine_drive(
    bias: f64,
    amplitude: f64,
) -> Result<SineDrive, dea_analysis::AnalysisError> {
    SineDrive::new(SineVoltages { bias, amplitude })
}

/// The drive of a measured transient: the sine at `frequency`, or without one Φdc alone.
pub(super) fn transient_drive(bias: f64, amplitude: f64, frequency: Option<f64>) -> Drive {
    match frequency {
        Some(frequency) => Drive::Sine {
            bias,
            amplitude,
            frequency,
        },
        None => Drive::Constant { voltage: bias },
    }
}
