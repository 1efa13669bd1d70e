//! The subcommands whose flags need more than a number before the front door
//! ([`dea_scene::ask`]) takes them: `dea response` (its progress line on a terminal), `dea
//! optimise` (its `KEY=LO:HI` boxes and objective) and `dea branch` (its parameter and
//! method).

use std::io::IsTerminal;

use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::SineVoltages;
use dea_analysis::response::SteadyMethod;
use dea_scene::ask::{self, Output};
use dea_scene::optimise::{ObjectiveName, Vary};

use crate::args::{MethodArg, ObjectiveArg, ParameterArg};
use crate::{CliError, Scene};

/// `dea response`, with a progress line on stderr where it is a terminal.
pub(crate) fn response(
    scene: &Scene,
    voltages: SineVoltages,
    frequencies: &[f64],
    method: SteadyMethod,
) -> Result<Output, CliError> {
    let tty = std::io::stderr().is_terminal();
    let mut progress = |done: usize, total: usize| {
        if tty {
            eprint!("\rdea response: {done}/{total} frequencies");
            if done == total {
                eprintln!();
            }
        }
    };
    Ok(ask::questions::response_with_progress(
        scene,
        voltages,
        frequencies,
        method,
        &mut progress,
    )?)
}

/// A box `KEY=LO:HI` of `--vary`.
fn parse_box(text: &str) -> Result<Vary, CliError> {
    let bad = || CliError::invalid("vary", text, "must be KEY=LO:HI");
    let (key, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    Ok(Vary {
        key: key.trim().to_string(),
        low: lo.trim().parse().map_err(|_| bad())?,
        high: hi.trim().parse().map_err(|_| bad())?,
    })
}

/// `dea optimise`: the boxes of `vary` parsed, the objective named.
pub(crate) fn optimise(
    scene: &Scene,
    objective: ObjectiveArg,
    vary: &[String],
    drive: ask::design::OptimiseDrive,
    margin: f64,
    starts: usize,
) -> Result<Output, CliError> {
    let objective = match objective {
        ObjectiveArg::StaticStroke => ObjectiveName::StaticStroke,
        ObjectiveArg::StrokeBeforeFailure => ObjectiveName::StrokeBeforeFailure,
        ObjectiveArg::ResonantAmplitude => ObjectiveName::ResonantAmplitude,
        ObjectiveArg::NaturalFrequency => ObjectiveName::NaturalFrequency,
        ObjectiveArg::CriticalVoltage => ObjectiveName::CriticalVoltage,
    };
    let boxes = vary
        .iter()
        .map(|v| parse_box(v))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ask::design::optimise(
        scene, objective, &boxes, drive, margin, starts,
    )?)
}

/// The flags of `dea branch`.
pub(crate) struct BranchFlags {
    /// `--parameter`.
    pub(crate) parameter: ParameterArg,
    /// `--from`.
    pub(crate) from: f64,
    /// `--to`.
    pub(crate) to: f64,
    /// `--amplitude` (or the scene's).
    pub(crate) amplitude: f64,
    /// `--bias` (or the scene's).
    pub(crate) bias: f64,
    /// `--frequency` (or the scene's), for a branch in Φac or Φdc.
    pub(crate) frequency: Option<f64>,
    /// `--method`.
    pub(crate) method: MethodArg,
    /// `--harmonics`.
    pub(crate) harmonics: usize,
}

/// `dea branch`: the parameter and method of the flags, then the front door's branch.
pub(crate) fn branch(scene: &Scene, f: BranchFlags) -> Result<Output, CliError> {
    let method = ask::steady_method(Some(f.method.choice()), Some(f.harmonics), None, None)?;
    let parameter = match f.parameter {
        ParameterArg::Frequency => DriveParameter::Frequency,
        ParameterArg::Amplitude => DriveParameter::Amplitude,
        ParameterArg::Bias => DriveParameter::Bias,
    };
    Ok(ask::branch::branch(
        scene,
        &ask::branch::BranchArgs {
            parameter,
            from: f.from,
            to: f.to,
            amplitude: f.amplitude,
            bias: f.bias,
            frequency: f.frequency,
            method,
        },
    )?)
}
