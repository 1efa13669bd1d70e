//! # dea-cli
//!
//! The `dea` command's library: scene files ([`scene`]) and the subcommands ([`run`]), so that
//! the command, the figure reproduction and the tests share one implementation.
//!
//! Every subcommand prints JSON on stdout (or CSV with `--csv`), with SI units in every field.
//! Input errors (a bad scene, a bad argument) exit with status 2, computations that cannot give
//! an answer with status 1; each prints one line on stderr.

pub mod scene;

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};
use dea_analysis::AnalysisError;
use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::SineDrive;
use dea_analysis::linear::natural_frequency;
use dea_analysis::response::{ResponseOptions, SteadyMethod, frequency_response_observed};
use dea_analysis::shooting::ShootingOptions;
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::{Drive, DynamicsError, Sampling, SimulationOptions, simulate};
use serde::Serialize;
use thiserror::Error;

pub use scene::{Scene, SceneError};

/// Analyses of a push-pull dielectric elastomer actuator (Sun, Zhao & Zhang, Polymers 2023).
///
/// Every quantity is in SI units: m, V, Hz, s, N s/m. Output is JSON on stdout, or CSV with
/// --csv. Exit status: 0 success, 1 no answer (past failure, no periodic orbit), 2 bad input.
#[derive(Debug, Parser)]
#[command(name = "dea", version, about, long_about = None)]
pub struct Cli {
    /// The analysis.
    #[command(subcommand)]
    pub command: Command,
    /// Print tables as CSV (header row with units in the docs) instead of JSON.
    #[arg(long, global = true)]
    pub csv: bool,
    /// Write the output to FILE (whole, or not at all) instead of stdout.
    #[arg(long, global = true, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The static equilibrium at a voltage: position D (m), displacement D − D0 (m), radial
    /// stretches, stability. Needs only the `[actuator]` and `[material]` tables.
    Equilibrium {
        /// The scene file (TOML).
        scene: PathBuf,
        /// The voltage Φ, in V.
        #[arg(long, allow_negative_numbers = true)]
        voltage: f64,
    },
    /// The static curve at the voltages START:STOP:N (V, N points, both ends included).
    Static {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Voltages, as START:STOP:N in V.
        #[arg(long, allow_hyphen_values = true)]
        voltages: String,
    },
    /// The first failure on the static path: mode (loss-of-tension, electrical-breakdown,
    /// pull-in, none), critical voltage (V) and displacement (m).
    Failure {
        /// The scene file (TOML).
        scene: PathBuf,
    },
    /// The small-signal natural frequency (Hz) at the equilibrium under a DC bias (V). Needs
    /// actuator.mass.
    NaturalFrequency {
        /// The scene file (TOML).
        scene: PathBuf,
        /// The DC bias Φdc, in V.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        bias: f64,
    },
    /// The steady-state amplitude (half peak-to-peak of D, m) against drive frequency under
    /// Φdc + Φac sin(2πft), with the resonance refined between grid points. Needs
    /// actuator.mass and `[damping]`.
    Response {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Φac, in V.
        #[arg(long, allow_negative_numbers = true)]
        amplitude: f64,
        /// Drive frequencies, as START:STOP:N in Hz.
        #[arg(long, allow_hyphen_values = true)]
        frequencies: String,
        /// Φdc, in V.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        bias: f64,
        /// The steady-state method: harmonic-balance (fast; falls back to shooting where it
        /// does not converge) or shooting (exact to the ODE tolerance).
        #[arg(long, value_enum, default_value_t = MethodArg::HarmonicBalance)]
        method: MethodArg,
        /// Harmonics for harmonic balance.
        #[arg(long, default_value_t = 8)]
        harmonics: usize,
    },
    /// A transient from rest at D0 under Φdc + Φac sin(2πft), sampled at a rate (Hz) for a
    /// duration (s): time (s), displacement D − D0 (m), velocity (m/s). Needs actuator.mass
    /// and `[damping]`.
    Simulate {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Φac, in V.
        #[arg(long, allow_negative_numbers = true)]
        amplitude: f64,
        /// f, in Hz.
        #[arg(long, allow_negative_numbers = true)]
        frequency: f64,
        /// Φdc, in V.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        bias: f64,
        /// The duration, in s.
        #[arg(long, allow_negative_numbers = true)]
        duration: f64,
        /// Samples per second, in Hz.
        #[arg(long, allow_negative_numbers = true)]
        sample_rate: f64,
    },
}

/// The steady-state method of `dea response`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Harmonic balance.
    HarmonicBalance,
    /// Shooting.
    Shooting,
}

/// A failure of the command, with its exit status.
#[derive(Debug, Error)]
pub enum CliError {
    /// Bad input: exit status 2.
    #[error("{0}")]
    Input(String),
    /// No answer: exit status 1.
    #[error("{0}")]
    Compute(String),
}

impl CliError {
    /// The exit status.
    #[must_use]
    pub fn status(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Compute(_) => 1,
        }
    }
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<AnalysisError> for CliError {
    fn from(e: AnalysisError) -> Self {
        match e {
            AnalysisError::InvalidParameter(_)
            | AnalysisError::Dynamics(DynamicsError::DampingNeedsFrequency) => {
                CliError::Input(format!("invalid argument: {e}"))
            }
            other => CliError::Compute(other.to_string()),
        }
    }
}

impl From<DynamicsError> for CliError {
    fn from(e: DynamicsError) -> Self {
        AnalysisError::from(e).into()
    }
}

/// A range START:STOP:N: N ≥ 1 points from START to STOP, both included.
pub fn parse_range(name: &str, text: &str) -> Result<Vec<f64>, CliError> {
    let bad = |why: &str| {
        CliError::Input(format!(
            "invalid --{name} {text:?}: {why} (expected START:STOP:N)"
        ))
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [a, b, n] = parts.as_slice() else {
        return Err(bad("three fields separated by ':'"));
    };
    let a: f64 = a.trim().parse().map_err(|_| bad("START is not a number"))?;
    let b: f64 = b.trim().parse().map_err(|_| bad("STOP is not a number"))?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| bad("N is not a whole number"))?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(bad("START and STOP must be finite"));
    }
    if n == 0 || n > 1_000_000 {
        return Err(bad("N must be between 1 and 1000000"));
    }
    if n == 1 {
        return Ok(vec![a]);
    }
    #[allow(clippy::cast_precision_loss)]
    Ok((0..n)
        .map(|i| {
            if i + 1 == n {
                b
            } else {
                a + (b - a) * i as f64 / (n - 1) as f64
            }
        })
        .collect())
}

fn finite_arg(name: &str, v: f64) -> Result<f64, CliError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CliError::Input(format!(
            "invalid --{name} {v}: must be finite"
        )))
    }
}

/// Reads and parses a scene file.
pub fn read_scene(path: &Path) -> Result<Scene, CliError> {
    let bytes = std::fs::read(path)
        .map_err(|e| CliError::Input(format!("cannot read scene file {}: {e}", path.display())))?;
    Ok(Scene::from_bytes(&bytes)?)
}

/// What a subcommand produces: a JSON value and, for tables, CSV text.
pub struct Output {
    /// The JSON document.
    pub json: serde_json::Value,
    /// The CSV table, where the output is a table.
    pub csv: Option<String>,
}

fn to_json(v: &impl Serialize) -> Result<serde_json::Value, CliError> {
    serde_json::to_value(v).map_err(|e| CliError::Compute(format!("cannot encode the result: {e}")))
}

fn csv_table(header: &str, rows: impl Iterator<Item = Vec<String>>) -> String {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    s
}

#[derive(Serialize)]
struct EquilibriumOut {
    voltage: f64,
    position: f64,
    displacement: f64,
    active_radial_stretch: f64,
    passive_radial_stretch: f64,
    stiffness: f64,
    stable: bool,
}

impl From<dea_analysis::statics::Equilibrium> for EquilibriumOut {
    fn from(e: dea_analysis::statics::Equilibrium) -> Self {
        Self {
            voltage: e.voltage,
            position: e.position,
            displacement: e.displacement,
            active_radial_stretch: e.active_radial_stretch,
            passive_radial_stretch: e.passive_radial_stretch,
            stiffness: e.stiffness,
            stable: e.stable,
        }
    }
}

fn equilibrium_row(e: &EquilibriumOut) -> Vec<String> {
    vec![
        e.voltage.to_string(),
        e.position.to_string(),
        e.displacement.to_string(),
        e.active_radial_stretch.to_string(),
        e.passive_radial_stretch.to_string(),
        e.stiffness.to_string(),
        e.stable.to_string(),
    ]
}

const EQUILIBRIUM_HEADER: &str =
    "voltage,position,displacement,active_radial_stretch,passive_radial_stretch,stiffness,stable";

/// Runs a subcommand and returns its output.
pub fn run(command: &Command) -> Result<Output, CliError> {
    match command {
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
            let s = read_scene(scene)?;
            let mass = s.mass("the natural frequency needs the block mass")?;
            let n = natural_frequency(&s.actuator()?, mass, finite_arg("bias", *bias)?)?;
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
            let r = frequency_response_observed(&model, &drive, &f, &options, &mut progress)?;
            let csv = csv_table(
                "frequency,amplitude,mean,stable",
                r.points.iter().map(|p| {
                    vec![
                        p.frequency.to_string(),
                        p.amplitude.to_string(),
                        p.mean.to_string(),
                        p.stable.to_string(),
                    ]
                }),
            );
            let json = serde_json::json!({
                "points": to_json(&r.points)?,
                "resonance": { "frequency": r.resonance.frequency, "amplitude": r.resonance.amplitude, "bracketed": r.resonance.bracketed },
                "stats": to_json(&r.stats)?,
            });
            Ok(Output {
                json,
                csv: Some(csv),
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

/// Writes `contents` to `path` whole or not at all: into a temporary file beside it, then
/// renamed over it.
pub fn write_atomically(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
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
