//! The tables of a viscoelastic film's studies: creep, modes, dynamic stiffness, and a
//! frequency response by shooting.

use super::{Table, cells, number, status};
use crate::engine::ViscousOutcome;

/// The tables of a viscoelastic study named `name`.
pub(super) fn tables(name: &str, outcome: &ViscousOutcome) -> Vec<Table> {
    match outcome {
        ViscousOutcome::Creep {
            reference_position: d0,
            creep,
            ..
        } => {
            let mut t = Table::new(name, &["time", "displacement"]);
            let r = &creep.run.trajectory;
            for (time, d) in r.time.iter().zip(&r.position) {
                t.rows.push(vec![number(*time), number(d - d0)]);
            }
            vec![t]
        }
        ViscousOutcome::Modes(points) => {
            let mut t = Table::new(
                name,
                &[
                    "bias",
                    "position",
                    "frequency",
                    "damped_frequency",
                    "damping_ratio",
                    "slowest_relaxation",
                    "status",
                ],
            );
            for (b, m) in points {
                let mut row = vec![number(*b)];
                row.extend(cells(m, 5, |m| {
                    vec![
                        number(m.position),
                        number(m.frequency),
                        m.damped_frequency.map(number).unwrap_or_default(),
                        m.damping_ratio.map(number).unwrap_or_default(),
                        m.real_modes.last().map(|r| number(*r)).unwrap_or_default(),
                    ]
                }));
                // An overdamped vibration has an answer without a damped frequency or ratio.
                row.push(match m {
                    Ok(m) if m.overdamped => "overdamped".into(),
                    _ => status(m),
                });
                t.rows.push(row);
            }
            vec![t]
        }
        ViscousOutcome::Stiffness { points, .. } => {
            let mut t = Table::new(
                name,
                &["frequency", "storage", "loss", "equivalent_damping"],
            );
            for p in points {
                t.rows.push(vec![
                    number(p.frequency),
                    number(p.storage),
                    number(p.loss),
                    number(p.equivalent_damping),
                ]);
            }
            vec![t]
        }
        ViscousOutcome::Response { points, .. } => {
            let accurate = points
                .iter()
                .any(|(_, o)| o.as_ref().is_ok_and(|o| o.accuracy.is_some()));
            let mut header = vec![
                "frequency",
                "amplitude",
                "mean",
                "stable",
                "largest_multiplier",
            ];
            if accurate {
                header.extend(["error_estimate", "method"]);
            }
            header.push("status");
            let mut t = Table::new(name, &header);
            for (f, o) in points {
                let mut row = vec![number(*f)];
                row.extend(cells(o, 4, |o| {
                    vec![
                        number(o.amplitude),
                        number(o.mean),
                        o.stable.to_string(),
                        o.multipliers
                            .first()
                            .map(|m| number(*m))
                            .unwrap_or_default(),
                    ]
                }));
                if accurate {
                    row.extend(cells(o, 2, |o| match o.accuracy {
                        Some(a) => vec![number(a.error_estimate), a.chosen.label()],
                        None => vec![String::new(); 2],
                    }));
                }
                row.push(status(o));
                t.rows.push(row);
            }
            vec![t]
        }
    }
}
