//! The questions a scene answers, each built once from its arguments (with the GIL held) into
//! a [`Question`] that runs without it: the `Scene` methods ask one, `Scene.batch` asks one
//! of many designs.

use dea_analysis::forcing::{Sine, SineVoltages};
use dea_scene::ask::{AskError, Output, SteadyChoice, questions, viscous};
use pyo3::conversion::FromPyObjectOwned;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::AnalysisError;

/// A question, ready to run on any scene with the GIL released.
pub(crate) type Question = Box<dyn Fn(&dea_scene::Scene) -> Result<Output, AskError> + Send + Sync>;

pub(crate) fn equilibrium(voltage: f64) -> Question {
    Box::new(move |s| questions::equilibrium(s, voltage))
}

pub(crate) fn static_curve(voltages: Vec<f64>) -> Question {
    Box::new(move |s| questions::static_curve(s, &voltages))
}

pub(crate) fn failure() -> Question {
    Box::new(questions::failure)
}

pub(crate) fn characterise(
    voltages: Vec<f64>,
    sine: Option<Sine>,
    capacitance_noise: Option<f64>,
) -> Question {
    Box::new(move |s| {
        dea_scene::ask::characterise::characterise(s, &voltages, sine, capacitance_noise)
    })
}

/// The cycle's drive of a characterisation: both `amplitude` and `frequency`, or neither.
pub(crate) fn cycle_sine(
    amplitude: Option<f64>,
    frequency: Option<f64>,
    bias: f64,
) -> PyResult<Option<Sine>> {
    match (amplitude, frequency) {
        (Some(amplitude), Some(frequency)) => Ok(Some(Sine {
            bias,
            amplitude,
            frequency,
        })),
        (None, None) => Ok(None),
        _ => Err(AnalysisError::new_err(
            "missing argument: characterise's cycle needs both amplitude and frequency",
        )),
    }
}

pub(crate) fn creep(voltage: f64, duration: f64, sample_rate: f64) -> Question {
    Box::new(move |s| viscous::creep(s, voltage, duration, sample_rate))
}

pub(crate) fn modes(bias: f64) -> Question {
    Box::new(move |s| viscous::modes(s, bias))
}

pub(crate) fn natural_frequency(bias: f64) -> Question {
    Box::new(move |s| questions::natural_frequency(s, bias))
}

pub(crate) fn response(
    amplitude: f64,
    frequencies: Vec<f64>,
    bias: f64,
    method: Option<&str>,
    harmonics: Option<usize>,
    tolerance: Option<f64>,
) -> PyResult<Question> {
    let method = method.map(method_arg).transpose()?;
    Ok(Box::new(move |s| {
        let m = dea_scene::ask::steady_method(method, harmonics, tolerance, s.tolerance()?)?;
        questions::response(s, SineVoltages { bias, amplitude }, &frequencies, m)
    }))
}

pub(crate) fn simulate(
    sine: Sine,
    duration: f64,
    sample_rate: f64,
    tolerance: Option<f64>,
) -> Question {
    Box::new(move |s| questions::simulate(s, sine, duration, sample_rate, tolerance))
}

pub(crate) fn envelope(frequencies: Vec<f64>, bias: f64) -> Question {
    Box::new(move |s| questions::envelope(s, bias, &frequencies))
}

pub(crate) fn method_arg(method: &str) -> PyResult<SteadyChoice> {
    match method {
        "harmonic-balance" => Ok(SteadyChoice::HarmonicBalance),
        "shooting" => Ok(SteadyChoice::Shooting),
        other => Err(AnalysisError::new_err(format!(
            "invalid method {other:?}: must be \"harmonic-balance\" or \"shooting\""
        ))),
    }
}

/// The questions `Scene.batch` asks, by the names of their methods.
pub(crate) const BATCH_QUESTIONS: [&str; 10] = [
    "equilibrium",
    "static_curve",
    "failure",
    "characterise",
    "creep",
    "modes",
    "natural_frequency",
    "response",
    "simulate",
    "envelope",
];

/// The question `name` (a method of `Scene`) with its keyword `arguments`, as the method
/// takes them (the same names and defaults); an unknown question or argument, or a missing
/// one, is an error naming it.
pub(crate) fn by_name(name: &str, arguments: Option<&Bound<'_, PyDict>>) -> PyResult<Question> {
    let mut a = Arguments {
        question: name,
        dict: arguments,
        taken: Vec::new(),
    };
    let q = match name {
        "equilibrium" => equilibrium(a.required("voltage")?),
        "static_curve" => static_curve(a.required("voltages")?),
        "failure" => failure(),
        "characterise" => {
            let voltages = a.required("voltages")?;
            let (amplitude, frequency): (Option<f64>, Option<f64>) =
                (a.optional("amplitude")?, a.optional("frequency")?);
            let sine = cycle_sine(amplitude, frequency, a.optional("bias")?.unwrap_or(0.0))?;
            characterise(voltages, sine, a.optional("capacitance_noise")?)
        }
        "creep" => creep(
            a.required("voltage")?,
            a.required("duration")?,
            a.required("sample_rate")?,
        ),
        "modes" => modes(a.optional("bias")?.unwrap_or(0.0)),
        "natural_frequency" => natural_frequency(a.optional("bias")?.unwrap_or(0.0)),
        "response" => {
            let method: Option<String> = a.optional("method")?;
            response(
                a.required("amplitude")?,
                a.required("frequencies")?,
                a.optional("bias")?.unwrap_or(0.0),
                method.as_deref(),
                a.optional("harmonics")?,
                a.optional("tolerance")?,
            )?
        }
        "simulate" => {
            let sine = Sine {
                amplitude: a.required("amplitude")?,
                frequency: a.required("frequency")?,
                bias: a.optional("bias")?.unwrap_or(0.0),
            };
            simulate(
                sine,
                a.required("duration")?,
                a.required("sample_rate")?,
                a.optional("tolerance")?,
            )
        }
        "envelope" => envelope(
            a.required("frequencies")?,
            a.optional("bias")?.unwrap_or(0.0),
        ),
        other => {
            return Err(AnalysisError::new_err(format!(
                "invalid question {other:?}: a batch asks one of {BATCH_QUESTIONS:?}"
            )));
        }
    };
    a.all_taken()?;
    Ok(q)
}

/// A question's keyword arguments, with the names it has taken.
struct Arguments<'a, 'py> {
    question: &'a str,
    dict: Option<&'a Bound<'py, PyDict>>,
    taken: Vec<&'static str>,
}

impl<'py> Arguments<'_, 'py> {
    fn optional<T: FromPyObjectOwned<'py>>(&mut self, name: &'static str) -> PyResult<Option<T>> {
        self.taken.push(name);
        let Some(v) = self.dict.map(|d| d.get_item(name)).transpose()?.flatten() else {
            return Ok(None);
        };
        if v.is_none() {
            return Ok(None);
        }
        v.extract().map(Some).map_err(|_| {
            AnalysisError::new_err(format!(
                "invalid argument {name} = {v} of {}: not of the type the method takes",
                self.question
            ))
        })
    }

    fn required<T: FromPyObjectOwned<'py>>(&mut self, name: &'static str) -> PyResult<T> {
        self.optional(name)?.ok_or_else(|| {
            AnalysisError::new_err(format!("missing argument {name} of {}", self.question))
        })
    }

    /// An error naming the arguments the question does not take.
    fn all_taken(&self) -> PyResult<()> {
        let Some(d) = self.dict else { return Ok(()) };
        let unknown: Vec<String> = d
            .keys()
            .iter()
            .map(|k| k.to_string())
            .filter(|k| !self.taken.contains(&k.as_str()))
            .collect();
        if unknown.is_empty() {
            Ok(())
        } else {
            Err(AnalysisError::new_err(format!(
                "invalid arguments {unknown:?} of {}: it takes {:?}",
                self.question, self.taken
            )))
        }
    }
}
