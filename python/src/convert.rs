//! Conversions across the boundary: the JSON documents of the questions as Python objects,
//! and a dict of scene keys as the library's settings.

use dea_scene::study::Setting;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

/// A JSON value as Python objects. At the top (`top`), a `points` list of objects also gives
/// each numeric field as a numpy array (NaN where a point lacks it), and every list of
/// numbers is an array.
pub(crate) fn to_python<'py>(py: Python<'py>, v: &Value, top: bool) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if n.is_i64() || n.is_u64() => i.into_pyobject(py)?.into_any(),
            (_, Some(x)) => x.into_pyobject(py)?.into_any(),
            _ => py.None().into_bound(py),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            if top && !a.is_empty() && a.iter().all(Value::is_number) {
                a.iter()
                    .map(|x| x.as_f64().unwrap_or(f64::NAN))
                    .collect::<Vec<f64>>()
                    .into_pyarray(py)
                    .into_any()
            } else {
                let list = PyList::empty(py);
                for x in a {
                    list.append(to_python(py, x, false)?)?;
                }
                list.into_any()
            }
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_python(py, x, top && k != "points")?)?;
            }
            if top && let Some(Value::Array(points)) = o.get("points") {
                for (k, column) in columns(points) {
                    if !o.contains_key(&k) {
                        d.set_item(k, column.into_pyarray(py))?;
                    }
                }
            }
            d.into_any()
        }
    })
}

/// The numeric fields of a list of objects, each as a column (NaN where an object lacks it).
fn columns(points: &[Value]) -> Vec<(String, Vec<f64>)> {
    let mut names: Vec<String> = Vec::new();
    for p in points {
        if let Value::Object(o) = p {
            for (k, v) in o {
                if v.is_number() && !names.contains(k) {
                    names.push(k.clone());
                }
            }
        }
    }
    names
        .into_iter()
        .map(|k| {
            let column = points
                .iter()
                .map(|p| p.get(&k).and_then(Value::as_f64).unwrap_or(f64::NAN))
                .collect();
            (k, column)
        })
        .collect()
}

/// The key paths and values of a dict (numbers; a list of numbers for `damping.polynomial`).
pub(crate) fn settings(values: &Bound<'_, PyDict>) -> PyResult<Vec<(String, Setting)>> {
    let mut out = Vec::with_capacity(values.len());
    for (k, v) in values.iter() {
        let key: String = k
            .extract()
            .map_err(|_| crate::SceneError::new_err(format!("a key must be a string, not {k}")))?;
        let setting = if let Ok(x) = v.extract::<f64>() {
            Setting::Number(x)
        } else if let Ok(list) = v.extract::<Vec<f64>>() {
            Setting::List(list)
        } else {
            return Err(crate::SceneError::new_err(format!(
                "invalid value of {key}: {v} (must be a number, or a list of numbers)"
            )));
        };
        out.push((key, setting));
    }
    Ok(out)
}
