//! The command line: subcommands and their flags (clap), and the parsing of range arguments.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::CliError;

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
    /// Every study of a scene (its `[[study]]` tables), written to a directory whole or not at
    /// all: a CSV per table, an SVG per chart, report.md and summary.json.
    Run {
        /// The scene file (TOML).
        scene: PathBuf,
        /// The output directory: new, empty, or a previous run (which is replaced whole).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Run only the study of this name.
        #[arg(long, value_name = "NAME")]
        only: Option<String>,
        /// Write the studies that finished, and a report naming those that failed, instead of
        /// writing nothing when one fails.
        #[arg(long)]
        keep_going: bool,
    },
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
    /// The standard characterisation: along the static curve at --voltages the capacitance
    /// (F), charge (C), blocked force at the rest position (N), force–stroke line, dC/dD
    /// (F/m) and the position a capacitance noise resolves (m); with --amplitude and
    /// --frequency (and --bias) the cycle on the settled orbit: electrical energy (J), average
    /// power (W), peak and rms current (A), power factor and the motion's total harmonic
    /// distortion. The cycle needs actuator.mass and `[damping]`.
    Characterise {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Voltages, as START:STOP:N in V.
        #[arg(long, allow_hyphen_values = true)]
        voltages: String,
        /// Φac of the cycle, in V.
        #[arg(long, allow_negative_numbers = true, requires = "frequency")]
        amplitude: Option<f64>,
        /// f of the cycle, in Hz.
        #[arg(long, requires = "amplitude")]
        frequency: Option<f64>,
        /// Φdc of the cycle, in V [default: 0].
        #[arg(long, allow_negative_numbers = true, requires = "amplitude")]
        bias: Option<f64>,
        /// The capacitance noise the position resolution is for, in F [default: 1e-12].
        #[arg(long)]
        capacitance_noise: Option<f64>,
    },
    /// A viscoelastic film's creep (`[[material.branch]]` or a viscoelastic preset): the step
    /// response to --voltage from rest at D0 with the branches relaxed there, with the
    /// instantaneous (branches frozen) and relaxed equilibria it runs between; --csv gives
    /// time, D − D0. Needs actuator.mass and `[damping]`.
    Creep {
        /// The scene file (TOML).
        scene: PathBuf,
        /// The step's voltage, in V.
        #[arg(long, allow_negative_numbers = true)]
        voltage: f64,
        /// The run's length, in s.
        #[arg(long)]
        duration: f64,
        /// Samples per second, in Hz.
        #[arg(long)]
        sample_rate: f64,
    },
    /// A viscoelastic film's small-signal modes at the relaxed equilibrium under a DC bias:
    /// the vibration's natural frequency, damped frequency and damping ratio, and the
    /// branches' relaxation rates (1/s). Needs actuator.mass and `[damping]`.
    Modes {
        /// The scene file (TOML).
        scene: PathBuf,
        /// The DC bias Φdc, in V.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        bias: f64,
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
        /// Φac, in V [default: the scene's drive.amplitude].
        #[arg(long, allow_negative_numbers = true)]
        amplitude: Option<f64>,
        /// Drive frequencies, as START:STOP:N in Hz.
        #[arg(long, allow_hyphen_values = true)]
        frequencies: String,
        /// Φdc, in V [default: the scene's drive.bias, else 0].
        #[arg(long, allow_negative_numbers = true)]
        bias: Option<f64>,
        /// The steady-state method: harmonic-balance (fast; falls back to shooting where it
        /// does not converge; the default) or shooting (exact to the ODE tolerance).
        #[arg(long, value_enum)]
        method: Option<MethodArg>,
        /// Harmonics for harmonic balance [default: 8].
        #[arg(long)]
        harmonics: Option<usize>,
        /// The relative error allowed in each point's amplitude and mean, instead of
        /// --method and --harmonics (and of the scene's solver.tolerance): the cheapest method
        /// that meets it is chosen point by point, and each point reports its
        /// `error_estimate` and the method chosen.
        #[arg(long, allow_negative_numbers = true)]
        tolerance: Option<f64>,
    },
    /// A branch of periodic orbits traced by continuation, through folds: in the drive
    /// frequency (Hz, the default), Φac or Φdc (V), from --from towards --to. Each point: the
    /// parameter, amplitude, mean, extremes (m), stability, whether the branch goes forward
    /// there, multipliers, margins and the limit its cycle crosses; the folds, period
    /// doublings and Neimark–Sacker points located on it; for a frequency branch the resonance
    /// (its peak); and how it ended. Needs actuator.mass and `[damping]`.
    Branch {
        /// The scene file (TOML).
        scene: PathBuf,
        /// What varies along the branch.
        #[arg(long, value_enum, default_value_t = ParameterArg::Frequency)]
        parameter: ParameterArg,
        /// Where the branch starts (Hz or V).
        #[arg(long, allow_negative_numbers = true)]
        from: f64,
        /// Where it heads (Hz or V).
        #[arg(long, allow_negative_numbers = true)]
        to: f64,
        /// Φac, in V, where it does not vary [default: the scene's drive.amplitude].
        #[arg(long, allow_negative_numbers = true)]
        amplitude: Option<f64>,
        /// Φdc, in V, where it does not vary [default: the scene's drive.bias, else 0].
        #[arg(long, allow_negative_numbers = true)]
        bias: Option<f64>,
        /// f, in Hz, where it does not vary (needed for --parameter amplitude or bias)
        /// [default: the scene's drive.frequency].
        #[arg(long, allow_negative_numbers = true)]
        frequency: Option<f64>,
        /// The orbits' method: harmonic-balance (Hill's multipliers) or shooting (the
        /// monodromy matrix; always, in Φdc).
        #[arg(long, value_enum, default_value_t = MethodArg::HarmonicBalance)]
        method: MethodArg,
        /// Harmonics for harmonic balance.
        #[arg(long, default_value_t = 8)]
        harmonics: usize,
    },
    /// The safe operating envelope: for each drive frequency, the largest Φac (V) whose
    /// periodic orbit, continued in Φac from a small drive, exists, is stable and stays inside
    /// the frames and below the film's loss of tension and breakdown over its whole cycle; the
    /// limit that ends it and the peak-to-peak stroke there (m). Needs actuator.mass and
    /// `[damping]`.
    Envelope {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Drive frequencies, as START:STOP:N in Hz.
        #[arg(long, allow_hyphen_values = true)]
        frequencies: String,
        /// Φdc, in V [default: the scene's drive.bias, else 0].
        #[arg(long, allow_negative_numbers = true)]
        bias: Option<f64>,
    },
    /// A stroboscopic bifurcation diagram: for each Φac (V) in turn, the response settled from
    /// the previous one's state, its Poincaré points once a forcing period (D − D0 in m, Ḋ in
    /// m/s), their period (1, 2, … or none) and the largest Lyapunov exponent (1/s). Needs
    /// actuator.mass and `[damping]`.
    Bifurcation {
        /// The scene file (TOML).
        scene: PathBuf,
        /// f, in Hz [default: the scene's drive.frequency].
        #[arg(long, allow_negative_numbers = true)]
        frequency: Option<f64>,
        /// Φac values, as START:STOP:N in V.
        #[arg(long, allow_hyphen_values = true)]
        amplitudes: String,
        /// Φdc, in V [default: the scene's drive.bias, else 0].
        #[arg(long, allow_negative_numbers = true)]
        bias: Option<f64>,
        /// Poincaré points recorded at each amplitude.
        #[arg(long, default_value_t = 100)]
        points: usize,
        /// Forcing periods integrated before recording, at least, at each amplitude (then until
        /// the stroboscopic point is still, or 15 damping times).
        #[arg(long, default_value_t = 40)]
        settle_periods: usize,
    },
    /// Numeric scene keys fitted to measurements (Levenberg–Marquardt): each key's value and
    /// standard error, the residual RMS, the condition number and the correlations; with
    /// --csv the data beside the fitted curve. The data file's header says what was measured:
    /// voltage,displacement (V, m: a static curve, D − D0), frequency,amplitude (Hz, m: steady
    /// amplitudes under --amplitude and --bias) or time,displacement (s, m: a run from rest
    /// under --bias + --amplitude sin(2π --frequency t)). Parameters the data cannot tell
    /// apart are exit 1, naming them.
    Fit {
        /// The scene file (TOML): the model and the fit's start.
        scene: PathBuf,
        /// The measurements (CSV with a header).
        #[arg(long)]
        data: PathBuf,
        /// The keys to fit, comma-separated (e.g. material.shear_modulus,damping.coefficient).
        #[arg(long, value_delimiter = ',')]
        parameters: Vec<String>,
        /// Φac, in V (amplitude and transient data).
        #[arg(long, allow_negative_numbers = true)]
        amplitude: Option<f64>,
        /// Φdc, in V.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        bias: f64,
        /// The drive frequency, in Hz (transient data under a sine).
        #[arg(long, allow_negative_numbers = true)]
        frequency: Option<f64>,
    },
    /// The best design in a box of scene keys for an objective, under a margin to failure
    /// (COBYLA from several space-filling starts, in parallel): the keys' values, the
    /// objective, the critical voltage, whether the margin is active, the evaluations.
    /// Objectives: static-stroke (D − D0 at --voltage), stroke-before-failure,
    /// resonant-amplitude (at --amplitude and --bias), natural-frequency (--target Hz),
    /// critical-voltage (the largest first failure voltage). The
    /// margin: the first static failure voltage at least --margin times --voltage (or
    /// --bias + --amplitude for the dynamic objectives).
    Optimise {
        /// The scene file (TOML): the design the box is around.
        scene: PathBuf,
        /// What to optimise.
        #[arg(long, value_enum)]
        objective: ObjectiveArg,
        /// A key and its box, KEY=LO:HI (repeat for more keys).
        #[arg(long = "vary", required = true)]
        vary: Vec<String>,
        /// The operating voltage of static-stroke, in V.
        #[arg(long, allow_negative_numbers = true)]
        voltage: Option<f64>,
        /// Φac of resonant-amplitude, in V.
        #[arg(long, allow_negative_numbers = true)]
        amplitude: Option<f64>,
        /// Φdc, in V.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        bias: f64,
        /// The natural frequency wanted by natural-frequency, in Hz.
        #[arg(long, allow_negative_numbers = true)]
        target: Option<f64>,
        /// The safety factor K on the operating voltage (at least 1).
        #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
        margin: f64,
        /// COBYLA runs from a Halton set of starts.
        #[arg(long, default_value_t = 8)]
        starts: usize,
    },
    /// A swept-sine test (Fig. 7c): from rest at D0 under Φdc + Φac sin(2π(f0 t + ½ k t²)),
    /// sampled at a rate (Hz) for a duration (s): the response's peak (its time and the drive
    /// frequency then) and the spectrum's peak (Hz); with --csv the record (time, D − D0,
    /// drive frequency). Needs actuator.mass and `[damping]`.
    Sweep {
        /// The scene file (TOML).
        scene: PathBuf,
        /// f0, the drive frequency at t = 0, in Hz.
        #[arg(long, allow_negative_numbers = true)]
        start: f64,
        /// k, the sweep rate, in Hz/s (negative: down).
        #[arg(long, allow_negative_numbers = true)]
        rate: f64,
        /// The record's length, in s.
        #[arg(long, allow_negative_numbers = true)]
        duration: f64,
        /// Φac, in V [default: the scene's drive.amplitude].
        #[arg(long, allow_negative_numbers = true)]
        amplitude: Option<f64>,
        /// Samples per second, in Hz.
        #[arg(long, allow_negative_numbers = true)]
        sample_rate: f64,
        /// Φdc, in V [default: the scene's drive.bias, else 0].
        #[arg(long, allow_negative_numbers = true)]
        bias: Option<f64>,
    },
    /// A transient from rest at D0 under Φdc + Φac sin(2πft), sampled at a rate (Hz) for a
    /// duration (s): time (s), displacement D − D0 (m), velocity (m/s). Needs actuator.mass
    /// and `[damping]`.
    Simulate {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Φac, in V [default: the scene's drive.amplitude].
        #[arg(long, allow_negative_numbers = true)]
        amplitude: Option<f64>,
        /// f, in Hz [default: the scene's drive.frequency].
        #[arg(long, allow_negative_numbers = true)]
        frequency: Option<f64>,
        /// Φdc, in V [default: the scene's drive.bias, else 0].
        #[arg(long, allow_negative_numbers = true)]
        bias: Option<f64>,
        /// The duration, in s.
        #[arg(long, allow_negative_numbers = true)]
        duration: f64,
        /// Samples per second, in Hz.
        #[arg(long, allow_negative_numbers = true)]
        sample_rate: f64,
        /// The error allowed in D, in m, instead of the scene's solver tolerances: the run is
        /// checked against one 20 times tighter, and the output's `accuracy` gives the settings
        /// used and the error estimate.
        #[arg(long, allow_negative_numbers = true)]
        tolerance: Option<f64>,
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

impl MethodArg {
    /// The front door's choice of method.
    #[must_use]
    pub fn choice(self) -> dea_scene::ask::SteadyChoice {
        match self {
            Self::HarmonicBalance => dea_scene::ask::SteadyChoice::HarmonicBalance,
            Self::Shooting => dea_scene::ask::SteadyChoice::Shooting,
        }
    }
}

/// The steady-state method of `dea response`: `--tolerance` (refused beside `--method` or
/// `--harmonics`), else the method and harmonics given, else the scene's `solver.tolerance`,
/// else harmonic balance with 8 harmonics ([`dea_scene::ask::steady_method`]).
pub fn response_method(
    method: Option<MethodArg>,
    harmonics: Option<usize>,
    tolerance: Option<f64>,
    scene_tolerance: Option<f64>,
) -> Result<dea_analysis::response::SteadyMethod, CliError> {
    Ok(dea_scene::ask::steady_method(
        method.map(MethodArg::choice),
        harmonics,
        tolerance,
        scene_tolerance,
    )?)
}

/// The objective of `dea optimise`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ObjectiveArg {
    /// D − D0 at --voltage.
    StaticStroke,
    /// The largest static D − D0 before the first failure.
    StrokeBeforeFailure,
    /// The steady amplitude at resonance.
    ResonantAmplitude,
    /// The natural frequency nearest --target.
    NaturalFrequency,
    /// The largest first static failure voltage.
    CriticalVoltage,
}

/// The continued parameter of `dea branch`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ParameterArg {
    /// The drive frequency f.
    Frequency,
    /// Φac.
    Amplitude,
    /// Φdc.
    Bias,
}

/// A range START:STOP:N: N ≥ 1 points from START to STOP, both included (the scene's range
/// rule, [`dea_scene::values::parse_range`]).
pub fn parse_range(name: &str, text: &str) -> Result<Vec<f64>, CliError> {
    dea_scene::values::parse_range(&format!("--{name}"), text).map_err(CliError::InvalidRange)
}

/// Φac, Φdc or f of a drive command (`name`: amplitude, bias or frequency, the flag's name and
/// the `[drive]` key's alike): the flag where it is given, else the scene's `drive.NAME`, else
/// `fallback` (Φdc's 0 V); with none of them an input error (exit 2) naming both.
pub(crate) fn drive_arg(
    scene: &dea_scene::Scene,
    name: &'static str,
    flag: Option<f64>,
    fallback: Option<f64>,
) -> Result<f64, CliError> {
    let table = scene.drive.unwrap_or_default();
    let from_scene = match name {
        "amplitude" => table.amplitude,
        "bias" => table.bias,
        "frequency" => table.frequency,
        _ => None,
    };
    match flag.or(from_scene).or(fallback) {
        Some(v) => finite_arg(name, v),
        None => Err(CliError::MissingFlag {
            flag: name.to_string(),
            why: format!("give it, or drive.{name} in the scene"),
        }),
    }
}

pub(crate) fn finite_arg(name: &'static str, v: f64) -> Result<f64, CliError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CliError::invalid(name, v, "must be finite"))
    }
}
