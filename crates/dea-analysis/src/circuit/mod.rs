//! Periodic orbits with a driving circuit ([`dea_dynamics::Circuit`]), the film's voltage a
//! state, by either steady-state method:
//!
//! - **shooting** ([`circuit_orbit`]): the state is (D, Ḋ, v) and the orbit a fixed point of
//!   the period map found by the one Newton iteration of [`crate::periodic`], its monodromy
//!   matrix from the circuit's variational equations ([`dea_dynamics::circuit_flow_map`]);
//! - **harmonic balance** ([`circuit_harmonic_balance`]): D and the film's charge Q are
//!   Fourier series, solved by the one harmonic balance of [`crate::harmonic::problem`] with
//!   the charge as its internal state, and the film voltage v = Q/C(D) given as its Fourier
//!   series.
//!
//! The period is the drive's 1/f even without a bias: the film's voltage, unlike the force,
//! changes sign with the drive's.
//!
//! Over the orbit's period, [`CircuitCycle`] gives what the source delivers (∮ Φs i dt, the
//! series resistance's loss included), the power, the source current's peak and rms, the power
//! factor, each loss, and the harmonic distortion of D. A circuit with a current limit is
//! refused here (its flow is not smooth across the switches; a transient serves it).

mod branch;
mod envelope;
mod harmonic;
mod orbit;
mod response;

pub use branch::{
    CircuitBranch, CircuitBranchOptions, CircuitBranchPoint, CircuitSpecial, circuit_branch,
};
pub use envelope::circuit_envelope;
pub use harmonic::{CircuitProblem, circuit_harmonic_balance};
pub use orbit::{CircuitModel, CircuitOrbit, circuit_orbit};
pub use response::{CircuitMethod, RollOffPoint, circuit_response, roll_off};

use dea_dynamics::EnergyBalance;
use serde::{Deserialize, Serialize};

use crate::forcing::SineForcing;
/// The electrical figures of one period 1/f of a circuit's orbit, in SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CircuitCycle {
    /// ∮ Φs i dt, what the source delivers, in J.
    pub electrical_energy: f64,
    /// `electrical_energy` × f, in W.
    pub average_power: f64,
    /// The largest |i| of the source, in A.
    pub peak_current: f64,
    /// Its root-mean-square, in A.
    pub rms_current: f64,
    /// The average power over the source's rms voltage times its rms current.
    pub power_factor: Option<f64>,
    /// ∮ ζ Ḋ² dt, in J.
    pub damping_loss: f64,
    /// ∮ i² Rs dt, in J.
    pub series_loss: f64,
    /// ∮ v²/Rl dt, in J.
    pub leakage_loss: f64,
    /// The energy left unaccounted over the period (delivered less the losses and the change
    /// of the stored energies), in J: the orbit's and the solver's error.
    pub residual: f64,
    /// The largest |v| of the film, in V.
    pub peak_film_voltage: f64,
    /// Half the peak-to-peak of v, in V: beside the drive's amplitude, the circuit's gain.
    pub film_voltage_swing: f64,
    /// The total harmonic distortion of D over the harmonics of `distortion_fundamental`.
    pub thd: Option<f64>,
    /// f with a bias, 2f without, in Hz.
    pub distortion_fundamental: f64,
}

/// What harmonic balance adds to a circuit's orbit: every state's Fourier series over the
/// period 1/f, [a0, a1, b1, …, aH, bH], and the balance's own error figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CircuitSeries {
    /// D's coefficients, in m.
    pub position: Vec<f64>,
    /// The film's charge Q, in C.
    pub charge: Vec<f64>,
    /// The film's voltage v = Q/C(D), in V: the first 2H + 1 coefficients of v sampled on the
    /// error-estimate grid.
    pub film_voltage: Vec<f64>,
    /// The largest D over the period, in m.
    pub max: f64,
    /// The smallest D over the period, in m.
    pub min: f64,
    /// The largest force residual on the error-estimate grid, in N.
    pub residual_force: f64,
    /// An estimate of the error in D, in m (as [`crate::harmonic::HarmonicSolution`]'s).
    pub error_estimate: f64,
    /// Evaluations of the force balance.
    pub force_evaluations: u64,
}

impl CircuitSeries {
    /// H, the number of harmonics.
    #[must_use]
    pub fn harmonics(&self) -> usize {
        (self.position.len() - 1) / 2
    }
}

/// One period of a circuit's orbit at equally spaced samples (its end, which repeats its
/// start, left out).
pub(crate) struct PeriodSamples<'a> {
    /// Φs, in V.
    pub(crate) source_voltage: &'a [f64],
    /// The source's current, in A.
    pub(crate) current: &'a [f64],
    /// v, in V.
    pub(crate) film_voltage: &'a [f64],
}

/// The cycle's figures of `forcing`'s orbit from its period's samples `s`, the energies `e`
/// over the period, and `magnitudes`, the moduli of D's Fourier coefficients over harmonics of
/// 1/f (index k the k-th, 0 the mean) from which the distortion is taken.
pub(crate) fn cycle_of(
    s: &PeriodSamples<'_>,
    e: &EnergyBalance,
    magnitudes: &[f64],
    forcing: &SineForcing,
) -> CircuitCycle {
    #[allow(clippy::cast_precision_loss)]
    let nf = s.current.len() as f64;
    let f = forcing.frequency();
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / nf).sqrt();
    let peak = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let average_power = e.delivered * f;
    let (rms_current, rms_voltage) = (rms(s.current), rms(s.source_voltage));
    let fundamental = if forcing.bias() == 0.0 { 2 } else { 1 };
    let (hi, lo) = s
        .film_voltage
        .iter()
        .fold((f64::MIN, f64::MAX), |(a, b), x| (a.max(*x), b.min(*x)));
    CircuitCycle {
        electrical_energy: e.delivered,
        average_power,
        peak_current: peak(s.current),
        rms_current,
        power_factor: (rms_current > 0.0 && rms_voltage > 0.0)
            .then(|| average_power / (rms_voltage * rms_current)),
        damping_loss: e.damping_loss,
        series_loss: e.series_loss,
        leakage_loss: e.leakage_loss,
        residual: e.residual,
        peak_film_voltage: peak(s.film_voltage),
        film_voltage_swing: 0.5 * (hi - lo),
        thd: distortion(magnitudes, fundamental),
        #[allow(clippy::cast_precision_loss)]
        distortion_fundamental: f * fundamental as f64,
    }
}

/// √(Σ_{m≥2} |X_{mp}|²) / |X_p| of the moduli `magnitudes` of D's Fourier coefficients
/// (index k the k-th harmonic of 1/f), p = `fundamental`; `None` where |X_p| is zero.
fn distortion(magnitudes: &[f64], fundamental: usize) -> Option<f64> {
    let first = magnitudes.get(fundamental).copied().unwrap_or(0.0);
    let rest: f64 = magnitudes
        .iter()
        .skip(2 * fundamental)
        .step_by(fundamental)
        .map(|m| m * m)
        .sum();
    (first > 0.0).then(|| rest.sqrt() / first)
}
