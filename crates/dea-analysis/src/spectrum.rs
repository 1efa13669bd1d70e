//! The swept-sine test (Fig. 7c–d): the response to a linear frequency sweep, the time of its
//! peak, and its amplitude spectrum by FFT (rustfft).
//!
//! The paper's sweep rises from 0.1 Hz at 1 Hz/s for 50 s and is sampled at 1 kHz. The time of
//! peak response is the time of the largest |D − D0| among the samples; the drive frequency then
//! is f0 + k t. The spectrum is |X(f)| of D − mean(D) over the whole record (no window), at
//! the resolution 1/duration; its peak is refined by a parabola through the largest bin and its
//! neighbours.

use dea_dynamics::{Drive, Model, Sampling, SimulationOptions, SineVoltages, Trajectory, simulate};
use dea_numerics::{ParameterError, check};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;

/// A linear frequency sweep Φdc + Φac sin(2π(f0 t + k t²/2)), whose instantaneous frequency is
/// f0 + k t: finite voltages, f0 ≥ 0 and a finite, non-zero rate k (negative for a sweep
/// down).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    bias: f64,
    amplitude: f64,
    start_frequency: f64,
    rate: f64,
}

/// The values of a [`Sweep`] by name, unvalidated: Φdc (`bias`, V), Φac (`amplitude`, V), f0
/// (`start_frequency`, Hz) and k (`rate`, Hz/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepParameters {
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// f0, in Hz.
    pub start_frequency: f64,
    /// k, in Hz/s (negative for a sweep down).
    pub rate: f64,
}

impl Sweep {
    /// The sweep of `parameters`: finite voltages, f0 ≥ 0 and a finite, non-zero rate.
    pub fn new(parameters: SweepParameters) -> Result<Self, AnalysisError> {
        let SweepParameters {
            bias,
            amplitude,
            start_frequency,
            rate,
        } = parameters;
        check::finite("bias", bias)?;
        check::finite("amplitude", amplitude)?;
        check::non_negative("start_frequency", start_frequency)?;
        if !(rate.is_finite() && rate != 0.0) {
            return Err(ParameterError::new("rate", rate, "finite and not zero").into());
        }
        Ok(Self {
            bias,
            amplitude,
            start_frequency,
            rate,
        })
    }

    /// The paper's sweep of Fig. 7c: 0.1 Hz rising at 1 Hz/s.
    pub fn paper(voltages: SineVoltages) -> Result<Self, AnalysisError> {
        Self::new(SweepParameters {
            bias: voltages.bias,
            amplitude: voltages.amplitude,
            start_frequency: 0.1,
            rate: 1.0,
        })
    }

    /// The instantaneous frequency f0 + k t at time t (`time`, s), in Hz.
    #[must_use]
    pub fn frequency_at(&self, time: f64) -> f64 {
        self.start_frequency + self.rate * time
    }

    /// The drive as the ODE layer takes it.
    #[must_use]
    pub fn to_drive(&self) -> Drive {
        Drive::Sweep {
            bias: self.bias,
            amplitude: self.amplitude,
            start_frequency: self.start_frequency,
            rate: self.rate,
        }
    }
}

/// The swept-sine response and its spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweptResponse {
    /// The sampled response.
    pub response: Trajectory,
    /// The time of the largest |D − D0|, in s.
    pub peak_time: f64,
    /// The drive frequency at that time, in Hz.
    pub peak_drive_frequency: f64,
    /// Frequencies of the one-sided spectrum, in Hz.
    pub frequencies: Vec<f64>,
    /// |X(f)|, scaled so that a sine of amplitude a gives a peak of about a, in m.
    pub magnitudes: Vec<f64>,
    /// The frequency of the spectrum's largest peak, refined between bins, in Hz.
    pub spectral_peak: f64,
}

/// The record of a swept-sine test: its length, its sample rate and the solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepOptions {
    /// The record's length, in s.
    pub duration: f64,
    /// Samples per second, in Hz.
    pub sample_rate: f64,
    /// The run's solver and events.
    pub simulation: SimulationOptions,
}

impl Default for SweepOptions {
    /// The paper's record: 50 s at 1 kHz.
    fn default() -> Self {
        Self {
            duration: 50.0,
            sample_rate: 1e3,
            simulation: SimulationOptions::default(),
        }
    }
}

/// Runs a `sweep` for `options.duration` sampled at `options.sample_rate` and analyses it.
/// The record needs at least four samples for a spectrum, and a sweep down must not reach
/// 0 Hz within the duration.
///
/// # Example
/// ```
/// use dea_analysis::spectrum::{Sweep, SweepOptions, SweepParameters, swept_sine};
/// use dea_dynamics::{Damping, Model};
/// let model = Model::paper().with_damping(Damping::paper_eq12())?;
/// // A short, fast sweep through the resonance near 23.6 Hz.
/// let sweep = Sweep::new(SweepParameters { bias: 0.0, amplitude: 2e3, start_frequency: 18.0, rate: 4.0 })?;
/// let s = swept_sine(&model, &sweep, &SweepOptions { duration: 3.0, ..SweepOptions::default() })?;
/// assert!(s.peak_drive_frequency > 18.0 && s.peak_drive_frequency < 30.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn swept_sine(
    model: &Model,
    sweep: &Sweep,
    options: &SweepOptions,
) -> Result<SweptResponse, AnalysisError> {
    let duration = check::positive("duration", options.duration)?;
    let sample_rate = check::positive("sample_rate", options.sample_rate)?;
    if sweep.frequency_at(duration) < 0.0 {
        return Err(ParameterError::new(
            "duration",
            duration,
            "short enough that a sweep down stays at or above 0 Hz",
        )
        .into());
    }
    let response = simulate(
        model,
        &sweep.to_drive(),
        &Sampling::Rate {
            rate: sample_rate,
            duration,
        },
        &options.simulation,
    )?;
    let d0 = model.actuator().reference_position();
    let (ipeak, _) = response
        .position
        .iter()
        .enumerate()
        .fold((0, -1.0), |(bi, bv), (i, &d)| {
            if (d - d0).abs() > bv {
                (i, (d - d0).abs())
            } else {
                (bi, bv)
            }
        });
    let peak_time = response.time[ipeak];
    let (frequencies, magnitudes) = amplitude_spectrum(&response.position, sample_rate);
    let spectral_peak = refined_peak(&frequencies, &magnitudes).ok_or(ParameterError::new(
        "duration",
        duration,
        "long enough for at least four samples at the sample rate",
    ))?;
    Ok(SweptResponse {
        peak_drive_frequency: sweep.frequency_at(peak_time),
        response,
        peak_time,
        frequencies,
        magnitudes,
        spectral_peak,
    })
}

/// The one-sided amplitude spectrum of a record sampled at `rate` (Hz), mean removed:
/// frequencies k·rate/n and magnitudes 2|X_k|/n.
///
/// # Example
/// ```
/// use dea_analysis::spectrum::amplitude_spectrum;
/// // 3 + 0.5 sin(2π 10 t) over 1 s at 100 Hz: a peak of 0.5 at 10 Hz, the mean removed.
/// let x: Vec<f64> = (0..100).map(|i| 3.0 + 0.5 * (std::f64::consts::TAU * 0.1 * f64::from(i)).sin()).collect();
/// let (f, m) = amplitude_spectrum(&x, 100.0);
/// assert_eq!(f[10], 10.0);
/// assert!((m[10] - 0.5).abs() < 1e-12 && m[0].abs() < 1e-12);
/// ```
#[must_use]
pub fn amplitude_spectrum(signal: &[f64], rate: f64) -> (Vec<f64>, Vec<f64>) {
    let n = signal.len();
    if n < 2 {
        return (Vec::new(), Vec::new());
    }
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    let mean = signal.iter().sum::<f64>() / nf;
    let mut buf: Vec<Complex<f64>> = signal
        .iter()
        .map(|&x| Complex::new(x - mean, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let half = n / 2 + 1;
    #[allow(clippy::cast_precision_loss)]
    let freqs = (0..half).map(|k| k as f64 * rate / nf).collect();
    let mags = buf[..half].iter().map(|c| 2.0 * c.norm() / nf).collect();
    (freqs, mags)
}

/// The frequency of the largest magnitude (DC excluded), refined by a parabola through it and
/// its neighbours; `None` for a spectrum of fewer than three bins (a record of fewer than four
/// samples).
fn refined_peak(freqs: &[f64], mags: &[f64]) -> Option<f64> {
    if mags.len() < 3 {
        return None;
    }
    let (k, _) = mags
        .iter()
        .enumerate()
        .skip(1)
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if k + 1 >= mags.len() {
        return Some(freqs[k]);
    }
    let (a, b, c) = (mags[k - 1], mags[k], mags[k + 1]);
    let denom = a - 2.0 * b + c;
    let shift = if denom == 0.0 {
        0.0
    } else {
        0.5 * (a - c) / denom
    };
    Some(freqs[k] + shift * (freqs[1] - freqs[0]))
}
