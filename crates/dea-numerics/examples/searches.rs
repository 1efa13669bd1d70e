//! The three searches of dea-numerics on problems with known answers, and a refused parameter.
//!
//! Run with `cargo run -p dea-numerics --example searches`.

use dea_numerics::{check, roots};

fn main() -> Result<(), dea_numerics::ParameterError> {
    // √2 by Newton's method safeguarded by the bracket [1, 2].
    let sqrt2 = roots::newton_bracketed(|x| Ok((x * x - 2.0, 2.0 * x)), (1.0, 2.0), 1e-15, 100)?;
    println!(
        "Newton:        sqrt(2) = {sqrt2:.15} (error {:.1e})",
        sqrt2 - 2f64.sqrt()
    );
    // ln 2 by bisection of 2 − exp(x), positive at 0 and negative at 1.
    let (lo, hi) = roots::bisect(|x| Ok(2.0 - x.exp()), (0.0, 1.0), 1.0, 1e-12, f64::INFINITY)?;
    println!("bisection:     ln 2 in [{lo:.12}, {hi:.12}]");
    // The maximum of x e^−x, at x = 1.
    let (x, fx) = roots::golden_section_max(|x| Ok(x * (-x).exp()), (0.1, 5.0), 1e-10)?;
    println!("golden search: max of x exp(-x) = {fx:.12} at x = {x:.9}");
    // A rule refuses what it must, naming the parameter.
    match check::positive("mass", -1.0) {
        Ok(_) => println!("unexpected: a negative mass was accepted"),
        Err(e) => println!("refused:       {e}"),
    }
    Ok(())
}
