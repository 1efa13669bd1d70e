//! The charts of a viscoelastic film's studies.

use super::series::ok_points;
use super::{KV, MM};
use crate::engine::ViscousOutcome;
use crate::plot::{Mark, Series};

/// One chart: file suffix, title, axes and series.
pub(super) struct Drawn {
    pub suffix: &'static str,
    pub title: String,
    pub x: &'static str,
    pub y: &'static str,
    pub series: Vec<Series>,
}

/// The charts of a viscoelastic study named `name`.
pub(super) fn charts(name: &str, outcome: &ViscousOutcome) -> Vec<Drawn> {
    match outcome {
        ViscousOutcome::Creep {
            reference_position: d0,
            creep,
            ..
        } => {
            let r = &creep.run.trajectory;
            let (t0, t1) = (
                r.time.first().copied().unwrap_or(0.0),
                r.time.last().copied().unwrap_or(0.0),
            );
            let level = |d: f64| vec![(t0, (d - d0) * MM), (t1, (d - d0) * MM)];
            vec![Drawn {
                suffix: "",
                title: format!("{name}: creep under {:.3} kV", creep.voltage * KV),
                x: "time (s)",
                y: "displacement D - D0 (mm)",
                series: vec![
                    Series::line(
                        "D - D0",
                        r.time
                            .iter()
                            .zip(&r.position)
                            .map(|(t, d)| (*t, (d - d0) * MM))
                            .collect(),
                    ),
                    Series::line(
                        "instantaneous (branches frozen)",
                        level(creep.instantaneous),
                    ),
                    Series::line("relaxed (branches relaxed)", level(creep.relaxed)),
                ],
            }]
        }
        ViscousOutcome::Modes(points) => vec![
            Drawn {
                suffix: "",
                title: format!("{name}: natural frequency"),
                x: "bias (kV)",
                y: "natural frequency (Hz)",
                series: vec![Series::line(
                    "|λ| / 2π",
                    ok_points(points, |b, m| (b * KV, m.frequency)),
                )],
            },
            Drawn {
                suffix: "_damping",
                title: format!("{name}: damping ratio"),
                x: "bias (kV)",
                y: "damping ratio",
                series: vec![Series::line(
                    "−Re λ / |λ|",
                    // An overdamped vibration has no ratio below one to draw.
                    points
                        .iter()
                        .filter_map(|(b, m)| {
                            let ratio = m.as_ref().ok()?.damping_ratio?;
                            Some((b * KV, ratio))
                        })
                        .collect(),
                )],
            },
        ],
        ViscousOutcome::Stiffness { bias, points } => vec![Drawn {
            suffix: "",
            title: format!(
                "{name}: damping the branches add (bias {:.3} kV)",
                bias * KV
            ),
            x: "frequency of the motion (Hz)",
            y: "equivalent damping (N s/m)",
            series: vec![Series::line(
                "Im K* / ω",
                points
                    .iter()
                    .map(|p| (p.frequency, p.equivalent_damping))
                    .collect(),
            )],
        }],
        ViscousOutcome::Response { points, .. } => {
            let unstable: Vec<(f64, f64)> = points
                .iter()
                .filter_map(|(f, o)| {
                    o.as_ref()
                        .ok()
                        .filter(|o| !o.stable)
                        .map(|o| (*f, o.amplitude * MM))
                })
                .collect();
            let mut series = vec![Series::line(
                "steady amplitude (shooting)",
                ok_points(points, |f, o| (f, o.amplitude * MM)),
            )];
            if !unstable.is_empty() {
                series.push(Series::marks("unstable", unstable, Mark::Dot));
            }
            vec![Drawn {
                suffix: "",
                title: format!("{name}: frequency response (viscoelastic)"),
                x: "drive frequency (Hz)",
                y: "amplitude (mm)",
                series,
            }]
        }
    }
}
