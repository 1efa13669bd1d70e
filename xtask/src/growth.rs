//! `cargo run --release -p xtask -- cost-growth`: how each analysis's cost grows with its
//! work (frequencies of a response, cells of a failure map, harmonics of harmonic balance,
//! periods of a transient, Φac values of a bifurcation diagram), the exponent of a power law
//! fitted by least squares on log–log, and the speed-up on two threads where the analysis is
//! parallel. Writes its section of docs/performance.md between markers.

use dea_analysis::bifurcation::{BifurcationOptions, bifurcation_diagram};
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::harmonic::{HarmonicOptions, HarmonicWorkspace, Harmonics, harmonic_balance_in};
use dea_analysis::maps::{frame_support_grid, map_designs};
use dea_analysis::response::{ResponseOptions, frequency_response, frequency_responses};
use dea_dynamics::SineVoltages;
use dea_dynamics::{Damping, Drive, Model, Sampling, SimulationOptions, simulate};
use dea_geometry::Geometry;
use dea_material::Material;

use crate::perf::{err, human, timed};

type R<T> = Result<T, String>;

const BEGIN: &str = "<!-- cost-growth:begin";
const END: &str = "<!-- cost-growth:end -->\n";

/// One analysis: its name, what its work counts, the sizes measured with their times, and the
/// two-thread speed-up at the largest size where it is parallel.
struct Growth {
    analysis: &'static str,
    work: &'static str,
    points: Vec<(usize, f64)>,
    speedup: Option<f64>,
}

/// The exponent p of time ≈ c nᵖ, by least squares on (ln n, ln t).
fn exponent(points: &[(usize, f64)]) -> f64 {
    #[allow(clippy::cast_precision_loss)]
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|&(n, t)| ((n as f64).ln(), t.ln()))
        .collect();
    #[allow(clippy::cast_precision_loss)]
    let k = xy.len() as f64;
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / k,
        xy.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

fn pool(threads: usize) -> R<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(err)
}

#[allow(clippy::cast_precision_loss)]
fn spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1).max(1) as f64)
        .collect()
}

fn response_growth() -> R<Growth> {
    let model = Model::paper();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2e3,
    })
    .map_err(err)?;
    let o = ResponseOptions::default();
    let mut points = Vec::new();
    for n in [25, 50, 100, 200, 400] {
        let f = spaced(15.0, 35.0, n);
        let (t, ()) = pool(1)?.install(|| {
            timed(5, || {
                frequency_response(&model, &drive, &f, &o)
                    .map(|_| ())
                    .map_err(err)
            })
        })?;
        points.push((n, t));
    }
    // Parallel over models: eight dampings, 200 frequencies each.
    let models = (0..8)
        .map(|i| Model::paper().with_damping(Damping::Constant(0.1 + 0.05 * f64::from(i))))
        .collect::<Result<Vec<_>, _>>()
        .map_err(err)?;
    let f = spaced(15.0, 35.0, 200);
    let run = || -> R<()> {
        for r in frequency_responses(&models, &drive, &f, &o) {
            r.map_err(err)?;
        }
        Ok(())
    };
    let (serial, ()) = pool(1)?.install(|| timed(3, run))?;
    let (parallel, ()) = pool(2)?.install(|| timed(3, run))?;
    Ok(Growth {
        analysis: "frequency response (harmonic balance, H = 8; 2 kV, 15–35 Hz)",
        work: "frequencies",
        points,
        speedup: Some(serial / parallel),
    })
}

fn map_growth() -> R<Growth> {
    let m = Material::oppo_band_8003();
    let opts = FailureOptions::default();
    let mut points = Vec::new();
    let mut speedup = None;
    for side in [10usize, 32, 100, 316] {
        let grid = frame_support_grid(
            &Geometry::paper(),
            &spaced(0.02, 0.05, side),
            &spaced(0.02, 0.04, side),
        );
        let run = || -> R<()> {
            for (_, r) in map_designs(&grid, &m, |a| failure(a, &opts)).iter() {
                r.as_ref().map_err(err)?;
            }
            Ok(())
        };
        let (serial, ()) = pool(1)?.install(|| timed(3, run))?;
        let (parallel, ()) = pool(2)?.install(|| timed(3, run))?;
        points.push((side * side, serial));
        speedup = Some(serial / parallel);
    }
    Ok(Growth {
        analysis: "failure map (one failure walk per cell)",
        work: "cells",
        points,
        speedup,
    })
}

fn harmonics_growth() -> R<Growth> {
    let model = Model::paper();
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    })
    .map_err(err)?;
    let mut points = Vec::new();
    for h in [2, 4, 8, 16, 32, 64] {
        let harmonics = Harmonics::new(h).map_err(err)?;
        let mut ws = HarmonicWorkspace::new(harmonics).map_err(err)?;
        let o = HarmonicOptions {
            harmonics,
            ..HarmonicOptions::default()
        };
        let (t, ()) = timed(15, || {
            harmonic_balance_in(&mut ws, &model, &forcing, None, &o)
                .map(|_| ())
                .map_err(err)
        })?;
        points.push((h, t));
    }
    Ok(Growth {
        analysis: "one harmonic-balance orbit (24.1 Hz, 2 kV, from the RMS equilibrium)",
        work: "harmonics",
        points,
        speedup: None,
    })
}

fn transient_growth() -> R<Growth> {
    let model = Model::paper();
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    };
    let mut points = Vec::new();
    for periods in [10usize, 30, 100, 300, 1000] {
        #[allow(clippy::cast_precision_loss)]
        let sampling = Sampling::Rate {
            rate: 20.0 * 24.1,
            duration: periods as f64 / 24.1,
        };
        let (t, ()) = timed(3, || {
            simulate(&model, &drive, &sampling, &SimulationOptions::default())
                .map(|_| ())
                .map_err(err)
        })?;
        points.push((periods, t));
    }
    Ok(Growth {
        analysis: "transient (DOP853, rtol 1e-8; 24.1 Hz, 20 samples a period)",
        work: "periods",
        points,
        speedup: None,
    })
}

fn bifurcation_growth() -> R<Growth> {
    let model = Model::paper()
        .with_damping(Damping::Constant(0.05))
        .map_err(err)?;
    let o = BifurcationOptions {
        points: 20,
        ..BifurcationOptions::default()
    };
    let mut points = Vec::new();
    for n in [5usize, 10, 20, 40] {
        let amplitudes = spaced(1e3, 6e3, n);
        let (t, ()) = timed(1, || {
            bifurcation_diagram(&model, 0.0, 24.1, &amplitudes, &o)
                .map(|_| ())
                .map_err(err)
        })?;
        points.push((n, t));
    }
    Ok(Growth {
        analysis: "bifurcation diagram (ζ = 0.05, 24.1 Hz, 20 Poincaré points each)",
        work: "Φac values",
        points,
        speedup: None,
    })
}

/// Measures every analysis and rewrites its section of docs/performance.md.
pub fn cost_growth(root: &std::path::Path) -> R<()> {
    let mut rows = String::new();
    for measure in [
        response_growth,
        map_growth,
        harmonics_growth,
        transient_growth,
        bifurcation_growth,
    ] {
        let g = measure()?;
        eprintln!("{} ... exponent {:.2}", g.analysis, exponent(&g.points));
        let sizes: Vec<String> = g
            .points
            .iter()
            .map(|(n, t)| format!("{n}: {}", human(*t)))
            .collect();
        rows.push_str(&format!(
            "| {} | {} | {} | {:.2} | {} |\n",
            g.analysis,
            g.work,
            sizes.join(", "),
            exponent(&g.points),
            g.speedup
                .map_or("serial".to_string(), |s| format!("{s:.2}")),
        ));
    }
    let section = format!(
        "{BEGIN} (generated by `cargo run --release -p xtask -- cost-growth`; do not edit) -->\n\
         One thread unless stated; medians of repeated runs. The exponent p fits time ≈ c nᵖ by\n\
         least squares on log–log; the speed-up is one thread's time over two threads' at the\n\
         largest size (the response: eight models of 200 frequencies, one per task).\n\n\
         | analysis | work n | n: time | p | two threads |\n|---|---|---|---|---|\n{rows}{END}"
    );
    crate::replace_section(root, (BEGIN, END), &section, "How cost grows")
}
