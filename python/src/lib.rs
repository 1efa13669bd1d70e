//! The `dea_toolkit._core` extension module: a scene and the `dea` subcommands' questions on
//! it, for Python. Every method asks `dea_scene::ask` (the front door the `dea` command calls) with
//! the GIL released, and converts the JSON document into Python objects, with each numeric
//! column of a table of points also as a numpy array. Errors are `SceneError` and
//! `AnalysisError` (both `ValueError`s) carrying the library's message, which names the key or
//! parameter; nothing panics across the boundary.

use std::path::PathBuf;

mod convert;
mod questions;

use dea_analysis::continuation::shooting::DriveParameter;
use dea_analysis::forcing::Sine;
use dea_scene::ask::branch::{BranchArgs, branch};
use dea_scene::ask::{AskError, Output, design};
use dea_scene::optimise::{ObjectiveName, Vary};
use dea_scene::study::Setting;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use rayon::prelude::*;

use convert::{settings, to_python};
use questions::method_arg;

create_exception!(
    _core,
    SceneError,
    PyValueError,
    "A scene, or a key of it, is invalid, or lacks what a question needs; the message names the key."
);
create_exception!(
    _core,
    AnalysisError,
    PyValueError,
    "A question has no answer (a voltage past failure, no periodic orbit) or an argument is invalid; the message names it."
);

fn scene_error(e: &dea_scene::SceneError) -> PyErr {
    SceneError::new_err(e.to_string())
}

fn ask_error(e: &AskError) -> PyErr {
    match e {
        AskError::Scene(s) => scene_error(s),
        other => AnalysisError::new_err(other.to_string()),
    }
}

/// Why a design of a batch has no answer.
enum Failed {
    Scene(dea_scene::SceneError),
    Question(AskError),
}

/// A scene: the actuator, its film, damping and drive, as a scene file describes them.
#[pyclass(module = "dea_toolkit", name = "Scene", frozen)]
struct PyScene {
    scene: dea_scene::Scene,
    /// The TOML text it was read from.
    text: String,
    /// The keys set since, in order.
    values: Vec<(String, Setting)>,
}

impl PyScene {
    fn from_parts(
        text: String,
        directory: Option<PathBuf>,
        values: Vec<(String, Setting)>,
    ) -> PyResult<Self> {
        let mut scene = dea_scene::Scene::from_toml(&text).map_err(|e| scene_error(&e))?;
        scene.directory = directory;
        for (k, v) in &values {
            scene.apply(k, v).map_err(|e| scene_error(&e))?;
        }
        scene.validate().map_err(|e| scene_error(&e))?;
        Ok(Self {
            scene,
            text,
            values,
        })
    }

    /// Runs `question` on the scene with the GIL released and converts its JSON.
    fn ask<'py>(
        &self,
        py: Python<'py>,
        question: impl FnOnce(&dea_scene::Scene) -> Result<Output, AskError> + Send,
    ) -> PyResult<Bound<'py, PyAny>> {
        let scene = &self.scene;
        let out = py.detach(|| question(scene)).map_err(|e| ask_error(&e))?;
        to_python(py, &out.json, true)
    }
}

#[pymethods]
impl PyScene {
    /// Reads a scene file (TOML); relative data paths start from its directory.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let bytes = std::fs::read(&path)
            .map_err(|e| SceneError::new_err(format!("cannot read {}: {e}", path.display())))?;
        let text = String::from_utf8(bytes)
            .map_err(|_| SceneError::new_err(format!("{} is not UTF-8 text", path.display())))?;
        let directory = path.parent().map(std::path::Path::to_path_buf);
        Self::from_parts(text, directory, Vec::new())
    }

    /// A scene from its TOML text.
    #[staticmethod]
    fn from_toml(text: String) -> PyResult<Self> {
        Self::from_parts(text, None, Vec::new())
    }

    /// A new scene with the key paths of `values` set (numbers; a list of numbers for
    /// `damping.polynomial`), validated as the scene file is.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut all = self.values.clone();
        all.extend(settings(values)?);
        Self::from_parts(self.text.clone(), self.scene.directory.clone(), all)
    }

    /// One question (a method's name, `question`, with that method's keyword `arguments`)
    /// of each design of `designs` (each a dict of key paths and values, as `with_values`
    /// takes), computed in parallel with the GIL released. The answers are in the order of
    /// the designs; a design without one has in its place the `SceneError` or
    /// `AnalysisError` that says why, and the others are still computed.
    #[pyo3(signature = (designs, question, **arguments))]
    fn batch<'py>(
        &self,
        py: Python<'py>,
        designs: Vec<Bound<'py, PyDict>>,
        question: &str,
        arguments: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyList>> {
        let q = questions::by_name(question, arguments)?;
        let designs: Vec<Vec<(String, Setting)>> =
            designs.iter().map(settings).collect::<PyResult<_>>()?;
        let answers: Vec<Result<Output, Failed>> = py.detach(|| {
            designs
                .par_iter()
                .map(|values| {
                    let mut scene = self.scene.clone();
                    for (k, v) in values {
                        scene.apply(k, v).map_err(Failed::Scene)?;
                    }
                    scene.validate().map_err(Failed::Scene)?;
                    q(&scene).map_err(Failed::Question)
                })
                .collect()
        });
        let out = PyList::empty(py);
        for a in answers {
            match a {
                Ok(o) => out.append(to_python(py, &o.json, true)?)?,
                Err(Failed::Scene(e)) => out.append(scene_error(&e).into_value(py))?,
                Err(Failed::Question(e)) => out.append(ask_error(&e).into_value(py))?,
            }
        }
        Ok(out)
    }

    /// The numeric value of a key path (`actuator.frame_radius`), or None where it is unset.
    fn get(&self, key: &str) -> PyResult<Option<f64>> {
        self.scene.get(key).map_err(|e| scene_error(&e))
    }

    /// The static equilibrium at `voltage` (V): position and displacement (m), stretches,
    /// stiffness (N/m), stability.
    fn equilibrium<'py>(&self, py: Python<'py>, voltage: f64) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, questions::equilibrium(voltage))
    }

    /// The static curve at `voltages` (V): `points`, and each field as an array.
    fn static_curve<'py>(
        &self,
        py: Python<'py>,
        voltages: Vec<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, questions::static_curve(voltages))
    }

    /// The first failure on the static path: mode, voltage (V), displacement and position (m).
    fn failure<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, questions::failure())
    }

    /// The standard characterisation, as `dea characterise`: `static.points` at `voltages`
    /// (V) and, with `amplitude` and `frequency` (V, Hz; and `bias`), the `cycle`.
    #[pyo3(signature = (voltages, amplitude = None, frequency = None, bias = 0.0, capacitance_noise = None))]
    fn characterise<'py>(
        &self,
        py: Python<'py>,
        voltages: Vec<f64>,
        amplitude: Option<f64>,
        frequency: Option<f64>,
        bias: f64,
        capacitance_noise: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let sine = questions::cycle_sine(amplitude, frequency, bias)?;
        self.ask(
            py,
            questions::characterise(voltages, sine, capacitance_noise),
        )
    }

    /// A viscoelastic film's creep, as `dea creep`: the step response to `voltage` (V) for
    /// `duration` (s) at `sample_rate` (Hz), with `instantaneous_position` and
    /// `relaxed_position` (m) it runs between.
    fn creep<'py>(
        &self,
        py: Python<'py>,
        voltage: f64,
        duration: f64,
        sample_rate: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, questions::creep(voltage, duration, sample_rate))
    }

    /// A viscoelastic film's small-signal modes at a DC bias (V), as `dea modes`: `frequency`,
    /// `damped_frequency` (Hz), `damping_ratio` (None where `overdamped`), `real_modes` (1/s).
    #[pyo3(signature = (bias = 0.0))]
    fn modes<'py>(&self, py: Python<'py>, bias: f64) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, questions::modes(bias))
    }

    /// The small-signal natural frequency (Hz) at a DC bias (V).
    #[pyo3(signature = (bias = 0.0))]
    fn natural_frequency<'py>(&self, py: Python<'py>, bias: f64) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, questions::natural_frequency(bias))
    }

    /// The steady amplitude (m) at each of `frequencies` (Hz) under bias + amplitude·sin(2πft)
    /// (V): `points` (each with `amplitude`, `mean`, `stable`, or `failure`), `resonance`, and
    /// each field as an array (NaN where a point has no steady state).
    /// With `tolerance` (relative, instead of `method` and `harmonics`), each point is found to
    /// it by the cheapest method and has its `error_estimate` and the method `chosen`.
    #[pyo3(signature = (amplitude, frequencies, bias = 0.0, method = None, harmonics = None, tolerance = None))]
    #[allow(clippy::too_many_arguments)]
    fn response<'py>(
        &self,
        py: Python<'py>,
        amplitude: f64,
        frequencies: Vec<f64>,
        bias: f64,
        method: Option<&str>,
        harmonics: Option<usize>,
        tolerance: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = questions::response(amplitude, frequencies, bias, method, harmonics, tolerance)?;
        self.ask(py, q)
    }

    /// A transient from rest at D0 under bias + amplitude·sin(2πft) (V, Hz), sampled at
    /// `sample_rate` (Hz) for `duration` (s): `time` (s), `displacement` (m), `velocity` (m/s).
    /// With `tolerance` (m), D is within it of the exact solution and `accuracy` says the
    /// settings used and the error estimate.
    #[pyo3(signature = (amplitude, frequency, duration, sample_rate, bias = 0.0, tolerance = None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        amplitude: f64,
        frequency: f64,
        duration: f64,
        sample_rate: f64,
        bias: f64,
        tolerance: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let sine = Sine {
            bias,
            amplitude,
            frequency,
        };
        self.ask(
            py,
            questions::simulate(sine, duration, sample_rate, tolerance),
        )
    }

    /// The safe operating envelope at `frequencies` (Hz) under a bias (V): each point's
    /// `amplitude_limit` (V), `limit` and `stroke` (m).
    #[pyo3(signature = (frequencies, bias = 0.0))]
    fn envelope<'py>(
        &self,
        py: Python<'py>,
        frequencies: Vec<f64>,
        bias: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, questions::envelope(frequencies, bias))
    }

    /// A branch of periodic orbits traced by continuation through folds, in `parameter`
    /// ("frequency", Hz; "amplitude" or "bias", V) from `start` towards `stop`.
    #[pyo3(signature = (start, stop, parameter = "frequency", amplitude = 0.0, bias = 0.0, frequency = None, method = "harmonic-balance", harmonics = 8))]
    #[allow(clippy::too_many_arguments)]
    fn branch<'py>(
        &self,
        py: Python<'py>,
        start: f64,
        stop: f64,
        parameter: &str,
        amplitude: f64,
        bias: f64,
        frequency: Option<f64>,
        method: &str,
        harmonics: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let args = BranchArgs {
            parameter: match parameter {
                "frequency" => DriveParameter::Frequency,
                "amplitude" => DriveParameter::Amplitude,
                "bias" => DriveParameter::Bias,
                other => {
                    return Err(AnalysisError::new_err(format!(
                        "invalid parameter {other:?}: must be \"frequency\", \"amplitude\" or \"bias\""
                    )));
                }
            },
            from: start,
            to: stop,
            amplitude,
            bias,
            frequency,
            method: dea_scene::ask::steady_method(
                Some(method_arg(method)?),
                Some(harmonics),
                None,
                None,
            )
            .map_err(|e| ask_error(&e))?,
        };
        self.ask(py, |s| branch(s, &args))
    }

    /// The scene's numeric `parameters` (keys) fitted to the measurements in the CSV file
    /// `data`, as `dea fit` fits them: `parameters` (each `value`, `std_error`),
    /// `residual_rms`, `condition_number`, `correlation`, `evaluations`.
    #[pyo3(signature = (data, parameters, amplitude = None, bias = 0.0, frequency = None))]
    fn fit<'py>(
        &self,
        py: Python<'py>,
        data: std::path::PathBuf,
        parameters: Vec<String>,
        amplitude: Option<f64>,
        bias: f64,
        frequency: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let drive = design::FitDrive {
            amplitude,
            bias,
            frequency,
        };
        self.ask(py, |s| design::fit(s, &data, &parameters, drive))
    }

    /// The best design in the box `vary` ({key: (low, high)}) for `objective`
    /// ("static-stroke", "stroke-before-failure", "resonant-amplitude", "natural-frequency",
    /// "critical-voltage"), as
    /// `dea optimise` finds it: `parameters`, `objective`, `critical_voltage`, `margin_active`,
    /// `evaluations`, `starts`.
    #[pyo3(signature = (objective, vary, voltage = None, amplitude = None, bias = 0.0, target = None, margin = 1.0, starts = 8))]
    #[allow(clippy::too_many_arguments)]
    fn optimise<'py>(
        &self,
        py: Python<'py>,
        objective: &str,
        vary: &Bound<'py, PyDict>,
        voltage: Option<f64>,
        amplitude: Option<f64>,
        bias: f64,
        target: Option<f64>,
        margin: f64,
        starts: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let objective = match objective {
            "static-stroke" => ObjectiveName::StaticStroke,
            "stroke-before-failure" => ObjectiveName::StrokeBeforeFailure,
            "resonant-amplitude" => ObjectiveName::ResonantAmplitude,
            "natural-frequency" => ObjectiveName::NaturalFrequency,
            "critical-voltage" => ObjectiveName::CriticalVoltage,
            other => {
                return Err(AnalysisError::new_err(format!(
                    "invalid objective {other:?}: must be \"static-stroke\", \"stroke-before-failure\", \"resonant-amplitude\", \"natural-frequency\" or \"critical-voltage\""
                )));
            }
        };
        let mut boxes = Vec::with_capacity(vary.len());
        for (k, v) in vary.iter() {
            let bad = || SceneError::new_err(format!("invalid box {k}: {v} (must be (low, high))"));
            let key: String = k.extract().map_err(|_| bad())?;
            let (lo, hi): (f64, f64) = v.extract().map_err(|_| bad())?;
            boxes.push(Vary {
                key,
                low: lo,
                high: hi,
            });
        }
        let drive = design::OptimiseDrive {
            voltage,
            amplitude,
            bias,
            target,
        };
        self.ask(py, |s| {
            design::optimise(s, objective, &boxes, drive, margin, starts)
        })
    }

    /// Every study of the scene (its `[[study]]` tables), or only the one named `only`, written
    /// to the directory `out` whole or not at all, as `dea run` writes it: a CSV per table, an
    /// SVG per chart, report.md and summary.json. Returns `out`, `studies` and `files`.
    #[pyo3(signature = (out, only = None, keep_going = false))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        out: PathBuf,
        only: Option<String>,
        keep_going: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.ask(py, |s| {
            dea_scene::ask::run::run_scene(s, "the scene", &out, only.as_deref(), keep_going, &())
        })
    }

    /// The scene as its TOML text and the keys set since (what pickling keeps).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let values = PyList::empty(py);
        for (k, v) in &me.values {
            let v = match v {
                Setting::Number(x) => x.into_pyobject(py)?.into_any(),
                Setting::List(l) => PyList::new(py, l)?.into_any(),
            };
            values.append((k, v))?;
        }
        let directory = me
            .scene
            .directory
            .as_ref()
            .map(|d| d.to_string_lossy().into_owned());
        let restore = py.get_type::<Self>().getattr("_restore")?;
        (restore, (me.text.clone(), directory, values)).into_pyobject(py)
    }

    /// Rebuilds a pickled scene.
    #[staticmethod]
    fn _restore(
        text: String,
        directory: Option<String>,
        values: Vec<(String, Bound<'_, PyAny>)>,
    ) -> PyResult<Self> {
        let mut settings = Vec::with_capacity(values.len());
        for (k, v) in values {
            let s = match v.extract::<f64>() {
                Ok(x) => Setting::Number(x),
                Err(_) => Setting::List(v.extract()?),
            };
            settings.push((k, s));
        }
        Self::from_parts(text, directory.map(PathBuf::from), settings)
    }

    fn __repr__(&self) -> String {
        format!("Scene({} keys set)", self.values.len())
    }
}

/// The extension module.
#[pymodule]
#[pyo3(name = "_core")]
fn core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    dea_scene::ask::sequential_dense_algebra();
    m.add_class::<PyScene>()?;
    m.add("SceneError", m.py().get_type::<SceneError>())?;
    m.add("AnalysisError", m.py().get_type::<AnalysisError>())?;
    Ok(())
}
