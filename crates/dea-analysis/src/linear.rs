//! The linear small-signal model: the natural frequency at a DC bias and the steady response
//! of the linearised oscillator. No ODE and no damping law beyond one number: it needs only
//! the [`Oscillator`] (the actuator and the block mass) and, for the response, ζ at the drive
//! frequency.
//!
//! Linearised at the equilibrium D* under the mean-square voltage Φms = √(Φdc² + Φac²/2), the
//! force R = r0(D) + Φ² r1(D) with Φ² = Φms² + 2ΦdcΦac sin ωt − (Φac²/2) cos 2ωt drives
//!
//! ```text
//! M x'' + ζ x' + k x = −r1(D*) (2 Φdc Φac sin ωt − (Φac²/2) cos 2ωt),   k = ∂R/∂D at (D*, Φms)
//! ```
//!
//! so the response has a first harmonic of amplitude 2|r1 Φdc Φac| / |k − Mω² + iζω| and a
//! second of (|r1| Φac²/2) / |k − 4Mω² + 2iζω|. The model is exact as Φac → 0 and its error
//! grows with the stroke (docs/performance.md measures it).

use std::f64::consts::TAU;

use dea_dynamics::Oscillator;
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::failure::{FailureOptions, check_below_failure};
use crate::films::SteadyFilms;
use crate::forcing::SineForcing;
use crate::statics::{EquilibriumOptions, equilibrium};

/// The small-signal natural frequency at a DC bias.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NaturalFrequency {
    /// √((∂R/∂D)/M) / 2π, in Hz.
    pub frequency: f64,
    /// The equilibrium position at the bias, in m.
    pub position: f64,
    /// The bias, in V.
    pub bias: f64,
}

/// The natural frequency √((∂R/∂D)/M)/2π of an oscillator (an actuator with block mass M) at
/// the equilibrium under a DC bias Φdc (`bias`, V). Errors for a bias at or past failure, or
/// an unstable equilibrium. Needs no ODE and no damping law.
///
/// # Example
/// ```
/// use dea_analysis::linear::natural_frequency;
/// use dea_dynamics::Oscillator;
/// let n = natural_frequency(&Oscillator::paper(), 0.0)?;
/// // The paper's Fig. 7d: 47.28 Hz.
/// assert!((n.frequency / 47.28 - 1.0).abs() < 2e-3);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn natural_frequency<F: SteadyFilms>(
    oscillator: &Oscillator<F>,
    bias: f64,
) -> Result<NaturalFrequency, AnalysisError> {
    let bias = check::finite("bias", bias)?;
    let films = oscillator.films();
    films.static_failure()?.admit(bias)?;
    let position = films.equilibrium_position(bias)?;
    let stiffness = films.force_and_stiffness(position, bias)?.1;
    if stiffness <= 0.0 {
        return Err(AnalysisError::Unstable {
            position,
            stiffness,
        });
    }
    Ok(NaturalFrequency {
        frequency: (stiffness / oscillator.mass()).sqrt() / TAU,
        position,
        bias,
    })
}

/// The small-signal natural frequency √((∂R/∂D)/M) / 2π in Hz of an oscillator at any position D (`position`,
/// m) under a constant voltage Φ (`voltage`, V); `None` where the stiffness is not positive (an
/// unstable point has no natural frequency).
///
/// # Example
/// ```
/// use dea_analysis::linear::{natural_frequency, natural_frequency_at};
/// use dea_dynamics::Oscillator;
/// let o = Oscillator::paper();
/// let d0 = o.actuator().reference_position();
/// let at_d0 = natural_frequency_at(&o, d0, 0.0)?.unwrap();
/// assert_eq!(at_d0, natural_frequency(&o, 0.0)?.frequency);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn natural_frequency_at<F: SteadyFilms>(
    oscillator: &Oscillator<F>,
    position: f64,
    voltage: f64,
) -> Result<Option<f64>, AnalysisError> {
    let voltage = check::finite("voltage", voltage)?;
    let k = oscillator.films().force_and_stiffness(position, voltage)?.1;
    Ok((k > 0.0).then(|| (k / oscillator.mass()).sqrt() / TAU))
}

/// The steady response of the linearised oscillator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SmallSignalResponse {
    /// The drive frequency, in Hz.
    pub frequency: f64,
    /// Half the peak-to-peak of D, in m.
    pub amplitude: f64,
    /// The mean of D: the equilibrium under the mean-square voltage, in m.
    pub mean: f64,
    /// The amplitude of the first harmonic (at f), in m; zero without bias.
    pub first_harmonic: f64,
    /// The amplitude of the second harmonic (at 2f), in m.
    pub second_harmonic: f64,
}

/// The small-signal response of an oscillator with damping ζ at the drive frequency
/// (`damping`, N s/m) to a sine `forcing`. Errors for a drive whose peak reaches failure or an
/// unstable mean equilibrium.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::linear::small_signal_response;
/// use dea_dynamics::Oscillator;
/// // Far below resonance the response is the static one: a pure second harmonic without bias.
/// let r = small_signal_response(&Oscillator::paper(), 0.181, &SineForcing::new(Sine { bias: 0.0, amplitude: 100.0, frequency: 0.01 })?)?;
/// assert_eq!(r.first_harmonic, 0.0);
/// assert!(r.amplitude > 0.0 && (r.amplitude / r.second_harmonic - 1.0).abs() < 1e-12);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn small_signal_response(
    oscillator: &Oscillator,
    damping: f64,
    forcing: &SineForcing,
) -> Result<SmallSignalResponse, AnalysisError> {
    let (actuator, mass) = (oscillator.actuator(), oscillator.mass());
    let zeta = check::non_negative("damping", damping)?;
    check_below_failure(
        actuator,
        forcing.drive().peak_voltage(),
        &FailureOptions::default(),
    )?;
    let rms = forcing.drive().rms_voltage();
    let eq = equilibrium(actuator, rms, &EquilibriumOptions::default())?;
    if !eq.stable {
        return Err(AnalysisError::Unstable {
            position: eq.position,
            stiffness: eq.stiffness,
        });
    }
    let s = actuator.split(eq.position)?;
    let k = s.stiffness(rms);
    let w = TAU * forcing.frequency();
    let (bias, ac) = (forcing.bias(), forcing.amplitude());
    let gain = |w: f64| 1.0 / ((k - mass * w * w).powi(2) + (zeta * w).powi(2)).sqrt();
    let first = 2.0 * (s.electrical * bias * ac).abs() * gain(w);
    let second = s.electrical.abs() * 0.5 * ac * ac * gain(2.0 * w);
    let amplitude = if first == 0.0 || second == 0.0 {
        first + second
    } else {
        // Two harmonics with their phases: half the peak-to-peak of their sum from 4096 samples
        // of a period; the grid's error, about (π/4096)² of the amplitude, is far below the
        // linear model's own.
        let phase = |w: f64| (zeta * w).atan2(k - mass * w * w);
        let (p1, p2) = (phase(w), phase(2.0 * w));
        let n = 4096;
        let (mut hi, mut lo) = (f64::MIN, f64::MAX);
        for j in 0..n {
            #[allow(clippy::cast_precision_loss)]
            let t = TAU * j as f64 / n as f64;
            let x = first * (t - p1).sin() - second * (2.0 * t - p2).cos();
            hi = hi.max(x);
            lo = lo.min(x);
        }
        0.5 * (hi - lo)
    };
    Ok(SmallSignalResponse {
        frequency: forcing.frequency(),
        amplitude,
        mean: eq.position,
        first_harmonic: first,
        second_harmonic: second,
    })
}
