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
pub mod branch;
pub mod design;
mod error;
mod output;
pub mod questions;
pub mod study;
pub mod viscous;

use std::io::Write;
use std::path::Path;

pub use args::{Cli, Command, MethodArg, ObjectiveArg, ParameterArg, parse_range, response_method};
/// The drive's values by name, as the questions take them.
pub use dea_analysis::forcing::{Sine, SineVoltages};
/// A sweep's values by name, as [`questions::sweep`] takes them.
pub use dea_analysis::spectrum::SweepParameters;
pub use dea_scene::{Scene, SceneError};
pub use error::CliError;
pub use output::{Csv, Output, write_atomically};

use args::{drive_arg, finite_arg};

/// Reads and parses a scene file (`-`: standard input), reading at most
/// [`dea_scene::scene::MAX_SCENE_BYTES`] whatever the file is.
pub fn read_scene(path: &Path) -> Result<Scene, CliError> {
    Ok(Scene::read(path)?)
}

/// Runs a subcommand and returns its output: the arguments parsed and checked (an error names
/// the flag), then the question asked of the scene ([`questions`]).
pub fn run(command: &Command) -> Result<Output, CliError> {
    match command {
        Command::Run {
            scene,
            out,
            only,
            keep_going,
        } => study::run(scene, out, only.as_deref(), *keep_going),
        Command::Equilibrium { scene, voltage } => {
            questions::equilibrium(&read_scene(scene)?, finite_arg("voltage", *voltage)?)
        }
        Command::Static { scene, voltages } => {
            let v = parse_range("voltages", voltages)?;
            questions::static_curve(&read_scene(scene)?, &v)
        }
        Command::Failure { scene } => questions::failure(&read_scene(scene)?),
        Command::Creep {
            scene,
            voltage,
            duration,
            sample_rate,
        } => viscous::creep(
            &read_scene(scene)?,
            finite_arg("voltage", *voltage)?,
            *duration,
            *sample_rate,
        ),
        Command::Modes { scene, bias } => {
            viscous::modes(&read_scene(scene)?, finite_arg("bias", *bias)?)
        }
        Command::NaturalFrequency { scene, bias } => {
            questions::natural_frequency(&read_scene(scene)?, finite_arg("bias", *bias)?)
        }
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
        } => design::fit(
            &read_scene(scene)?,
            data,
            parameters,
            design::FitDrive {
                amplitude: amplitude.map(|a| finite_arg("amplitude", a)).transpose()?,
                bias: finite_arg("bias", *bias)?,
                frequency: *frequency,
            },
        ),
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
        } => design::optimise(
            &read_scene(scene)?,
            *objective,
            vary,
            design::OptimiseDrive {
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
            questions::sweep(&s, sweep, *duration, *sample_rate)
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
            questions::bifurcation(&s, bias, frequency, &a, *points, *settle_periods)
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
            branch::branch(
                &s,
                &branch::BranchArgs {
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
            questions::envelope(&s, drive_arg(&s, "bias", *bias, Some(0.0))?, &f)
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
            questions::simulate(&s, sine, *duration, *sample_rate, *tolerance)
        }
    }
}

/// Makes faer's dense factorisations and eigenvalue problems run on the calling thread, for
/// the whole process. Every dense matrix here is small (a harmonic-balance Jacobian of at most
/// a few hundred rows, a monodromy matrix of at most 26), where handing work to rayon's pool
/// costs more than it saves: measured on 49 frequencies of the VHB 4910 viscous response,
/// 0.23 s with faer's default (rayon, enabled through diffsol) against 0.13 s sequential
/// (docs/performance.md). The sweeps' own parallelism (rayon over points) is unaffected. The
/// `dea` binary and the Python module call it once at start.
pub fn sequential_dense_algebra() {
    faer::set_global_parallelism(faer::Par::Seq);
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
