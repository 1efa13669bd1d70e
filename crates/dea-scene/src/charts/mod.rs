//! A study's results as SVG charts, in the units a designer reads (mm, kV, Hz): the charts of
//! docs/figures.md, for any design.

use crate::engine::{Outcome, StudyResult, TransientRun};
use crate::plot::{DrawError, Mark, Series, chart};

mod design;
mod series;
mod viscous;

use crate::study::Quantity;
pub use series::{axis_of, failure_modes};
use series::{lines, ok_points, response_series};

pub(crate) const MM: f64 = 1e3;
pub(crate) const KV: f64 = 1e-3;

/// One chart: the stem of its file, its title, and the SVG text.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// The file stem.
    pub name: String,
    /// The title.
    pub title: String,
    /// The SVG document.
    pub svg: String,
}

/// A chart of a study that could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("chart {chart}: {source}")]
pub struct ChartError {
    /// The chart's name (the study's, with its suffix).
    pub chart: String,
    /// Why plotters could not draw it.
    pub source: DrawError,
}

/// The charts of a study's result. A chart that cannot be drawn is an error naming it.
pub fn charts(result: &StudyResult) -> Result<Vec<Chart>, ChartError> {
    let name = &result.name;
    let mut out = Vec::new();
    let mut add = |suffix: &str, title: String, x: &str, y: &str, series: Vec<Series>| {
        let chart_name = format!("{name}{suffix}");
        let svg = chart(&title, x, y, &series).map_err(|source| ChartError {
            chart: chart_name.clone(),
            source,
        })?;
        out.push(Chart {
            name: chart_name,
            title,
            svg,
        });
        Ok::<(), ChartError>(())
    };
    match &result.outcome {
        Outcome::Fit { measured, fit, .. } => {
            let d = design::fit(name, measured, fit);
            add("", d.title, d.x, d.y, d.series)?;
        }
        Outcome::ParetoFront {
            objective, points, ..
        } => {
            let d = design::front(name, objective.name(), points);
            add("", d.title, d.x, d.y, d.series)?;
        }
        Outcome::Viscous(v) => {
            for d in viscous::charts(name, v) {
                add(d.suffix, d.title, d.x, d.y, d.series)?;
            }
        }
        // An optimum is one design: its numbers are in the table and the summary.
        Outcome::Optimise { .. } => {}
        Outcome::StaticCurve {
            points, failure, ..
        } => {
            let pts = ok_points(points, |v, e| (v * KV, e.displacement * MM));
            let mut s = vec![Series::line("static equilibrium", pts)];
            if let Ok(f) = failure {
                s.push(Series::marks(
                    format!("first failure: {}", f.mode.name()),
                    vec![(f.voltage * KV, f.displacement * MM)],
                    Mark::Triangle,
                ));
            }
            add(
                "",
                format!("{name}: static displacement"),
                "voltage (kV)",
                "displacement D - D0 (mm)",
                s,
            )?;
        }
        Outcome::DesignMap { voltage, map } => {
            let s = lines(map, |e| Some(e.displacement * MM));
            let (x, _) = axis_of(&map.x_key);
            add(
                "",
                format!("{name}: displacement at {:.3} kV", voltage * KV),
                &x,
                "displacement (mm)",
                s,
            )?;
        }
        Outcome::FailureMap(map) => {
            let (x, xu) = axis_of(&map.x_key);
            let (y, yu) = axis_of(&map.y_key);
            let s = failure_modes(&map.grid, xu, yu);
            add("", format!("{name}: first failure mode"), &x, &y, s)?;
            add(
                "_voltage",
                format!("{name}: critical voltage"),
                &x,
                "critical voltage (kV)",
                lines(map, |f| Some(f.voltage * KV)),
            )?;
            add(
                "_displacement",
                format!("{name}: largest displacement"),
                &x,
                "displacement at failure (mm)",
                lines(map, |f| Some(f.displacement * MM)),
            )?;
        }
        Outcome::ParameterStudy {
            key,
            report,
            points,
            ..
        } => {
            let (x, xu) = axis_of(key);
            let series = |f: &dyn Fn(&crate::engine::ParameterPoint) -> Option<f64>| {
                points
                    .iter()
                    .filter_map(|(v, p)| Some((v * xu, f(p.as_ref().ok()?)?)))
                    .collect::<Vec<_>>()
            };
            add(
                "_reference_position",
                format!("{name}: reference position D0"),
                &x,
                "D0 (mm)",
                vec![Series::line(
                    "D0",
                    series(&|p| Some(p.reference_position * MM)),
                )],
            )?;
            if report.contains(&Quantity::Displacement) {
                add(
                    "_displacement",
                    format!("{name}: static displacement"),
                    &x,
                    "displacement (mm)",
                    vec![Series::line(
                        "D - D0",
                        series(&|p| p.displacement.map(|d| d * MM)),
                    )],
                )?;
            }
            if report.contains(&Quantity::Failure) {
                add(
                    "_failure",
                    format!("{name}: critical voltage"),
                    &x,
                    "critical voltage (kV)",
                    vec![Series::line(
                        "first failure",
                        series(&|p| p.failure.map(|f| f.voltage * KV)),
                    )],
                )?;
            }
            if report.contains(&Quantity::NaturalFrequency) {
                add(
                    "_natural_frequency",
                    format!("{name}: natural frequency"),
                    &x,
                    "natural frequency (Hz)",
                    vec![Series::line(
                        "small signal",
                        series(&|p| p.natural_frequency),
                    )],
                )?;
            }
        }
        Outcome::Transient {
            reference_position: d0,
            run,
            ..
        } => {
            let (transient, cycle, section) = match run {
                TransientRun::Plain(t) => (t, None, None),
                TransientRun::Periodic { section, cycle } => {
                    (&section.transient, Some(cycle), Some(section))
                }
            };
            let time: Vec<(f64, f64)> = transient
                .time
                .iter()
                .zip(&transient.position)
                .map(|(t, d)| (*t, (d - d0) * MM))
                .collect();
            add(
                "",
                format!("{name}: displacement"),
                "time (s)",
                "displacement D - D0 (mm)",
                vec![Series::line("transient from rest", time)],
            )?;
            let phase = |t: &dea_dynamics::Trajectory| -> Vec<(f64, f64)> {
                t.position
                    .iter()
                    .zip(&t.velocity)
                    .map(|(d, v)| ((d - d0) * MM, v * MM))
                    .collect()
            };
            let mut s = vec![Series::line("transient", phase(transient))];
            if let Some(c) = cycle {
                s.push(Series::line("periodic orbit", phase(c)));
            }
            add(
                "_phase",
                format!("{name}: phase portrait"),
                "displacement (mm)",
                "velocity (mm/s)",
                s,
            )?;
            if let Some(p) = section {
                let pts = p
                    .section
                    .iter()
                    .map(|[d, v]| ((d - d0) * MM, v * MM))
                    .collect();
                let fixed = vec![((p.orbit.start[0] - d0) * MM, p.orbit.start[1] * MM)];
                add(
                    "_section",
                    format!("{name}: Poincaré section"),
                    "displacement (mm)",
                    "velocity (mm/s)",
                    vec![
                        Series::marks("section, once a period", pts, Mark::Dot),
                        Series::marks("fixed point (shooting)", fixed, Mark::Triangle),
                    ],
                )?;
            }
        }
        Outcome::FrequencyResponse(c) => {
            add(
                "",
                format!("{name}: steady amplitude"),
                "drive frequency (Hz)",
                "amplitude (mm)",
                response_series(c, ""),
            )?;
        }
        Outcome::ResonanceStudy { key, curves } => {
            let (x, xu) = axis_of(key);
            let mut s = Vec::new();
            let mut peaks = Vec::new();
            for (v, c) in curves {
                if let Ok(c) = c {
                    let label = format!("{} = {}", x, crate::tables::number(v * xu));
                    s.push(Series::line(
                        label,
                        ok_points(&c.points, |f, p| (f, p.amplitude * MM)),
                    ));
                    if let Some(r) = c.resonance {
                        peaks.push((v * xu, r.frequency, r.amplitude * MM));
                    }
                }
            }
            add(
                "",
                format!("{name}: steady amplitude"),
                "drive frequency (Hz)",
                "amplitude (mm)",
                s,
            )?;
            add(
                "_resonance",
                format!("{name}: resonance"),
                &x,
                "resonance frequency (Hz)",
                vec![Series::line(
                    "resonance",
                    peaks.iter().map(|p| (p.0, p.1)).collect(),
                )],
            )?;
            add(
                "_peak",
                format!("{name}: peak amplitude"),
                &x,
                "peak amplitude (mm)",
                vec![Series::line(
                    "peak",
                    peaks.iter().map(|p| (p.0, p.2)).collect(),
                )],
            )?;
        }
        Outcome::SweptSine {
            reference_position: d0,
            result,
            ..
        } => {
            let r = &result.response;
            add(
                "",
                format!("{name}: swept-sine response"),
                "time (s)",
                "displacement D - D0 (mm)",
                vec![Series::line(
                    "response",
                    r.time
                        .iter()
                        .zip(&r.position)
                        .map(|(t, d)| (*t, (d - d0) * MM))
                        .collect(),
                )],
            )?;
            add(
                "_spectrum",
                format!("{name}: amplitude spectrum"),
                "frequency (Hz)",
                "magnitude (mm)",
                vec![Series::line(
                    "spectrum",
                    result
                        .frequencies
                        .iter()
                        .zip(&result.magnitudes)
                        .map(|(f, m)| (*f, m * MM))
                        .collect(),
                )],
            )?;
        }
        Outcome::IdentifyDamping {
            data, damping, fit, ..
        } => {
            let pts = data
                .iter()
                .zip(damping)
                .filter_map(|(p, z)| z.as_ref().ok().map(|z| (p[0], *z)))
                .collect();
            let mut s = vec![Series::marks("identified", pts, Mark::Square)];
            if let (Ok(f), Some(first), Some(last)) = (fit, data.first(), data.last()) {
                let law = f.damping();
                let (a, b) = (first[0], last[0]);
                s.push(Series::line(
                    "fit",
                    (0..=100)
                        .map(|i| {
                            let x = a + (b - a) * f64::from(i) / 100.0;
                            (x, law.at_frequency(x))
                        })
                        .collect(),
                ));
            }
            add(
                "",
                format!("{name}: identified damping"),
                "drive frequency (Hz)",
                "ζ (N s/m)",
                s,
            )?;
        }
        Outcome::Bifurcation {
            reference_position: d0,
            frequency,
            slices,
            ..
        } => {
            let mut dots = Vec::new();
            let mut lle = Vec::new();
            for (a, s) in slices {
                if let Ok(s) = s {
                    dots.extend(s.section.iter().map(|[d, _]| (a * KV, (d - d0) * MM)));
                    lle.push((a * KV, s.lyapunov));
                }
            }
            add(
                "",
                format!("{name}: bifurcation diagram at {frequency} Hz"),
                "drive amplitude (kV)",
                "Poincaré points, D - D0 (mm)",
                vec![Series::marks("once a forcing period", dots, Mark::Dot)],
            )?;
            add(
                "_lyapunov",
                format!("{name}: largest Lyapunov exponent"),
                "drive amplitude (kV)",
                "exponent (1/s)",
                vec![Series::line("largest Lyapunov exponent", lle)],
            )?;
        }
        Outcome::Envelope {
            bias,
            static_failure,
            points,
        } => {
            let limit = ok_points(points, |f, p| (f, p.amplitude_limit * KV));
            let (lo, hi) = (
                points.first().map_or(0.0, |p| p.0),
                points.last().map_or(1.0, |p| p.0),
            );
            let room = (static_failure - bias.abs()) * KV;
            add(
                "",
                format!(
                    "{name}: safe operating envelope at {:.3} kV bias",
                    bias * KV
                ),
                "drive frequency (Hz)",
                "largest safe amplitude (kV)",
                vec![
                    Series::line("dynamic limit", limit),
                    Series::line("static failure less the bias", vec![(lo, room), (hi, room)]),
                ],
            )?;
            add(
                "_stroke",
                format!("{name}: stroke at the limit"),
                "drive frequency (Hz)",
                "peak-to-peak stroke (mm)",
                vec![Series::line(
                    "stroke",
                    ok_points(points, |f, p| (f, p.stroke * MM)),
                )],
            )?;
        }
        Outcome::Branch { branch, .. } => {
            use dea_analysis::continuation::shooting::DriveParameter;
            let (unit, x_label) = match branch.parameter {
                DriveParameter::Frequency => (1.0, "drive frequency (Hz)"),
                DriveParameter::Amplitude => (KV, "drive amplitude (kV)"),
                DriveParameter::Bias => (KV, "bias (kV)"),
            };
            let at = |p: f64, a: f64| (p * unit, a * MM);
            let line = branch
                .points
                .iter()
                .map(|(p, _)| at(p.parameter, p.orbit.amplitude))
                .collect();
            let unstable: Vec<_> = branch
                .points
                .iter()
                .filter(|(p, _)| !p.orbit.stable)
                .map(|(p, _)| at(p.parameter, p.orbit.amplitude))
                .collect();
            let crossing: Vec<_> = branch
                .points
                .iter()
                .filter(|(_, f)| f.is_some())
                .map(|(p, _)| at(p.parameter, p.orbit.amplitude))
                .collect();
            let special: Vec<_> = branch
                .special
                .iter()
                .map(|s| at(s.parameter, s.amplitude))
                .collect();
            add(
                "",
                format!("{name}: branch traced by continuation"),
                x_label,
                "amplitude (mm)",
                // Marks only where there are any, so that the legend names what is drawn.
                std::iter::once(Series::line("periodic orbits", line))
                    .chain(
                        [
                            ("unstable", unstable, Mark::Dot),
                            ("cycle crosses a limit", crossing, Mark::Square),
                            ("folds, period doublings", special, Mark::Triangle),
                        ]
                        .into_iter()
                        .filter(|m| !m.1.is_empty())
                        .map(|(label, points, mark)| Series::marks(label, points, mark)),
                    )
                    .collect(),
            )?;
        }
        Outcome::NaturalFrequency { points } => {
            add(
                "",
                format!("{name}: natural frequency"),
                "bias (kV)",
                "natural frequency (Hz)",
                vec![Series::line(
                    "small signal",
                    ok_points(points, |b, n| (b * KV, n.frequency)),
                )],
            )?;
        }
    }
    Ok(out)
}
