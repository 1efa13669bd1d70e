//! Calibration (`dea fit`): numeric scene keys fitted to measurements by Levenberg–Marquardt
//! (the `levenberg-marquardt` crate), with standard errors, correlations and a refusal where
//! the data cannot tell the parameters apart.
//!
//! **What is measured.** A static curve (`voltage,displacement`, V and m, D − D0 at each
//! voltage, the model's by the exact static inverse: `dea_analysis::statics::equilibrium`),
//! steady amplitudes (`frequency,amplitude`, Hz and m, under Φac and Φdc: the frequency
//! response by harmonic balance), or a transient (`time,displacement`, s and m, D − D0 from
//! rest at D0 under a sine or a step: the ODE integrated to the data's times).
//!
//! **Parameters.** Each key is fitted in a scaled variable, so that a modulus in Pa and a
//! damping coefficient in N s/m converge alike: θ = ln(p / p0) for the keys that must be
//! positive (every key but `damping.polynomial[i]`; positivity kept by the reparametrisation),
//! θ = (p − p0) / |p0| for the polynomial's coefficients, p0 the scene's value. The Jacobian is
//! a central difference in θ (step 1e-4).
//!
//! **Errors.** With the residuals r (m) at the optimum, n points and k parameters,
//! s² = |r|² / (n − k) and Cov(θ) = s² (JᵀJ)⁻¹; the standard error of p is p σ(θ) for a
//! logarithmic key and |p0| σ(θ) for a linear one. The condition number is that of J with its
//! columns scaled to unit length (the ratio of its extreme singular values). Above
//! [`MAX_CONDITION`] the data do not determine the parameters: the fit is refused naming the
//! keys of the near-null direction (a static curve depends on the modulus and the permittivity
//! only through their ratio, for instance), never returned with meaningless errors.

use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::{Sampling, SimulationOptions, simulate};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use lm_nalgebra::{DMatrix, DVector, Dyn, Owned};
use serde::Serialize;

use crate::{Scene, SceneError};

mod error;
mod measured;

pub use error::{FitError, NoAnswer};
pub use measured::Measured;

/// The largest condition number of the column-scaled Jacobian a fit accepts: two parameters
/// whose columns are this ill-conditioned are correlated to within 2e-8 of ±1, and the
/// Jacobian's own error (about 1e-8 of its columns) would decide their values.
pub const MAX_CONDITION: f64 = 1e4;

/// The central-difference step in the scaled parameters: truncation and round-off of the
/// model's values (about 1e-12 of them) balance near 1e-8 of the derivative.
const STEP: f64 = 1e-4;

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fitted {
    /// The value at the optimum, in the key's SI unit.
    pub value: f64,
    /// Its standard error, same unit.
    pub std_error: f64,
}

/// A calibration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    /// Each key with its value and standard error, in the order asked.
    pub parameters: Vec<(String, Fitted)>,
    /// √(|r|² / n) at the optimum, in the data's unit (m).
    pub residual_rms: f64,
    /// The condition number of the column-scaled Jacobian at the optimum.
    pub condition_number: f64,
    /// The correlation matrix of the parameters, in the order asked.
    pub correlation: Vec<Vec<f64>>,
    /// The model's value at each data abscissa, at the optimum.
    pub fitted: Vec<f64>,
    /// Evaluations of the model over the whole data set.
    pub evaluations: usize,
}

/// How each key is scaled.
#[derive(Debug, Clone, Copy)]
enum Scale {
    Log(f64),
    Linear(f64),
}

impl Scale {
    fn value(self, theta: f64) -> f64 {
        match self {
            Self::Log(p0) => p0 * theta.exp(),
            Self::Linear(p0) => p0 + p0.abs() * theta,
        }
    }
    /// dp/dθ at θ.
    fn slope(self, theta: f64) -> f64 {
        match self {
            Self::Log(p0) => p0 * theta.exp(),
            Self::Linear(p0) => p0.abs(),
        }
    }
}

/// The least-squares problem: the scene, the keys and their scales, the data.
struct Problem<'a> {
    scene: &'a Scene,
    keys: &'a [String],
    scales: Vec<Scale>,
    data: &'a Measured,
    theta: DVector<f64>,
    evaluations: std::cell::Cell<usize>,
}

impl Problem<'_> {
    /// The model's values at the data abscissae for scaled parameters θ, or why there are none.
    fn model(&self, theta: &DVector<f64>) -> Result<Vec<f64>, NoAnswer> {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut s = self.scene.clone();
        for ((k, sc), t) in self.keys.iter().zip(&self.scales).zip(theta.iter()) {
            s.set(k, sc.value(*t))?;
        }
        match self.data {
            Measured::Static(points) => {
                let a = s.actuator()?;
                let d0 = a.reference_position();
                points
                    .iter()
                    .map(|[v, _]| {
                        equilibrium(&a, *v, &EquilibriumOptions::default())
                            .map(|e| e.position - d0)
                            .map_err(NoAnswer::from)
                    })
                    .collect()
            }
            Measured::Amplitudes {
                points,
                amplitude,
                bias,
            } if s.is_viscous() => {
                let v = s.viscous_model()?;
                let drive = measured::sine_drive(*bias, *amplitude)?;
                let f: Vec<f64> = points.iter().map(|p| p[0]).collect();
                // The default method, as the elastic fit's: harmonic balance with 8 harmonics.
                let options = s.viscous_response_options(ResponseOptions::default().method)?;
                dea_analysis::viscous::viscous_response(&v, &drive, &f, &options)
                    .into_iter()
                    .map(|(f, o)| {
                        o.map(|o| o.amplitude).map_err(|e| NoAnswer::NoSteadyState {
                            frequency: f,
                            reason: e.to_string(),
                        })
                    })
                    .collect()
            }
            Measured::Amplitudes {
                points,
                amplitude,
                bias,
            } => {
                let model = s.model()?;
                let drive = measured::sine_drive(*bias, *amplitude)?;
                let f: Vec<f64> = points.iter().map(|p| p[0]).collect();
                let r = frequency_response(&model, &drive, &f, &ResponseOptions::default())?;
                if let Some(bad) = r.failures.first() {
                    return Err(NoAnswer::NoSteadyState {
                        frequency: bad.frequency,
                        reason: bad.failure.reason.clone(),
                    });
                }
                Ok(r.points.iter().map(|p| p.amplitude).collect())
            }
            Measured::Transient {
                points,
                bias,
                amplitude,
                frequency,
            } if s.is_viscous() => {
                let v = s.viscous_model()?;
                let drive = measured::transient_drive(*bias, *amplitude, *frequency);
                let times = Sampling::Times(points.iter().map(|p| p[0]).collect());
                let options = SimulationOptions {
                    solver: s.viscous_solver()?,
                    ..SimulationOptions::default()
                };
                let run = dea_dynamics::simulate_viscous(&v, &drive, &times, &options, None)?;
                if let Some(ev) = run.trajectory.event {
                    return Err(NoAnswer::RunStopped(ev));
                }
                let d0 = v.model().actuator().reference_position();
                Ok(run.trajectory.position.iter().map(|d| d - d0).collect())
            }
            Measured::Transient {
                points,
                bias,
                amplitude,
                frequency,
            } => {
                let model = s.model()?;
                let drive = measured::transient_drive(*bias, *amplitude, *frequency);
                let times = Sampling::Times(points.iter().map(|p| p[0]).collect());
                let run = simulate(&model, &drive, &times, &SimulationOptions::default())?;
                if let Some(ev) = run.event {
                    return Err(NoAnswer::RunStopped(ev));
                }
                let d0 = model.actuator().reference_position();
                Ok(run.position.iter().map(|d| d - d0).collect())
            }
        }
    }

    fn residuals_at(&self, theta: &DVector<f64>) -> Option<DVector<f64>> {
        let m = self.model(theta).ok()?;
        let pts = self.data.points();
        Some(DVector::from_iterator(
            pts.len(),
            m.iter().zip(pts).map(|(y, p)| y - p[1]),
        ))
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    /// A trial point where the model has no answer (a shooting that fails, a lock-up) gets
    /// residuals far worse than any answer, so that the trust region rejects the step and
    /// shrinks, instead of ending the fit; the start and the optimum are evaluated for real.
    fn residuals(&self) -> Option<DVector<f64>> {
        self.residuals_at(&self.theta).or_else(|| {
            let pts = self.data.points();
            let scale = pts.iter().fold(0.0_f64, |m, p| m.max(p[1].abs()));
            Some(DVector::from_element(
                pts.len(),
                1e3 * scale.max(f64::MIN_POSITIVE),
            ))
        })
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let n = self.data.points().len();
        let mut j = DMatrix::zeros(n, self.theta.len());
        for c in 0..self.theta.len() {
            let (mut up, mut down) = (self.theta.clone(), self.theta.clone());
            up[c] += STEP;
            down[c] -= STEP;
            let (ru, rd) = (self.residuals_at(&up)?, self.residuals_at(&down)?);
            j.set_column(c, &((ru - rd) / (2.0 * STEP)));
        }
        Some(j)
    }
}

/// The value of `key` in `scene`: its own, or the preset's or default's it stands for.
fn start_value(scene: &Scene, key: &str) -> Result<f64, SceneError> {
    if let Some(v) = scene.get(key)? {
        return Ok(v);
    }
    let m = scene.material()?;
    use dea_material::StrainEnergy;
    Ok(match key {
        "material.shear_modulus" => m.elastic().shear_modulus(),
        "material.limiting_stretch" => match m.elastic() {
            dea_material::ElasticModel::Gent(g) => g.limiting_stretch(),
            dea_material::ElasticModel::NeoHookean(_) => {
                return Err(SceneError::invalid(
                    key,
                    "(neo-Hookean)",
                    "a Gent material: a neo-Hookean film has no limiting stretch to fit",
                ));
            }
        },
        "material.relative_permittivity" => m.relative_permittivity(),
        "material.breakdown_strength" => m.breakdown().strength(),
        "material.breakdown_exponent" => m.breakdown().exponent(),
        _ => {
            return Err(SceneError::invalid(
                key,
                "(no value)",
                "a key the scene gives a value to: set it in the scene as the fit's start",
            ));
        }
    })
}

/// Checks a fit before any work: the keys (numeric, in the scene, distinct, of the model, with
/// a usable start) and the number of points.
pub fn check(scene: &Scene, keys: &[String], data: &Measured) -> Result<(), SceneError> {
    scales(scene, keys, data).map(|_| ())
}

/// Each key's scaling, from its start; the checks of [`check`].
fn scales(scene: &Scene, keys: &[String], data: &Measured) -> Result<Vec<Scale>, SceneError> {
    if keys.is_empty() {
        return Err(SceneError::invalid(
            "parameters",
            "(none)",
            "at least one key",
        ));
    }
    let mut scales = Vec::with_capacity(keys.len());
    for (i, k) in keys.iter().enumerate() {
        scene.check_key_in(k, "parameters")?;
        if keys[..i].contains(k) || k.starts_with("drive.") || k.starts_with("solver.") {
            return Err(SceneError::invalid(
                "parameters",
                format!("{k:?}"),
                "distinct keys of the model (not drive.* or solver.*)",
            ));
        }
        let p0 = start_value(scene, k)?;
        let linear = k.starts_with("damping.polynomial[");
        if !p0.is_finite() || (p0 <= 0.0 && !linear) || p0 == 0.0 {
            return Err(SceneError::invalid(
                k.as_str(),
                p0,
                "a non-zero start (positive except for a polynomial coefficient)",
            ));
        }
        scales.push(if linear {
            Scale::Linear(p0)
        } else {
            Scale::Log(p0)
        });
    }
    let n = data.points().len();
    if n <= keys.len() {
        return Err(SceneError::invalid(
            "data",
            format!("({n} points)"),
            format!("more points than parameters ({})", keys.len()),
        ));
    }
    Ok(scales)
}

/// Fits `keys` of `scene` to `data`. Errors: a key that is not numeric, not in the scene,
/// repeated, or a drive key; fewer data points than keys plus one; data the model has no
/// answer for at the start; parameters the data cannot tell apart.
pub fn fit(scene: &Scene, keys: &[String], data: &Measured) -> Result<Fit, FitError> {
    let scales = scales(scene, keys, data)?;
    let problem = Problem {
        scene,
        keys,
        scales,
        data,
        theta: DVector::zeros(keys.len()),
        evaluations: std::cell::Cell::new(0),
    };
    problem
        .model(&problem.theta)
        .map_err(|cause| FitError::NoAnswer {
            at: "at the scene's values",
            cause,
        })?;
    // Parameters the data cannot tell apart are refused before the minimiser wanders along
    // the direction they leave free.
    let j = problem.jacobian().ok_or(FitError::NoAnswer {
        at: "near the scene's values",
        cause: NoAnswer::Neighbour,
    })?;
    identifiable(&problem, &j)?;
    let (problem, report) = LevenbergMarquardt::new().minimize(problem);
    if !report.termination.was_successful() {
        return Err(FitError::NotConverged {
            termination: report.termination,
            evaluations: problem.evaluations.get(),
        });
    }
    summarise(&problem, data.points().len())
}

/// The condition number of the column-scaled Jacobian `j`, or the refusal naming the keys of
/// its near-null direction where it exceeds [`MAX_CONDITION`].
fn identifiable(problem: &Problem<'_>, j: &DMatrix<f64>) -> Result<f64, FitError> {
    let k = j.ncols();
    let mut scaled = j.clone();
    for c in 0..k {
        let norm = j.column(c).norm().max(f64::MIN_POSITIVE);
        scaled.column_mut(c).scale_mut(1.0 / norm);
    }
    let svd = scaled.svd(false, true);
    let (smax, smin, imin) = svd.singular_values.iter().enumerate().fold(
        (0.0_f64, f64::INFINITY, 0),
        |(hi, lo, i), (c, &s)| {
            if s < lo {
                (hi.max(s), s, c)
            } else {
                (hi.max(s), lo, i)
            }
        },
    );
    let condition = smax / smin.max(f64::MIN_POSITIVE);
    if condition <= MAX_CONDITION {
        return Ok(condition);
    }
    let keys = match svd.v_t {
        Some(v_t) => {
            let null = v_t.row(imin);
            let big = null.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            problem
                .keys
                .iter()
                .zip(null.iter())
                .filter(|(_, x)| x.abs() >= 0.1 * big)
                .map(|(key, _)| key.clone())
                .collect()
        }
        None => problem.keys.to_vec(),
    };
    Err(FitError::NotIdentifiable { keys, condition })
}

/// Values, errors, correlations and the identifiability check at the optimum.
fn summarise(problem: &Problem<'_>, n: usize) -> Result<Fit, FitError> {
    let theta = &problem.theta;
    let fitted = problem.model(theta).map_err(|cause| FitError::NoAnswer {
        at: "at the optimum",
        cause,
    })?;
    let no_answer = || FitError::NoAnswer {
        at: "at the optimum",
        cause: NoAnswer::Neighbour,
    };
    let r = problem.residuals_at(theta).ok_or_else(no_answer)?;
    let j = problem.jacobian().ok_or_else(no_answer)?;
    let k = theta.len();
    let condition = identifiable(problem, &j)?;
    #[allow(clippy::cast_precision_loss)]
    let (nf, kf) = (n as f64, k as f64);
    let rss = r.norm_squared();
    let s2 = rss / (nf - kf);
    let jtj = j.transpose() * &j;
    let inv = jtj.try_inverse().ok_or(FitError::Singular)?;
    let cov = inv * s2;
    let parameters = problem
        .keys
        .iter()
        .zip(&problem.scales)
        .enumerate()
        .map(|(i, (key, sc))| {
            let t = theta[i];
            (
                key.clone(),
                Fitted {
                    value: sc.value(t),
                    std_error: sc.slope(t).abs() * cov[(i, i)].max(0.0).sqrt(),
                },
            )
        })
        .collect();
    let correlation = (0..k)
        .map(|a| {
            (0..k)
                .map(|b| cov[(a, b)] / (cov[(a, a)] * cov[(b, b)]).sqrt().max(f64::MIN_POSITIVE))
                .collect()
        })
        .collect();
    Ok(Fit {
        parameters,
        residual_rms: (rss / nf).sqrt(),
        condition_number: condition,
        correlation,
        fitted,
        evaluations: problem.evaluations.get(),
    })
}
