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
mod error;
mod output;
mod questions;
mod study;

use std::io::Write;
use std::path::Path;

pub use args::{Cli, Command, MethodArg, ObjectiveArg, ParameterArg, parse_range, response_method};
/// The drive's values by name, as the questions take them.
pub use dea_analysis::forcing::{Sine, SineVoltages};
/// A sweep's values by name, as [`dea_scene::ask::questions::sweep`] takes them.
pub use dea_analysis::spectrum::SweepParameters;
pub use dea_scene::ask::{Csv, Output};
pub use dea_scene::{Scene, SceneError};
pub use error::CliError;
pub use output::write_atomically;

use args::{drive_arg, finite_arg};
use dea_scene::ask;

/// Reads and parses a scene file (`-`: standard input), reading at most
/// [`dea_scene::scene::MAX_SCENE_BYTES`] whatever the file is.
pub fn read_scene(path: &Path) -> Result<Scene, CliError> {
    Ok(Scene::read(path)?)
}

/// Runs a subcommand and returns its output: the arguments parsed and checked (an error names
/// the flag), then the question asked of the scene ([`dea_scene::ask`]).
// Longer than 100 lines because it is the dispatch of every subcommand, one short arm each
// (flags read into typed arguments, then one question of `dea_scene::ask`); an arm moved into
// a function of its own would only add a name between the flag and its question.
pub fn run(command: &Command) -> Result<Output, CliError> {
    match command {
        Command::Run {
            scene,
            out,
            only,
            keep_going,
        } => study::run(scene, out, only.as_deref(), *keep_going),
        Command::Equilibrium { scene, voltage } => Ok(ask::questions::equilibrium(
            &read_scene(scene)?,
            finite_arg("voltage", *voltage)?,
        )?),
        Command::Static { scene, voltages } => {
            let v = parse_range("voltages", voltages)?;
            Ok(ask::questions::static_curve(&read_scene(scene)?, &v)?)
        }
        Command::Failure { scene } => Ok(ask::questions::failure(&read_scene(scene)?)?),
        Command::Characterise {
            scene,
            voltages,
            amplitude,
            frequency,
            bias,
            capacitance_noise,
        } => {
            let v = parse_range("voltages", voltages)?;
            let sine = match (amplitude, frequency) {
                (Some(a), Some(f)) => Some(dea_analysis::forcing::Sine {
                    bias: finite_arg("bias", bias.unwrap_or(0.0))?,
                    amplitude: finite_arg("amplitude", *a)?,
                    frequency: finite_arg("frequency", *f)?,
                }),
                _ => None,
            };
            Ok(ask::characterise::characterise(
                &read_scene(scene)?,
                &v,
                sine,
                *capacitance_noise,
            )?)
        }
        Command::Creep {
            scene,
            voltage,
            duration,
            sample_rate,
        } => Ok(ask::viscous::creep(
            &read_scene(scene)?,
            finite_arg("voltage", *voltage)?,
            *duration,
            *sample_rate,
        )?),
        Command::Modes { scene, bias } => Ok(ask::viscous::modes(
            &read_scene(scene)?,
            finite_arg("bias", *bias)?,
        )?),
        Command::NaturalFrequency { scene, bias } => Ok(ask::questions::natural_frequency(
            &read_scene(scene)?,
            finite_arg("bias", *bias)?,
        )?),
        Command::Response {
            scene,
            amplitude,
            frequencies,
            bias,
            method,
            harmonics,
            tolerance,
        } => {
            let s = read_scene(scene)?;
            let f = parse_range("frequencies", frequencies)?;
            let method = args::response_method(*method, *harmonics, *tolerance, s.tolerance()?)?;
            let amplitude = drive_arg(&s, "amplitude", *amplitude, None)?;
            let bias = drive_arg(&s, "bias", *bias, Some(0.0))?;
            questions::response(&s, SineVoltages { bias, amplitude }, &f, method)
        }
        Command::Fit {
            scene,
            data,
            parameters,
            amplitude,
            bias,
            frequency,
        } => Ok(ask::design::fit(
            &read_scene(scene)?,
            data,
            parameters,
            ask::design::FitDrive {
                amplitude: amplitude.map(|a| finite_arg("amplitude", a)).transpose()?,
                bias: finite_arg("bias", *bias)?,
                frequency: *frequency,
            },
        )?),
        Command::Optimise {
            scene,
            objective,
            vary,
            voltage,
            amplitude,
            bias,
            target,
            margin,
            starts,
        } => questions::optimise(
            &read_scene(scene)?,
            *objective,
            vary,
            ask::design::OptimiseDrive {
                voltage: *voltage,
                amplitude: *amplitude,
                bias: finite_arg("bias", *bias)?,
                target: *target,
            },
            *margin,
            *starts,
        ),
        Command::Sweep {
            scene,
            start,
            rate,
            duration,
            amplitude,
            sample_rate,
            bias,
        } => {
            let s = read_scene(scene)?;
            let sweep = SweepParameters {
                bias: drive_arg(&s, "bias", *bias, Some(0.0))?,
                amplitude: drive_arg(&s, "amplitude", *amplitude, None)?,
                start_frequency: *start,
                rate: *rate,
            };
            Ok(ask::questions::sweep(&s, sweep, *duration, *sample_rate)?)
        }
        Command::Bifurcation {
            scene,
            frequency,
            amplitudes,
            bias,
            points,
            settle_periods,
        } => {
            let s = read_scene(scene)?;
            let a = parse_range("amplitudes", amplitudes)?;
            let frequency = drive_arg(&s, "frequency", *frequency, None)?;
            let bias = drive_arg(&s, "bias", *bias, Some(0.0))?;
            Ok(ask::questions::bifurcation(
                &s,
                bias,
                frequency,
                &a,
                *points,
                *settle_periods,
            )?)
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
        } => {
            let s = read_scene(scene)?;
            // The parameter that varies needs no fixed value.
            let varies = |p: ParameterArg| (*parameter == p).then_some(0.0);
            let frequency = match parameter {
                ParameterArg::Frequency => None,
                _ => Some(drive_arg(&s, "frequency", *frequency, None)?),
            };
            questions::branch(
                &s,
                questions::BranchFlags {
                    parameter: *parameter,
                    from: *from,
                    to: *to,
                    amplitude: drive_arg(
                        &s,
                        "amplitude",
                        *amplitude,
                        varies(ParameterArg::Amplitude),
                    )?,
                    bias: drive_arg(&s, "bias", *bias, Some(0.0))?,
                    frequency,
                    method: *method,
                    harmonics: *harmonics,
                },
            )
        }
        Command::Envelope {
            scene,
            frequencies,
            bias,
        } => {
            let s = read_scene(scene)?;
            let f = parse_range("frequencies", frequencies)?;
            Ok(ask::questions::envelope(
                &s,
                drive_arg(&s, "bias", *bias, Some(0.0))?,
                &f,
            )?)
        }
        Command::Simulate {
            scene,
            amplitude,
            frequency,
            bias,
            duration,
            sample_rate,
            tolerance,
        } => {
            if let Some(t) = tolerance
                && !(t.is_finite() && *t > 0.0)
            {
                return Err(CliError::invalid(
                    "tolerance",
                    t,
                    "must be a finite positive error in D, in m",
                ));
            }
            let s = read_scene(scene)?;
            let sine = Sine {
                amplitude: drive_arg(&s, "amplitude", *amplitude, None)?,
                frequency: drive_arg(&s, "frequency", *frequency, None)?,
                bias: drive_arg(&s, "bias", *bias, Some(0.0))?,
            };
            Ok(ask::questions::simulate(
                &s,
                sine,
                *duration,
                *sample_rate,
                *tolerance,
            )?)
        }
    }
}

/// Makes faer's dense factorisations run on the calling thread
/// ([`dea_scene::ask::sequential_dense_algebra`]).
pub fn sequential_dense_algebra() {
    dea_scene::ask::sequential_dense_algebra();
}

/// Runs the command line and returns the exit status; output goes to stdout or `--output`,
/// errors to stderr as one line.
pub fn main_with(cli: &Cli) -> u8 {
    let result = run(&cli.command).and_then(|out| {
        let text = if cli.csv {
            out.csv.map(Csv::text).ok_or(CliError::NoCsv)?
        } else {
            let mut s = serde_json::to_string_pretty(&out.json)?;
            s.push('\n');
            s
        };
        match &cli.output {
            Some(path) => {
                write_atomically(path, text.as_bytes()).map_err(|source| CliError::Write {
                    path: path.clone(),
                    source,
                })
            }
            None => {
                let mut stdout = std::io::stdout().lock();
                stdout
                    .write_all(text.as_bytes())
                    .and_then(|()| stdout.flush())
                    .map_err(CliError::Stdout)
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
