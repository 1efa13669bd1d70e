//! The questions a designer asks of the paper's actuator, one call each: failure, natural
//! frequency, a steady state with its stability, and the resonance of a frequency response.
//!
//! Run with `cargo run --release -p dea-analysis --example design`.

use dea_analysis::AnalysisError;
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::harmonic::{HarmonicOptions, harmonic_balance};
use dea_analysis::linear::natural_frequency;
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_dynamics::SineVoltages;
use dea_dynamics::{Damping, Model};

fn main() -> Result<(), AnalysisError> {
    let model = Model::paper().with_damping(Damping::paper_eq12())?;
    let a = model.actuator();
    let f = failure(a, &FailureOptions::default())?;
    println!(
        "first failure: {} at {:.3} kV, {:.4} mm above D0",
        f.mode,
        f.voltage / 1e3,
        f.displacement * 1e3
    );
    let n = natural_frequency(&model.oscillator(), 0.0)?;
    println!("natural frequency at D0: {:.3} Hz", n.frequency);
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 23.6,
    })?;
    let hb = harmonic_balance(&model, &forcing, None, &HarmonicOptions::default())?;
    let shot = periodic_orbit(&model, &forcing, None, &ShootingOptions::default())?;
    println!(
        "steady amplitude at 23.6 Hz: {:.6} mm by harmonic balance (error estimate {:.1e} m), {:.6} mm by shooting; stable: {}",
        hb.amplitude * 1e3,
        hb.error_estimate,
        shot.amplitude * 1e3,
        shot.stable
    );
    let grid: Vec<f64> = (0..=40).map(|i| 20.0 + 0.2 * f64::from(i)).collect();
    let r = frequency_response(
        &model,
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })?,
        &grid,
        &ResponseOptions::default(),
    )?;
    println!(
        "resonance: {:.4} Hz, {:.4} mm (paper: 23.59 Hz)",
        r.resonance.frequency,
        r.resonance.amplitude * 1e3
    );
    Ok(())
}
