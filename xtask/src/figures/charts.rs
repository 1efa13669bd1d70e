//! Charting: the SVG of each figure, drawn from its data.

use dea_analysis::failure::Failure;
use dea_analysis::maps::Grid;
use dea_analysis::response::FrequencyResponse;
use dea_scene::engine::Answer;

use super::compute::{
    DisplacementMaps, Envelopes, FailureMaps, Resonance, StaticCurve, Study8 as Study, Transient,
};
use super::{FigureError, KV, MM, cell, tables};
use dea_scene::plot::{Mark, Series, chart};

type R<T> = Result<T, FigureError>;

fn draw(title: &str, x: &str, y: &str, series: &[Series]) -> R<String> {
    chart(title, x, y, series).map_err(FigureError::Chart)
}

pub fn fig3b(d: &StaticCurve) -> R<String> {
    let pts = d.points.iter().map(|&(p, x)| (p * KV, x * MM)).collect();
    draw(
        "Fig. 3b - static displacement (model)",
        "voltage (kV)",
        "displacement D - D0 (mm)",
        &[Series::line("model, exact static inverse", pts)],
    )
}

/// One line per column of a map of displacements, over its rows; `row_unit` scales the rows.
pub fn displacement_lines(
    grid: &Grid<Answer<f64>>,
    row_unit: f64,
    label: impl Fn(f64) -> String,
) -> R<Vec<Series>> {
    (0..grid.columns().len())
        .map(|j| {
            let pts = grid
                .rows()
                .iter()
                .enumerate()
                .map(|(i, &x)| Ok((x * row_unit, cell(grid, i, j)? * MM)))
                .collect::<R<_>>()?;
            Ok(Series::line(label(grid.columns()[j]), pts))
        })
        .collect()
}

pub fn fig4a(d: &DisplacementMaps) -> R<String> {
    let series = displacement_lines(&d.frame_support, MM, |l| format!("L0 = {:.0} mm", l * MM))?;
    draw(
        "Fig. 4a - displacement at 3 kV",
        "frame radius B (mm)",
        "displacement (mm)",
        &series,
    )
}

pub fn fig4b(d: &DisplacementMaps) -> R<String> {
    let series = displacement_lines(&d.prestretch, 1.0, |p| format!("λp(p) = {p}"))?;
    draw(
        "Fig. 4b - displacement at 3 kV",
        "active pre-stretch λa(p)",
        "displacement (mm)",
        &series,
    )
}

/// The failure mode of each cell of a map (every cell must have its answer).
fn mode_series(grid: &Grid<Answer<Failure>>, unit: f64) -> R<Vec<Series>> {
    if let Some((_, Err(e))) = grid.iter().find(|c| c.1.is_err()) {
        return Err(FigureError::Point(e.clone()));
    }
    Ok(dea_scene::charts::failure_modes(grid, unit, unit))
}

pub fn fig5a(d: &FailureMaps) -> R<String> {
    draw(
        "Fig. 5a - failure mode over (B, L0)",
        "frame radius B (mm)",
        "support length L0 (mm)",
        &mode_series(&d.frame_support, MM)?,
    )
}

pub fn fig5b(d: &FailureMaps) -> R<String> {
    draw(
        "Fig. 5b - failure mode over the pre-stretches",
        "active pre-stretch λa(p)",
        "passive pre-stretch λp(p)",
        &mode_series(&d.prestretch, 1.0)?,
    )
}

/// One line of `value(failure)` per `step`-th column of a failure map, over its rows (the
/// cells that failed to compute are left out).
pub fn failure_lines(
    grid: &Grid<Answer<Failure>>,
    row_unit: f64,
    step: usize,
    label: impl Fn(f64) -> String,
    value: impl Fn(&Failure) -> f64,
) -> Vec<Series> {
    (0..grid.columns().len())
        .step_by(step)
        .map(|j| {
            let pts = grid
                .rows()
                .iter()
                .zip(grid.column(j))
                .filter_map(|(&x, f)| f.as_ref().ok().map(|f| (x * row_unit, value(f))))
                .collect();
            Series::line(label(grid.columns()[j]), pts)
        })
        .collect()
}

fn support_label(l: f64) -> String {
    format!("L0 = {:.0} mm", l * MM)
}

pub fn fig5c(d: &FailureMaps) -> R<String> {
    let volt = failure_lines(&d.frame_support, MM, 2, support_label, |f| f.voltage * KV);
    draw(
        "Fig. 5c - critical voltage",
        "frame radius B (mm)",
        "critical voltage (kV)",
        &volt,
    )
}

pub fn fig5c_displacement(d: &FailureMaps) -> R<String> {
    let disp = failure_lines(&d.frame_support, MM, 2, support_label, |f| {
        f.displacement * MM
    });
    draw(
        "Fig. 5c - largest displacement",
        "frame radius B (mm)",
        "largest displacement (mm)",
        &disp,
    )
}

pub fn fig5d(d: &FailureMaps) -> R<String> {
    let volt = failure_lines(
        &d.prestretch,
        1.0,
        2,
        |p| format!("λp(p) = {p}"),
        |f| f.voltage * KV,
    );
    draw(
        "Fig. 5d - critical voltage",
        "active pre-stretch λa(p)",
        "critical voltage (kV)",
        &volt,
    )
}

pub fn fig6a(d: &Transient) -> R<String> {
    let tr = &d.section.transient;
    let td = tr
        .time
        .iter()
        .zip(&tr.position)
        .map(|(&t, &x)| (t, (x - d.reference_position) * MM))
        .collect();
    draw(
        "Fig. 6a - displacement against time",
        "time (s)",
        "displacement D - D0 (mm)",
        &[Series::line("model", td)],
    )
}

/// (D − D0, Ḋ) in mm and mm/s.
fn phase(d0: f64, position: &[f64], velocity: &[f64]) -> Vec<(f64, f64)> {
    position
        .iter()
        .zip(velocity)
        .map(|(&x, &v)| ((x - d0) * MM, v * MM))
        .collect()
}

pub fn fig6b(d: &Transient) -> R<String> {
    let tr = &d.section.transient;
    draw(
        "Fig. 6b - phase portrait",
        "displacement D - D0 (mm)",
        "velocity (mm/s)",
        &[Series::line(
            "transient from rest at D0",
            phase(d.reference_position, &tr.position, &tr.velocity),
        )],
    )
}

pub fn fig6c(d: &Transient) -> R<String> {
    let d0 = d.reference_position;
    let section = d
        .section
        .section
        .iter()
        .map(|x| ((x[0] - d0) * MM, x[1] * MM))
        .collect();
    draw(
        "Fig. 6c - limit cycle and Poincaré section",
        "displacement D - D0 (mm)",
        "velocity (mm/s)",
        &[
            Series::line(
                "limit cycle (shooting)",
                phase(d0, &d.cycle.position, &d.cycle.velocity),
            ),
            Series::marks("Poincaré section, t = k/(2f)", section, Mark::Dot),
        ],
    )
}

pub fn fig7a(d: &Resonance) -> R<String> {
    draw(
        "Fig. 7a - damping law",
        "drive frequency f (Hz)",
        "ζ (N s/m)",
        &[
            Series::line("Eq. 12", tables::damping_curve(d)),
            Series::marks(
                "identified from model amplitudes",
                d.identified_at
                    .iter()
                    .copied()
                    .zip(d.identified.iter().copied())
                    .collect(),
                Mark::Square,
            ),
        ],
    )
}

/// A response curve in Hz and mm.
fn response_points(r: &FrequencyResponse) -> Vec<(f64, f64)> {
    r.points
        .iter()
        .map(|p| (p.frequency, p.amplitude * MM))
        .collect()
}

pub fn fig7b(d: &Resonance) -> R<String> {
    let (r12, rc) = (&d.eq12, &d.constant);
    draw(
        "Fig. 7b - frequency response",
        "drive frequency f (Hz)",
        "amplitude (mm)",
        &[
            Series::line("ζ(f) of Eq. 12", response_points(r12)),
            Series::line("ζ = 0.181 N s/m", response_points(rc)),
            Series::marks(
                "resonances, refined between grid points",
                vec![
                    (r12.resonance.frequency, r12.resonance.amplitude * MM),
                    (rc.resonance.frequency, rc.resonance.amplitude * MM),
                ],
                Mark::Triangle,
            ),
        ],
    )
}

pub fn fig7c(d: &Resonance) -> R<String> {
    let env = tables::sweep_envelope(d);
    draw(
        "Fig. 7c - swept-sine response (envelope over 50 ms)",
        "time (s)",
        "displacement D - D0 (mm)",
        &[
            Series::line("maximum", env.iter().map(|e| (e.0, e.1)).collect()),
            Series::line("minimum", env.iter().map(|e| (e.0, e.2)).collect()),
        ],
    )
}

pub fn fig7d(d: &Resonance) -> R<String> {
    draw(
        "Fig. 7d - FFT of the swept response",
        "frequency (Hz)",
        "|X(f)| (mm)",
        &[Series::line("model", tables::spectrum(d))],
    )
}

pub fn study(s: &Study) -> R<String> {
    let series: Vec<Series> = s
        .values
        .iter()
        .zip(&s.responses)
        .map(|(v, r)| Series::line(format!("{} = {v} {}", s.name, s.unit), response_points(r)))
        .collect();
    draw(
        &format!("Fig. {} - frequency response against {}", s.id, s.name),
        "drive frequency f (Hz)",
        "amplitude (mm)",
        &series,
    )
}

pub fn envelope(d: &Envelopes) -> R<String> {
    let line = |e: &[dea_analysis::envelope::EnvelopePoint]| {
        e.iter()
            .map(|p| (p.frequency, p.amplitude_limit * KV))
            .collect()
    };
    let (lo, hi) = (
        d.constant.first().map_or(0.0, |p| p.frequency),
        d.constant.last().map_or(1.0, |p| p.frequency),
    );
    draw(
        "Safe operating envelope (beyond the paper)",
        "drive frequency (Hz)",
        "largest safe Φac (kV)",
        &[
            Series::line("ζ = 0.181 N s/m", line(&d.constant)),
            Series::line("ζ(f), Eq. 12", line(&d.eq12)),
            Series::line(
                "static failure voltage",
                vec![(lo, d.static_failure * KV), (hi, d.static_failure * KV)],
            ),
        ],
    )
}
