//! # dea-cli
//!
//! The `dea` command's library: argument parsing ([`Cli`]) and output formatting for the
//! subcommands ([`run`]). Scene files, studies and what a run writes live in `dea-scene`,
//! which `cargo xtask reproduce-figures` shares.
//!
//! Every subcommand prints JSON on stdout (or CSV with `--csv`), with SI units in every field.
//! Input errors (a bad scene, a bad argument) exit with status 2, computations that cannot give
//! an answer with status 1; each prints one line on stderr.
//!
//! ## Features
//! None.

mod args;
mod branch;
mod error;
mod output;
mod study;

use std::io::{IsTerminal, Write};
use std::path::Path;

use dea_analysis::bifurcation::{BifurcationOptions, bifurcation_diagram};
use dea_analysis::envelope::{EnvelopeOptions, envelope};
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::SineDrive;
use dea_analysis::linear::natural_frequency;
use dea_analysis::response::{ResponseOptions, SteadyMethod, frequency_response_observed};
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::{Drive, Sampling, SimulationOptions, simulate};

pub use args::{Cli, Command, MethodArg, ParameterArg, parse_range};
pub use dea_scene::{Scene, SceneError};
pub use error::CliError;
pub use output::{Output, write_atomically};

use args::finite_arg;
use output::{EQUILIBRIUM_HEADER, EquilibriumOut, csv_table, equilibrium_row, to_json};

/// Reads and parses a scene file (`-`: standard input), reading at most
/// [`dea_scene::scene::MAX_SCENE_BYTES`] whatever the file is.
pub fn read_scene(path: &Path) -> Result<Scene, CliError> {
    Ok(Scene::read(path)?)
}

/// Runs a subcommand and returns its output.
pub fn run(command: &Command) -> Result<Output, CliError> {
    match command {
        Command::Run {
            scene,
            out,
            only,
            keep_going,
        } => study::run(scene, out, only.as_deref(), *keep_going),
        Command::Equilibrium { scene, voltage } => {
            let a = read_scene(scene)?.actuator()?;
            let e: EquilibriumOut = equilibrium(
                &a,
                finite_arg("voltage", *voltage)?,
                &EquilibriumOptions::default(),
            )?
            .into();
            let csv = csv_table(EQUILIBRIUM_HEADER, std::iter::once(equilibrium_row(&e)));
            Ok(Output {
                json: to_json(&e)?,
                csv: Some(csv),
            })
        }
        Command::Static { scene, voltages } => {
            let a = read_scene(scene)?.actuator()?;
            let v = parse_range("voltages", voltages)?;
            let points = v
                .iter()
                .map(|&phi| {
                    equilibrium(&a, phi, &EquilibriumOptions::default()).map(EquilibriumOut::from)
                })
                .collect::<Result<Vec<_>, _>>()?;
            let csv = csv_table(EQUILIBRIUM_HEADER, points.iter().map(equilibrium_row));
            Ok(Output {
                json: serde_json::json!({ "points": to_json(&points)? }),
                csv: Some(csv),
            })
        }
        Command::Failure { scene } => {
            let a = read_scene(scene)?.actuator()?;
            let f = failure(&a, &FailureOptions::default())?;
            let json = serde_json::json!({
                "mode": f.mode.name(),
                "voltage": f.voltage,
                "displacement": f.displacement,
                "position": f.position,
            });
            let csv = csv_table(
                "mode,voltage,displacement,position",
                std::iter::once(vec![
                    f.mode.name().into(),
                    f.voltage.to_string(),
                    f.displacement.to_string(),
                    f.position.to_string(),
                ]),
            );
            Ok(Output {
                json,
                csv: Some(csv),
            })
        }
        Command::NaturalFrequency { scene, bias } => {
            let oscillator =
                read_scene(scene)?.oscillator("the natural frequency needs the block mass")?;
            let n = natural_frequency(&oscillator, finite_arg("bias", *bias)?)?;
            let csv = csv_table(
                "frequency,position,bias",
                std::iter::once(vec![
                    n.frequency.to_string(),
                    n.position.to_string(),
                    n.bias.to_string(),
                ]),
            );
            Ok(Output {
                json: to_json(&n)?,
                csv: Some(csv),
            })
        }
        Command::Response {
            scene,
            amplitude,
            frequencies,
            bias,
            method,
            harmonics,
        } => {
            let s = read_scene(scene)?;
            let model = s.model()?;
            let f = parse_range("frequencies", frequencies)?;
            if *harmonics == 0 || *harmonics > 256 {
                return Err(CliError::Input(format!(
                    "invalid --harmonics {harmonics}: must be between 1 and 256"
                )));
            }
            let options = ResponseOptions {
                method: match method {
                    MethodArg::HarmonicBalance => SteadyMethod::HarmonicBalance(*harmonics),
                    MethodArg::Shooting => SteadyMethod::Shooting,
                },
                shooting: ShootingOptions {
                    solver: s.solver()?,
                    ..ShootingOptions::default()
                },
                ..ResponseOptions::default()
            };
            let tty = std::io::stderr().is_terminal();
            let mut progress = |done: usize, total: usize| {
                if tty {
                    eprint!("\rdea response: {done}/{total} frequencies");
                    if done == total {
                        eprintln!();
                    }
                }
            };
            let drive = SineDrive::new(
                finite_arg("bias", *bias)?,
                finite_arg("amplitude", *amplitude)?,
            )?;
            // A curve whose every point fails is still a curve: each point says why.
            let (points, failures, resonance, stats) =
                match frequency_response_observed(&model, &drive, &f, &options, &mut progress) {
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
                let cells = vec![
                    p.frequency.to_string(),
                    p.amplitude.to_string(),
                    p.mean.to_string(),
                    p.stable.to_string(),
                    String::new(),
                ];
                rows.push((p.frequency, to_json(p)?, cells));
            }
            for p in &failures {
                let json = serde_json::json!({ "frequency": p.frequency, "failure": to_json(&p.failure)? });
                let cells = vec![
                    p.frequency.to_string(),
                    String::new(),
                    String::new(),
                    String::new(),
                    p.failure.kind.name().to_string(),
                ];
                rows.push((p.frequency, json, cells));
            }
            rows.sort_by(|a, b| a.0.total_cmp(&b.0));
            let csv = csv_table(
                "frequency,amplitude,mean,stable,failure",
                rows.iter().map(|r| r.2.clone()),
            );
            let json = serde_json::json!({
                "points": rows.into_iter().map(|r| r.1).collect::<Vec<_>>(),
                "resonance": resonance.map(|r| serde_json::json!({
                    "frequency": r.frequency, "amplitude": r.amplitude, "bracketed": r.bracketed })),
                "stats": to_json(&stats)?,
            });
            Ok(Output {
                json,
                csv: Some(csv),
            })
        }
        Command::Bifurcation {
            scene,
            frequency,
            amplitudes,
            bias,
            points,
            settle_periods,
        } => {
            let model = read_scene(scene)?.model()?;
            let a = parse_range("amplitudes", amplitudes)?;
            let options = BifurcationOptions {
                points: *points,
                settle_periods: *settle_periods,
                ..BifurcationOptions::default()
            };
            let d0 = model.actuator().reference_position();
            let d =
                bifurcation_diagram(&model, finite_arg("bias", *bias)?, *frequency, &a, &options)?;
            let mut json = Vec::new();
            let mut rows = Vec::new();
            for (amp, s) in a.iter().zip(&d) {
                match s {
                    Ok(s) => {
                        let section: Vec<[f64; 2]> =
                            s.section.iter().map(|[x, v]| [x - d0, *v]).collect();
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
                    Err(e) => {
                        json.push(serde_json::json!({ "amplitude": amp, "error": e.to_string() }))
                    }
                }
            }
            Ok(Output {
                json: serde_json::json!({ "frequency": frequency, "bias": bias, "points": json }),
                csv: Some(csv_table(
                    "amplitude,displacement,velocity,lyapunov,period",
                    rows.into_iter(),
                )),
            })
        }
        Command::Branch {
            scene,
            parameter,
            from,
            to,
            amplitude,
            bias,
            frequency,
            method,
            harmonics,
        } => branch::branch(&branch::BranchArgs {
            scene,
            parameter: *parameter,
            from: *from,
            to: *to,
            amplitude: *amplitude,
            bias: *bias,
            frequency: *frequency,
            method: *method,
            harmonics: *harmonics,
        }),
        Command::Envelope {
            scene,
            frequencies,
            bias,
        } => {
            let model = read_scene(scene)?.model()?;
            let f = parse_range("frequencies", frequencies)?;
            let e = envelope(
                &model,
                finite_arg("bias", *bias)?,
                &f,
                &EnvelopeOptions::default(),
            )?;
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
                        points.push(
                            serde_json::json!({ "frequency": freq, "error": err.to_string() }),
                        );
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
                json: serde_json::json!({ "bias": bias, "points": points }),
                csv: Some(csv_table(
                    "frequency,amplitude_limit,limit,stroke",
                    rows.into_iter(),
                )),
            })
        }
        Command::Simulate {
            scene,
            amplitude,
            frequency,
            bias,
            duration,
            sample_rate,
        } => {
            let s = read_scene(scene)?;
            let model = s.model()?;
            let drive = Drive::sine(
                finite_arg("bias", *bias)?,
                finite_arg("amplitude", *amplitude)?,
                *frequency,
            );
            let options = SimulationOptions {
                solver: s.solver()?,
                ..SimulationOptions::default()
            };
            let run = simulate(
                &model,
                &drive,
                &Sampling::Rate {
                    rate: *sample_rate,
                    duration: *duration,
                },
                &options,
            )?;
            if let Some(ev) = run.event {
                return Err(CliError::Compute(format!(
                    "the run stopped at t = {} s: {:?} at D = {} m, Phi = {} V",
                    ev.time, ev.kind, ev.position, ev.voltage
                )));
            }
            let d0 = model.actuator().reference_position();
            let disp: Vec<f64> = run.position.iter().map(|d| d - d0).collect();
            let csv = csv_table(
                "time,displacement,velocity",
                run.time
                    .iter()
                    .zip(&disp)
                    .zip(&run.velocity)
                    .map(|((t, d), v)| vec![t.to_string(), d.to_string(), v.to_string()]),
            );
            let json = serde_json::json!({
                "time": run.time,
                "displacement": disp,
                "velocity": run.velocity,
                "stats": to_json(&run.stats)?,
            });
            Ok(Output {
                json,
                csv: Some(csv),
            })
        }
    }
}

/// Runs the command line and returns the exit status; output goes to stdout or `--output`,
/// errors to stderr as one line.
pub fn main_with(cli: &Cli) -> u8 {
    let result = run(&cli.command).and_then(|out| {
        let text = if cli.csv {
            out.csv
                .ok_or_else(|| CliError::Input("this subcommand has no CSV form".into()))?
        } else {
            let mut s = serde_json::to_string_pretty(&out.json)
                .map_err(|e| CliError::Compute(e.to_string()))?;
            s.push('\n');
            s
        };
        match &cli.output {
            Some(path) => write_atomically(path, text.as_bytes())
                .map_err(|e| CliError::Input(format!("cannot write {}: {e}", path.display()))),
            None => {
                let mut stdout = std::io::stdout().lock();
                stdout
                    .write_all(text.as_bytes())
                    .and_then(|()| stdout.flush())
                    .map_err(|e| CliError::Compute(format!("cannot write to stdout: {e}")))
            }
        }
    });
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("dea: {e}");
            e.status()
        }
    }
}

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
