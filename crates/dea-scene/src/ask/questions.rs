//! The point questions on a scene in memory, each giving what its subcommand prints (the JSON
//! document and the CSV table): the subcommands parse their arguments and call these, and the
//! Python package calls them too, so that both print the same fields and the same numbers.

use dea_analysis::accuracy::simulate_to_tolerance;
use dea_analysis::bifurcation::{BifurcationOptions, bifurcation_diagram};
use dea_analysis::failure::{ActuatorPath, FailureOptions, MembranePath, failure_report};
use dea_analysis::films::{FilmRuns, SteadyFilms};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::SineDrive;
use dea_analysis::linear::natural_frequency as natural_frequency_of;
use dea_analysis::response::{ResponseOptions, SteadyMethod};
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::spectrum::SweepParameters;
use dea_analysis::spectrum::{Sweep, SweepOptions, swept_sine};
use dea_analysis::statics::{EquilibriumOptions, equilibrium as equilibrium_of};
use dea_analysis::traced::response_through_folds;
use dea_dynamics::SineVoltages;
use dea_dynamics::membrane::MembraneOptions;
use dea_dynamics::{Drive, Model, Sampling, SimulationOptions};

use super::output::{Csv, EQUILIBRIUM_HEADER, EquilibriumOut, csv_table, equilibrium_row, to_json};
use super::{AskError, Output};
use crate::Scene;
use crate::scene::FilmShape;
use crate::study::membrane::MembraneMotion;
use crate::summary::{failure_fields, mode_voltages};

/// `dea equilibrium`: the static equilibrium at `voltage` (V).
pub fn equilibrium(scene: &Scene, voltage: f64) -> Result<Output, AskError> {
    let a = scene.actuator()?;
    let e: EquilibriumOut = equilibrium_of(&a, voltage, &EquilibriumOptions::default())?.into();
    Ok(Output::row(
        to_json(&e)?,
        EQUILIBRIUM_HEADER,
        equilibrium_row(&e),
    ))
}

/// `dea static`: the static curve at `voltages` (V).
pub fn static_curve(scene: &Scene, voltages: &[f64]) -> Result<Output, AskError> {
    let a = scene.actuator()?;
    let points = voltages
        .iter()
        .map(|&phi| {
            equilibrium_of(&a, phi, &EquilibriumOptions::default()).map(EquilibriumOut::from)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let csv = csv_table(EQUILIBRIUM_HEADER, points.iter().map(equilibrium_row));
    Ok(Output {
        json: serde_json::json!({ "points": to_json(&points)? }),
        csv: Some(csv.into()),
    })
}

/// `dea failure`: the first failure on the static path, each mode's own first voltage on it,
/// and on a membrane the place where it fails.
pub fn failure(scene: &Scene) -> Result<Output, AskError> {
    let options = FailureOptions::default();
    let report = match scene.shape() {
        FilmShape::Cone => failure_report(&ActuatorPath(&scene.actuator()?), &options)?,
        FilmShape::Membrane => {
            let a = scene.membrane_actuator()?;
            failure_report(
                &MembranePath::new(&a, MembraneOptions::default())?,
                &options,
            )?
        }
    };
    let f = report.first;
    let mut json = failure_fields(&f);
    json["position"] = f.position.into();
    json["voltages"] = mode_voltages(&report);
    // A viscoelastic film: the fields above are the relaxed (long-time) film's; a voltage
    // applied faster than the branches relax meets the instantaneous one.
    if scene.is_viscous() {
        let i = dea_analysis::viscous::instantaneous_failure(&scene.viscous_actuator()?, &options)?;
        json["instantaneous"] = serde_json::json!({
            "mode": i.mode.name(),
            "voltage": i.voltage,
            "displacement": i.displacement,
            "position": i.position,
        });
    }
    Ok(Output::row(
        json,
        "mode,voltage,displacement,position",
        vec![
            f.mode.name().into(),
            f.voltage.to_string(),
            f.displacement.to_string(),
            f.position.to_string(),
        ],
    ))
}

/// `dea natural-frequency`: the small-signal natural frequency at a DC bias (V).
pub fn natural_frequency(scene: &Scene, bias: f64) -> Result<Output, AskError> {
    let oscillator = scene.oscillator("the natural frequency needs the block mass")?;
    let n = natural_frequency_of(&oscillator, bias)?;
    Ok(Output::row(
        to_json(&n)?,
        "frequency,position,bias",
        vec![
            n.frequency.to_string(),
            n.position.to_string(),
            n.bias.to_string(),
        ],
    ))
}

/// `dea response`: the steady amplitude at each of `frequencies` (Hz) under Φdc + Φac sin(2πft)
/// (`voltages`) by `method` ([`super::steady_method`]). To a tolerance, each point has its
/// `error_estimate` and the method chosen (also as CSV columns).
///
/// The questions take their arguments in one order: the scene, the drive's voltages, its
/// frequency or frequencies, then the rest.
pub fn response(
    scene: &Scene,
    voltages: SineVoltages,
    frequencies: &[f64],
    method: SteadyMethod,
) -> Result<Output, AskError> {
    response_with_progress(scene, voltages, frequencies, method, &mut |_, _| {})
}

/// [`response`], telling `progress` (done, total) after each frequency of an elastic film.
pub fn response_with_progress(
    scene: &Scene,
    voltages: SineVoltages,
    frequencies: &[f64],
    method: SteadyMethod,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Output, AskError> {
    if scene.circuit()?.is_some() {
        return super::circuit::response_with_circuit(
            scene,
            voltages,
            frequencies,
            method,
            progress,
        );
    }
    if scene.is_viscous() {
        return super::viscous::response(scene, voltages, frequencies, method);
    }
    let asked = (voltages, frequencies, method);
    match scene.shape() {
        FilmShape::Cone => response_of(scene, &scene.model()?, asked, progress),
        FilmShape::Membrane => {
            let peak = voltages.bias.abs() + voltages.amplitude.abs();
            let (model, used) = MembraneMotion::of(scene)?.steady_model(peak)?;
            let mut out = response_of(scene, &model, asked, progress)?;
            used.add_to(&mut out.json);
            Ok(out)
        }
    }
}

/// [`response_with_progress`] on an elastic model of either shape.
fn response_of<F: SteadyFilms>(
    s: &Scene,
    model: &Model<F>,
    (voltages, f, method): (SineVoltages, &[f64], SteadyMethod),
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Output, AskError> {
    let to_tolerance = matches!(method, SteadyMethod::Tolerance(_));
    let SineVoltages { bias, amplitude } = voltages;
    let options = ResponseOptions {
        method,
        shooting: ShootingOptions {
            solver: s.solver()?,
            ..ShootingOptions::default()
        },
        ..ResponseOptions::default()
    };
    let drive = SineDrive::new(SineVoltages { bias, amplitude })?;
    // A curve whose every point fails is still a curve: each point says why.
    let (points, failures, resonance, stats) =
        match response_through_folds(model, &drive, f, &options, progress) {
            Ok(r) => (r.points, r.failures, Some(r.resonance), r.stats),
            Err(dea_analysis::AnalysisError::NoSteadyState { failures }) => (
                Vec::new(),
                failures,
                None,
                dea_dynamics::RunStats::default(),
            ),
            Err(e) => return Err(e.into()),
        };
    // Every grid frequency in order: its steady state, or why it has none.
    let mut rows: Vec<(f64, serde_json::Value, Vec<String>)> = Vec::new();
    for p in &points {
        let mut cells = vec![
            p.frequency.to_string(),
            p.amplitude.to_string(),
            p.mean.to_string(),
            p.stable.to_string(),
        ];
        if to_tolerance {
            cells.extend(match p.accuracy {
                Some(a) => [a.error_estimate.to_string(), a.chosen.label()],
                None => [String::new(), String::new()],
            });
        }
        cells.push(String::new());
        rows.push((p.frequency, to_json(p)?, cells));
    }
    let empty = if to_tolerance { 5 } else { 3 };
    for p in &failures {
        let json = serde_json::json!({ "frequency": p.frequency, "failure": to_json(&p.failure)? });
        let mut cells = vec![p.frequency.to_string()];
        cells.extend(std::iter::repeat_n(String::new(), empty));
        cells.push(p.failure.kind.name().to_string());
        rows.push((p.frequency, json, cells));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let header = if to_tolerance {
        "frequency,amplitude,mean,stable,error_estimate,method,failure"
    } else {
        "frequency,amplitude,mean,stable,failure"
    };
    let csv = csv_table(header, rows.iter().map(|r| r.2.clone()));
    let json = serde_json::json!({
        "points": rows.into_iter().map(|r| r.1).collect::<Vec<_>>(),
        "resonance": resonance.map(|r| serde_json::json!({
            "frequency": r.frequency, "amplitude": r.amplitude, "bracketed": r.bracketed })),
        "stats": to_json(&stats)?,
    });
    Ok(Output {
        json,
        csv: Some(csv.into()),
    })
}

/// `dea envelope`: the safe operating envelope at `frequencies` (Hz) under a bias (V).
pub fn envelope(scene: &Scene, bias: f64, frequencies: &[f64]) -> Result<Output, AskError> {
    let f = frequencies;
    let e = crate::study::envelope::scene_envelope(scene, bias, f)?;
    let mut points = Vec::new();
    let mut rows = Vec::new();
    for (freq, p) in f.iter().zip(&e) {
        match p {
            Ok(p) => {
                points.push(serde_json::json!({
                    "frequency": p.frequency, "amplitude_limit": p.amplitude_limit,
                    "limit": p.limit.name(), "stroke": p.stroke,
                    "margins": to_json(&p.margins)?,
                }));
                rows.push(vec![
                    p.frequency.to_string(),
                    p.amplitude_limit.to_string(),
                    p.limit.name().to_string(),
                    p.stroke.to_string(),
                ]);
            }
            Err(err) => {
                points.push(serde_json::json!({ "frequency": freq, "error": err.to_string() }));
                rows.push(vec![
                    freq.to_string(),
                    String::new(),
                    "no-orbit".into(),
                    String::new(),
                ]);
            }
        }
    }
    Ok(Output {
        json: {
            let mut v = serde_json::json!({ "bias": bias, "points": points });
            if let Some(c) = scene.circuit()? {
                v["through_circuit"] =
                    serde_json::json!({ "series_resistance": c.series_resistance });
            }
            v
        },
        csv: Some(csv_table("frequency,amplitude_limit,limit,stroke", rows.into_iter()).into()),
    })
}

/// `dea bifurcation`: the stroboscopic bifurcation diagram over `amplitudes` (V) at `frequency`.
pub fn bifurcation(
    scene: &Scene,
    bias: f64,
    frequency: f64,
    amplitudes: &[f64],
    points: usize,
    settle_periods: usize,
) -> Result<Output, AskError> {
    let model = scene.model()?;
    let a = amplitudes;
    let options = BifurcationOptions {
        points,
        settle_periods,
        ..BifurcationOptions::default()
    };
    let d0 = model.actuator().reference_position();
    let d = bifurcation_diagram(&model, bias, frequency, a, &options)?;
    let mut json = Vec::new();
    let mut rows = Vec::new();
    for (amp, s) in a.iter().zip(&d) {
        match s {
            Ok(s) => {
                let section: Vec<[f64; 2]> = s.section.iter().map(|[x, v]| [x - d0, *v]).collect();
                for [x, v] in &section {
                    rows.push(vec![
                        amp.to_string(),
                        x.to_string(),
                        v.to_string(),
                        s.lyapunov.to_string(),
                        s.period.map_or_else(String::new, |p| p.to_string()),
                    ]);
                }
                json.push(serde_json::json!({
                    "amplitude": amp, "period": s.period, "lyapunov": s.lyapunov,
                    "section": section,
                }));
            }
            Err(e) => json.push(serde_json::json!({ "amplitude": amp, "error": e.to_string() })),
        }
    }
    Ok(Output {
        json: serde_json::json!({ "frequency": frequency, "bias": bias, "points": json }),
        csv: Some(
            csv_table(
                "amplitude,displacement,velocity,lyapunov,period",
                rows.into_iter(),
            )
            .into(),
        ),
    })
}

/// `dea sweep`: a swept-sine record from rest at D0 under the drive of `sweep` (its bias and
/// amplitude, V; a frequency that starts at `start_frequency`, Hz, and changes at `rate`,
/// Hz/s), for `duration` (s) at
/// `sample_rate` (Hz), with the scene's solver settings: the response's peak and the
/// spectrum's; CSV: the record.
pub fn sweep(
    scene: &Scene,
    sweep: SweepParameters,
    duration: f64,
    sample_rate: f64,
) -> Result<Output, AskError> {
    let model = scene.model()?;
    let sweep = Sweep::new(sweep)?;
    let options = SweepOptions {
        duration,
        sample_rate,
        simulation: SimulationOptions {
            solver: scene.solver()?,
            ..SimulationOptions::default()
        },
    };
    let r = swept_sine(&model, &sweep, &options)?;
    let d0 = model.actuator().reference_position();
    let json = serde_json::json!({
        "peak": { "time": r.peak_time, "drive_frequency": r.peak_drive_frequency },
        "spectral_peak": r.spectral_peak,
        "samples": r.response.time.len(),
        "stats": to_json(&r.response.stats)?,
    });
    let response = r.response;
    let csv = Csv::deferred(move || {
        csv_table(
            "time,displacement,drive_frequency",
            response
                .time
                .iter()
                .zip(&response.position)
                .map(|(&t, &d)| {
                    vec![
                        t.to_string(),
                        (d - d0).to_string(),
                        sweep.frequency_at(t).to_string(),
                    ]
                }),
        )
    });
    Ok(Output {
        json,
        csv: Some(csv),
    })
}

/// `dea simulate`: a transient from rest at D0, sampled at `sample_rate` (Hz) for `duration` (s),
/// with the scene's solver settings or to a `tolerance` in D (m; without one, the scene's
/// `solver.tolerance` times L0) with its `accuracy`.
///
/// On a membrane scene the force comes from the films' surrogate, built to
/// `solver.surrogate_tolerance` on the drive's voltages; the answer names it (`"shape"`,
/// `"force"`).
pub fn simulate(
    scene: &Scene,
    sine: Sine,
    duration: f64,
    sample_rate: f64,
    tolerance: Option<f64>,
) -> Result<Output, AskError> {
    let asked = (sine, duration, sample_rate, tolerance);
    if scene.circuit()?.is_some() {
        return super::circuit::simulate_with_circuit(scene, asked);
    }
    match scene.shape() {
        FilmShape::Cone => run_of(scene, &scene.model()?, asked),
        FilmShape::Membrane => {
            let peak = sine.bias.abs() + sine.amplitude.abs();
            let (model, used) = MembraneMotion::of(scene)?.model(peak)?;
            let mut out = run_of(scene, &model, asked)?;
            used.add_to(&mut out.json);
            Ok(out)
        }
    }
}

/// [`simulate`] on the scene's model of either shape.
fn run_of<F: FilmRuns>(
    s: &Scene,
    model: &Model<F>,
    (sine, duration, sample_rate, tolerance): (Sine, f64, f64, Option<f64>),
) -> Result<Output, AskError> {
    let Sine {
        bias,
        amplitude,
        frequency,
    } = sine;
    let drive = Drive::Sine {
        bias,
        amplitude,
        frequency,
    };
    let options = SimulationOptions {
        solver: s.solver()?,
        ..SimulationOptions::default()
    };
    let sampling = Sampling::Rate {
        rate: sample_rate,
        duration,
    };
    // Without --tolerance, the scene's solver.tolerance, a fraction of L0.
    let l0 = model.films().support_length();
    let tolerance = match tolerance {
        Some(t) => Some(t),
        None => s.tolerance()?.map(|t| t * l0),
    };
    let (run, accuracy) = match tolerance {
        None => (F::simulate(model, &drive, &sampling, &options)?, None),
        Some(t) => {
            let (run, acc) = simulate_to_tolerance(model, &drive, &sampling, t, &options)?;
            (run, Some(acc))
        }
    };
    if let Some(ev) = run.event {
        return Err(AskError::RunStopped(ev));
    }
    let d0 = model.films().reference_position();
    let disp: Vec<f64> = run.position.iter().map(|d| d - d0).collect();
    let mut json = serde_json::json!({
        "time": &run.time,
        "displacement": &disp,
        "velocity": &run.velocity,
        "stats": to_json(&run.stats)?,
    });
    let (time, velocity) = (run.time, run.velocity);
    let csv = Csv::deferred(move || {
        csv_table(
            "time,displacement,velocity",
            time.iter()
                .zip(&disp)
                .zip(&velocity)
                .map(|((t, d), v)| vec![t.to_string(), d.to_string(), v.to_string()]),
        )
    });
    if let Some(a) = accuracy {
        json["accuracy"] = serde_json::json!({
            "tolerance": a.tolerance,
            "method": a.solver.method.name(),
            "rtol": a.solver.rtol,
            "atol": a.solver.atol,
            "error_estimate": a.error_estimate,
            "runs": a.runs,
        });
    }
    Ok(Output {
        json,
        csv: Some(csv),
    })
}
