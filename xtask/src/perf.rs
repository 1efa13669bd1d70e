//! `cargo run --release -p xtask -- work-precision`: the speed–accuracy trade of every method,
//! measured on this machine and written into docs/performance.md (between markers) with
//! work-precision diagrams under docs/figures/.

use std::time::Instant;

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::SineForcing;
use dea_analysis::harmonic::{HarmonicOptions, Harmonics, harmonic_balance};
use dea_analysis::linear::small_signal_response;
use dea_analysis::maps::{frame_support_grid, map_designs};
use dea_analysis::settle::{SettleOptions, settled_amplitude};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_dynamics::{
    Actuator, Damping, Drive, Method, Model, Sampling, SimulationOptions, SolverOptions, simulate,
};
use dea_geometry::Geometry;
use dea_material::Material;

use dea_analysis::forcing::Sine;
use dea_scene::plot::{Mark, Series, chart};

type R<T> = Result<T, String>;

pub(crate) fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The median wall time in seconds of `f` over `repeats` runs (at least one), and its result.
pub(crate) fn timed<T>(repeats: usize, mut f: impl FnMut() -> R<T>) -> R<(f64, T)> {
    let mut times = Vec::new();
    let mut out = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        let v = f()?;
        times.push(t.elapsed().as_secs_f64());
        out = Some(v);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    out.map(|v| (median, v)).ok_or_else(|| "no run".to_string())
}

/// How many repeats fit a budget, from one trial run's time.
fn repeats_for(trial: f64) -> usize {
    if trial < 0.01 {
        15
    } else if trial < 0.2 {
        5
    } else {
        1
    }
}

struct Row {
    method: String,
    setting: String,
    error: f64,
    seconds: f64,
    evaluations: u64,
}

fn options(method: Method, rtol: f64) -> SimulationOptions {
    SimulationOptions {
        solver: SolverOptions {
            method,
            rtol,
            // The state is the displacement from D0 (about 0.4 mm here): an absolute tolerance
            // a thousandth of a millimetre times rtol keeps the relative one in charge.
            atol: rtol * 1e-6,
            ..SolverOptions::default()
        },
        ..SimulationOptions::default()
    }
}

/// T1: the Fig. 6 transient, 2 s at 1 kHz, for each solver and tolerance.
fn task_t1() -> R<(Vec<Row>, String)> {
    let model = Model::paper();
    let drive = Drive::Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: 24.1,
    };
    let sampling = Sampling::Rate {
        rate: 1e3,
        duration: 2.0,
    };
    let run =
        |m: Method, rtol: f64| simulate(&model, &drive, &sampling, &options(m, rtol)).map_err(err);
    let reference = run(Method::Tsit45, 1e-14)?;
    let check_a = run(Method::Tsit45, 1e-13)?;
    let check_b = run(Method::Bdf, 1e-12)?;
    let check_c = run(Method::Dop853, 1e-13)?;
    let dev = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let ref_err = dev(&reference.position, &check_a.position);
    let cross = dev(&reference.position, &check_b.position);
    let cross_rk8 = dev(&reference.position, &check_c.position);
    let mut rows = Vec::new();
    for method in Method::ALL {
        for e in 3..=12 {
            let rtol = 10f64.powi(-e);
            // Second-order TR-BDF2 needs millions of steps below 1e-10; it is left out there.
            if method == Method::TrBdf2 && e > 10 {
                continue;
            }
            let t0 = Instant::now();
            let trial = run(method, rtol)?;
            let n = repeats_for(t0.elapsed().as_secs_f64());
            let (secs, r) = timed(n, || run(method, rtol))?;
            let _ = trial;
            rows.push(Row {
                method: method.name().into(),
                setting: format!("rtol {rtol:.0e}"),
                error: dev(&r.position, &reference.position),
                seconds: secs,
                evaluations: r.stats.force_evaluations,
            });
        }
    }
    let note = format!(
        "Reference: Tsit45 at rtol 1e-14. Its error is estimated by its largest deviation from Tsit45 at rtol 1e-13, {ref_err:.1e} m, and it agrees with BDF at rtol 1e-12 to {cross:.1e} m and with DOP853 (this crate's own code, not diffsol's) at rtol 1e-13 to {cross_rk8:.1e} m; the smallest error in the table is {:.1e} m.",
        rows.iter().map(|r| r.error).fold(f64::INFINITY, f64::min)
    );
    Ok((rows, note))
}

/// T2's reference amplitude (shooting with rtol 1e-13, Newton to 1e-14 L0, 8192 samples) and
/// harmonic balance's with 16 harmonics, which checks it.
fn t2_reference(model: &Model, drive: &SineForcing) -> R<(f64, f64)> {
    let tight = ShootingOptions {
        solver: SolverOptions {
            rtol: 1e-13,
            atol: 1e-19,
            ..SolverOptions::default()
        },
        tolerance: 1e-14,
        samples: 8192,
        ..ShootingOptions::default()
    };
    let reference = periodic_orbit(model, drive, None, &tight)
        .map_err(err)?
        .amplitude;
    let hb16 = harmonic_balance(
        model,
        drive,
        None,
        &HarmonicOptions {
            harmonics: Harmonics::new(16).map_err(err)?,
            ..HarmonicOptions::default()
        },
    )
    .map_err(err)?
    .amplitude;
    Ok((reference, hb16))
}

/// T2: one steady-state amplitude at resonance (23.59 Hz, ζ of Eq. 12).
fn task_t2() -> R<(Vec<Row>, String)> {
    let model = Model::paper()
        .with_damping(Damping::paper_eq12())
        .map_err(err)?;
    let f = 23.59;
    let drive = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2e3,
        frequency: f,
    })
    .map_err(err)?;
    let (reference, hb16) = t2_reference(&model, &drive)?;
    let rel = |a: f64| (a / reference - 1.0).abs();
    let mut rows = Vec::new();
    // Settled transient: integrate period by period from rest until the amplitude changes by
    // less than eps between periods.
    for eps in [1e-3, 1e-5, 1e-7, 1e-9] {
        let opts = SettleOptions {
            change: eps,
            ..SettleOptions::default()
        };
        let settle = || -> R<(f64, u64)> {
            let s = settled_amplitude(&model, &drive, None, &opts).map_err(err)?;
            Ok((s.amplitude, s.stats.force_evaluations))
        };
        let (secs, (amp, evals)) = timed(3, settle)?;
        rows.push(Row {
            method: "settled transient".into(),
            setting: format!("change < {eps:.0e}"),
            error: rel(amp),
            seconds: secs,
            evaluations: evals,
        });
    }
    for e in [6, 8, 10, 12] {
        let rtol = 10f64.powi(-e);
        let opts = ShootingOptions {
            solver: SolverOptions {
                rtol,
                atol: rtol * 1e-6,
                ..SolverOptions::default()
            },
            tolerance: rtol,
            samples: if e <= 8 { 256 } else { 1024 },
            ..ShootingOptions::default()
        };
        let (secs, o) = timed(15, || {
            periodic_orbit(&model, &drive, None, &opts).map_err(err)
        })?;
        rows.push(Row {
            method: "shooting".into(),
            setting: format!("rtol {rtol:.0e}, {} samples", opts.samples),
            error: rel(o.amplitude),
            seconds: secs,
            evaluations: o.stats.force_evaluations,
        });
    }
    for h in [1, 2, 4, 8, 16] {
        let opts = HarmonicOptions {
            harmonics: Harmonics::new(h).map_err(err)?,
            ..HarmonicOptions::default()
        };
        let (secs, o) = timed(25, || {
            harmonic_balance(&model, &drive, None, &opts).map_err(err)
        })?;
        rows.push(Row {
            method: "harmonic balance".into(),
            setting: format!("H = {h}"),
            error: rel(o.amplitude),
            seconds: secs,
            evaluations: o.force_evaluations,
        });
    }
    // The small-signal linear model at the equilibrium under the mean-square voltage.
    let linear = || -> R<f64> {
        let zeta = model.damping().at_frequency(f);
        let r = small_signal_response(&model.oscillator(), zeta, &drive).map_err(err)?;
        Ok(r.amplitude)
    };
    let (secs, amp) = timed(25, linear)?;
    rows.push(Row {
        method: "small-signal linear".into(),
        setting: "at the mean-square voltage".into(),
        error: rel(amp),
        seconds: secs,
        evaluations: 0,
    });
    let note = format!(
        "Reference: shooting with rtol 1e-13, Newton to 1e-14 L0 and 8192 samples, amplitude {:.12e} m; harmonic balance with 16 harmonics agrees with it to {:.1e}.",
        reference,
        rel(hb16)
    );
    Ok((rows, note))
}

/// Failure maps of 10², 10⁴ and 10⁶ designs, on one thread and on every core.
fn scaling() -> R<Vec<(usize, f64, f64)>> {
    let m = Material::oppo_band_8003();
    let opts = FailureOptions::default();
    let mut out = Vec::new();
    for side in [10usize, 100, 1000] {
        #[allow(clippy::cast_precision_loss)]
        let axis = |lo: f64, hi: f64| {
            (0..side)
                .map(|i| lo + (hi - lo) * i as f64 / (side - 1) as f64)
                .collect::<Vec<f64>>()
        };
        let grid = frame_support_grid(&Geometry::paper(), &axis(0.02, 0.05), &axis(0.02, 0.04));
        let run = || -> R<()> {
            for (_, r) in map_designs(&grid, &m, |a| failure(a, &opts)).iter() {
                r.as_ref().map_err(err)?;
            }
            Ok(())
        };
        let pool = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(err)
        };
        let repeats = if side >= 1000 { 1 } else { 5 };
        let (serial, ()) = pool(1)?.install(|| timed(repeats, run))?;
        let (parallel, ()) = pool(rayon::current_num_threads())?.install(|| timed(repeats, run))?;
        out.push((side * side, serial, parallel));
    }
    Ok(out)
}

/// The cost of one force evaluation (restoring force and stiffness), in s.
fn force_cost() -> f64 {
    let a = Actuator::paper();
    let n = 2_000_000;
    let t = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let d = 0.013 + 1e-9 * f64::from(i % 1000);
        if let Ok(s) = a.split(d) {
            acc += s.restoring_force(1e3) + s.stiffness(1e3);
        }
    }
    let secs = t.elapsed().as_secs_f64();
    std::hint::black_box(acc);
    secs / f64::from(n)
}

fn table(rows: &[Row], cost: f64) -> String {
    let mut s = String::from(
        "| method | setting | error | median time | force evaluations | evaluations × cost |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        #[allow(clippy::cast_precision_loss)]
        let floor = r.evaluations as f64 * cost;
        s.push_str(&format!(
            "| {} | {} | {:.2e} | {} | {} | {} |\n",
            r.method,
            r.setting,
            r.error,
            human(r.seconds),
            r.evaluations,
            human(floor)
        ));
    }
    s
}

pub(crate) fn human(secs: f64) -> String {
    if secs >= 1.0 {
        format!("{secs:.2} s")
    } else if secs >= 1e-3 {
        format!("{:.2} ms", secs * 1e3)
    } else {
        format!("{:.1} µs", secs * 1e6)
    }
}

fn diagram(title: &str, rows: &[Row], floor_error: f64) -> R<String> {
    let mut methods: Vec<String> = rows.iter().map(|r| r.method.clone()).collect();
    methods.dedup();
    let series: Vec<Series> = methods
        .iter()
        .map(|m| {
            let pts = rows
                .iter()
                .filter(|r| &r.method == m)
                .map(|r| (r.seconds.log10(), r.error.max(floor_error).log10()))
                .collect();
            // A single point (the linear model) is drawn as a marker, the rest as lines.
            if rows.iter().filter(|r| &r.method == m).count() == 1 {
                Series::marks(m.clone(), pts, Mark::Square)
            } else {
                Series::line(m.clone(), pts)
            }
        })
        .collect();
    chart(title, "log10 median time (s)", "log10 error", &series).map_err(|e| e.to_string())
}

/// Runs every measurement and writes docs/performance.md's generated section and diagrams.
pub fn work_precision(root: &std::path::Path) -> R<()> {
    eprintln!("force evaluation cost ...");
    let cost = force_cost();
    eprintln!("T1: Fig. 6 transient ...");
    let (t1, n1) = task_t1()?;
    eprintln!("T2: steady-state amplitude at resonance ...");
    let (t2, n2) = task_t2()?;
    eprintln!("scaling of failure maps ...");
    let sc = scaling()?;
    let figs = root.join("docs").join("figures");
    crate::write(
        &figs.join("work_precision_t1.svg"),
        diagram("T1 - Fig. 6 transient, 2 s at 1 kHz", &t1, 1e-16)?.as_bytes(),
    )?;
    crate::write(
        &figs.join("work_precision_t2.svg"),
        diagram("T2 - amplitude at resonance", &t2, 1e-16)?.as_bytes(),
    )?;
    let machine = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let mut s = format!(
        "<!-- work-precision:begin (generated by `cargo run --release -p xtask -- work-precision`; do not edit) -->\n\
         Measured on {machine}, {} threads, release build. Times are medians over repeated runs.\n\
         One force evaluation (restoring force and stiffness, `Actuator::split`) costs {:.0} ns.\n\n\
         ### T1: the Fig. 6 transient (Φac = 2 kV, f = 24.1 Hz, ζ = 0.181 N s/m, 2 s at 1 kHz)\n\n{n1}\n\
         Error: the largest deviation of the 2001 samples of D from the reference, in m.\n\n{}\n\
         ![T1](figures/work_precision_t1.svg)\n\n\
         ### T2: one steady-state amplitude at resonance (23.59 Hz, ζ of Eq. 12, Φac = 2 kV)\n\n{n2}\n\
         Error: relative to the reference amplitude.\n\n{}\n\
         ![T2](figures/work_precision_t2.svg)\n\n\
         ### Scaling of failure maps (one design's failure walk per cell)\n\n\
         | designs | time, 1 thread | per design | time, {} threads | speed-up |\n|---|---|---|---|---|\n",
        rayon::current_num_threads(),
        cost * 1e9,
        table(&t1, cost),
        table(&t2, cost),
        rayon::current_num_threads()
    );
    for (n, serial, parallel) in &sc {
        #[allow(clippy::cast_precision_loss)]
        let per = serial / *n as f64;
        s.push_str(&format!(
            "| {n} | {} | {} | {} | {:.2} |\n",
            human(*serial),
            human(per),
            human(*parallel),
            serial / parallel
        ));
    }
    s.push_str("<!-- work-precision:end -->\n");
    crate::replace_section(
        root,
        ("<!-- work-precision:begin", "<!-- work-precision:end -->\n"),
        &s,
        "Work-precision measurements",
    )
}
