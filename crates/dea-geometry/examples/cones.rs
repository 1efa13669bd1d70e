//! The two cones of the paper's actuator as the block moves from one frame to the other.
//!
//! Run with `cargo run -p dea-geometry --example cones`.

use dea_geometry::{Geometry, GeometryError};

fn main() -> Result<(), GeometryError> {
    let g = Geometry::paper();
    let l0 = g.support_length();
    println!(
        "{:>8} {:>14} {:>12} {:>14} {:>12}",
        "D/mm", "active lambda", "sin theta", "passive lambda", "sin theta"
    );
    for i in 0..=7 {
        let d = l0 * f64::from(i) / 7.0;
        let (a, p) = (g.active_cone(d)?, g.passive_cone(d)?);
        println!(
            "{:>8.2} {:>14.5} {:>12.5} {:>14.5} {:>12.5}",
            d * 1e3,
            a.radial_stretch,
            a.sin_theta,
            p.radial_stretch,
            p.sin_theta
        );
    }
    Ok(())
}
