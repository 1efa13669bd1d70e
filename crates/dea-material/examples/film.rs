//! The paper's film under an equibiaxial pre-stretch: its stresses without and with voltage,
//! and its loss-of-tension and breakdown voltages.
//!
//! Run with `cargo run -p dea-material --example film`.

use dea_material::{Material, MaterialError};

fn main() -> Result<(), MaterialError> {
    let film = Material::oppo_band_8003();
    let thickness = 0.224e-3; // H0, m, before pre-stretch
    println!(
        "{:>6} {:>12} {:>12} {:>10} {:>10}",
        "lambda", "sigma_r/kPa", "sigma_h/kPa", "LT/kV", "EB/kV"
    );
    for i in 0..=6 {
        let l = 1.0 + 0.25 * f64::from(i);
        let [sr, sh] = film.cauchy_stresses(l, l, 0.0)?;
        let lt = film.loss_of_tension_voltage(thickness, l, l)?;
        let eb = film.breakdown_voltage(thickness, l, l)?;
        println!(
            "{l:>6.2} {:>12.3} {:>12.3} {:>10.3} {:>10.3}",
            sr / 1e3,
            sh / 1e3,
            lt / 1e3,
            eb / 1e3
        );
    }
    Ok(())
}
