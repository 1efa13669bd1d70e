//! Prints the paper's actuator: its reference position, natural frequency and static curve.
//!
//! Run with `cargo run --release -p dea-dynamics --example paper_actuator`.

use dea_dynamics::{DynamicsError, Model};

fn main() -> Result<(), DynamicsError> {
    let model = Model::paper();
    let (a, mass) = (model.actuator(), model.mass());
    let d0 = a.reference_position();
    let k = a.stiffness(d0, 0.0)?;
    println!("reference position D0 = {:.4} mm", d0 * 1e3);
    println!(
        "small-signal natural frequency at D0 = {:.3} Hz (paper's FFT peak: 47.28 Hz)",
        (k / mass).sqrt() / (2.0 * std::f64::consts::PI)
    );
    println!("static curve, exact inverse Phi(D):");
    println!("{:>10} {:>12}", "D - D0/mm", "Phi/kV");
    for i in 0..=10 {
        let d = d0 + 0.4e-3 * f64::from(i);
        println!(
            "{:>10.2} {:>12.4}",
            (d - d0) * 1e3,
            a.static_voltage(d)? / 1e3
        );
    }
    Ok(())
}
