//! A grid frequency response completed through its folds: where neighbouring grid points
//! jump (their amplitudes differ by a ratio above [`JUMP`] and by more than [`STEEPER`] times
//! the change over either neighbouring interval, or a real multiplier nears +1), the
//! branch through the grid's first frequency is traced over the grid's range by continuation,
//! every orbit it passes at a grid frequency is reported beside the grid's own (a frequency on
//! a folded stretch then carries two or three, the middle one unstable), and the resonance is
//! the traced branch's peak. The grid alone would step from one stable branch to the other at
//! a fold and refine a "peak" across the jump (a resonance 3.6 % low at ζ = 0.02 N s/m on the
//! paper's design, with the coexisting upper orbits hidden).

use dea_dynamics::Model;

use super::TraceOptions;
use super::tracer::BranchTracer;
use crate::continuation::shooting::{DriveFamily, DriveParameter};
use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::forcing::SineDrive;
use crate::reasons::SteadyFailure;
use crate::response::frequency_response_observed;
use crate::response::{FrequencyResponse, ResponseOptions, ResponsePoint, SteadyMethod};

/// Neighbouring grid amplitudes in a ratio above this may be a jump to trace.
pub const JUMP: f64 = 1.25;
/// ... if the change of ln(amplitude) over their interval is also above this many times the
/// change over each neighbouring interval: a smooth peak, however sharp, changes about as fast
/// on either side of an interval, a fold's jump does not (at ζ = 0.02 N s/m: 0.83 against
/// 0.20 and 0.05).
pub const STEEPER: f64 = 2.5;
/// A real multiplier above this (a fold's multiplier crosses +1) marks a jump too.
const NEAR_ONE: f64 = 0.9;

/// Whether neighbouring grid points `i` and `i + 1` of `grid` may lie on either side of a fold.
fn jump(grid: &[ResponsePoint], i: usize) -> bool {
    let change = |k: usize| (grid[k + 1].amplitude / grid[k].amplitude).ln().abs();
    let here = change(i);
    let before = if i > 0 { change(i - 1) } else { 0.0 };
    let after = if i + 2 < grid.len() {
        change(i + 1)
    } else {
        0.0
    };
    let near_one = |p: &ResponsePoint| p.multipliers.iter().any(|m| m.im == 0.0 && m.re > NEAR_ONE);
    let steep = here > JUMP.ln() && here > STEEPER * before.max(after);
    // A NaN (a zero amplitude) is no evidence of a jump.
    steep || near_one(&grid[i]) || near_one(&grid[i + 1])
}

/// The frequency response of `model` under `drive` over the grid `frequencies` (Hz, each > 0,
/// increasing), as [`frequency_response_observed`], completed through its folds (module
/// docs). Where no neighbouring points jump it is the grid response unchanged, and where the
/// branch cannot be traced (from the grid's first frequency) the grid response is kept. The
/// tracing uses the response's method: harmonic balance with its harmonics, or shooting (for
/// shooting and a tolerance). The statistics are the grid's.
pub fn response_through_folds<F: SteadyFilms>(
    model: &Model<F>,
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ResponseOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<FrequencyResponse, AnalysisError> {
    let mut response = frequency_response_observed(model, drive, frequencies, options, progress)?;
    let grid = &response.points;
    if !(0..grid.len().saturating_sub(1)).any(|i| jump(grid, i)) {
        return Ok(response);
    }
    let trace = TraceOptions {
        method: match options.method {
            SteadyMethod::HarmonicBalance(h) => SteadyMethod::HarmonicBalance(h),
            SteadyMethod::Shooting | SteadyMethod::Tolerance(_) => SteadyMethod::Shooting,
        },
        shooting: options.shooting,
        resonance_tolerance: options.resonance_tolerance,
        ..TraceOptions::default()
    };
    let (first, last) = (frequencies[0], frequencies[frequencies.len() - 1]);
    let family = DriveFamily {
        drive: *drive,
        frequency: first,
        parameter: DriveParameter::Frequency,
        scale: first,
    };
    let mut tracer = BranchTracer::new(model, family, &trace)?;
    // A branch that cannot be traced (no orbit to start from, a corrector that fails) leaves
    // the grid's answer as it is; an invalid argument is an error.
    let soft = |e: AnalysisError| SteadyFailure::from_error(&e).map(|_| ()).ok_or(e);
    let branch = match tracer.run(first, (first, last)) {
        Ok(b) => b,
        Err(e) => return soft(e).map(|()| response),
    };
    let mut added = Vec::new();
    for &f in frequencies {
        let orbits = match tracer.at_parameter(&branch, f) {
            Ok(o) => o,
            Err(e) => {
                soft(e)?;
                Vec::new()
            }
        };
        for orbit in orbits {
            let inside = SteadyFailure::crossing(&orbit.margins, orbit.amplitude).is_none();
            // The grid's own orbit at f, found again on the branch (both carry the grid's
            // frequency exactly).
            #[allow(clippy::float_cmp)]
            let known = response.points.iter().any(|p| {
                p.frequency == f && (p.amplitude - orbit.amplitude).abs() <= 1e-6 * orbit.amplitude
            });
            if inside && !known {
                added.push(orbit);
            }
        }
    }
    response.points.extend(added);
    response.points.sort_by(|p, q| {
        p.frequency
            .total_cmp(&q.frequency)
            .then(p.amplitude.total_cmp(&q.amplitude))
    });
    match tracer.resonance(&branch) {
        Ok(Some(peak)) => response.resonance = peak,
        Ok(None) => {}
        Err(e) => soft(e)?,
    }
    Ok(response)
}
