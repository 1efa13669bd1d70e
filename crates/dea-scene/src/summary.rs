//! The pieces of a study's key numbers as JSON, for `summary.json` and the report: how many
//! points had no answer, a tally of labels, a failure. Each study kind builds its own summary
//! from them (`crate::study`).

use serde_json::{Value, json};

use dea_analysis::failure::{Failure, FailureReport};

use crate::answer::Answer;

/// `{ "points": total, "without_answer": bad }`.
pub(crate) fn failed(bad: usize, total: usize) -> Value {
    json!({ "points": total, "without_answer": bad })
}

/// How many of the answers are errors, and how many there are.
pub(crate) fn count_err<'a, T: 'a>(it: impl Iterator<Item = &'a Answer<T>>) -> (usize, usize) {
    it.fold((0, 0), |(bad, n), a| (bad + usize::from(a.is_err()), n + 1))
}

/// How many times each label occurs, as `{ label: count }`.
pub(crate) fn tally<S: Into<String>>(labels: impl Iterator<Item = S>) -> Value {
    let mut counts = serde_json::Map::new();
    for label in labels {
        let c = counts.entry(label).or_insert(json!(0));
        *c = json!(c.as_u64().unwrap_or(0) + 1);
    }
    Value::Object(counts)
}

/// A first failure's mode, voltage and displacement, or its error.
pub(crate) fn failure_json(f: &Answer<Failure>) -> Value {
    match f {
        Ok(f) => failure_fields(f),
        Err(e) => json!({ "error": e.to_string() }),
    }
}

/// A failure's mode, voltage and displacement, and where a membrane fails, its `location`.
pub(crate) fn failure_fields(f: &Failure) -> Value {
    let mut v =
        json!({ "mode": f.mode.name(), "voltage": f.voltage, "displacement": f.displacement });
    if let Some(p) = f.location {
        v["location"] = json!({ "reference_radius": p.reference_radius, "radius": p.radius });
    }
    v
}

/// Each mode's own first voltage on the static path, null where the path does not meet it.
pub(crate) fn mode_voltages(r: &FailureReport) -> Value {
    json!({
        "loss-of-tension": r.loss_of_tension.map(|f| f.voltage),
        "electrical-breakdown": r.breakdown.map(|f| f.voltage),
    })
}

/// A first failure's fields with each mode's own `voltages`, or its error.
pub(crate) fn report_json(r: &Answer<FailureReport>) -> Value {
    match r {
        Ok(r) => {
            let mut v = failure_fields(&r.first);
            v["voltages"] = mode_voltages(r);
            v
        }
        Err(e) => json!({ "error": e.to_string() }),
    }
}
