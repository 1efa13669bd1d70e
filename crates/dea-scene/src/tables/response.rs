//! The rows of the frequency-response and resonance-study tables, with the accuracy's columns
//! where the points were found to a tolerance.

use super::{Table, cells, number, status};
use crate::engine::ResponseCurve;

/// Whether any point of the curves was found to a tolerance (the table then has the columns).
pub(super) fn to_tolerance<'c>(mut curves: impl Iterator<Item = &'c ResponseCurve>) -> bool {
    let accurate = |c: &ResponseCurve| {
        c.points
            .iter()
            .any(|(_, p)| p.as_ref().is_ok_and(|p| p.accuracy.is_some()))
    };
    curves.any(accurate)
}

/// The columns of a response table: the swept key's, if any, then the point's, with the
/// accuracy's where the points were found to a tolerance.
pub(super) fn response_header(key: Option<&str>, accurate: bool) -> Vec<&str> {
    let mut h: Vec<&str> = key.into_iter().collect();
    h.extend(["frequency", "amplitude", "mean", "stable"]);
    if accurate {
        h.extend(["error_estimate", "method"]);
    }
    h.push("status");
    h
}

pub(super) fn response_rows(t: &mut Table, value: Option<f64>, c: &ResponseCurve, accurate: bool) {
    for (f, p) in &c.points {
        let mut row: Vec<String> = value.map(number).into_iter().collect();
        row.push(number(*f));
        row.extend(cells(p, 3, |p| {
            vec![number(p.amplitude), number(p.mean), p.stable.to_string()]
        }));
        if accurate {
            row.extend(cells(p, 2, |p| match p.accuracy {
                Some(a) => vec![number(a.error_estimate), a.chosen.label()],
                None => vec![String::new(); 2],
            }));
        }
        row.push(status(p));
        t.rows.push(row);
    }
}
