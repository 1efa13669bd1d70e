//! Frequency responses (Fig. 7b, Fig. 8): one periodic steady state per grid frequency, each
//! starting from its neighbour's (continuation), by harmonic balance (the default, with one
//! workspace for the whole response) or shooting, and the resonance refined between grid
//! points by golden-section search on the amplitude, so the reported peak is not the largest
//! grid value. Each point is an orbit with its extremes, multipliers and margins to failure,
//! or a typed reason why there is none ([`crate::reasons`]): one failing point never aborts a
//! curve. With [`SteadyMethod::Tolerance`] each point is found to a requested relative error
//! by the cheapest method that meets it, and carries its estimate ([`tolerance`]).

use dea_dynamics::{DynamicsError, Model, RunStats, SolverOptions};
use dea_numerics::check;
use dea_numerics::roots::golden_section_max;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::films::SteadyFilms;
use crate::floquet::{Multiplier, is_stable, multipliers};
use crate::forcing::{SineDrive, SineForcing};
use crate::harmonic::{
    HarmonicOptions, HarmonicOrbit, HarmonicWorkspace, Harmonics, harmonic_balance_in,
};
use crate::margins::{OrbitMargins, orbit_margins};
pub use crate::reasons::{FailedPoint, SteadyFailure};
use crate::shooting::{PeriodicOrbit, ShootingOptions, periodic_orbit};

pub(crate) mod ladder;
pub mod tolerance;

pub use tolerance::{ChosenMethod, STEADY_TOLERANCE_FLOOR, SteadyAccuracy};
use tolerance::{Found, ToleranceSolver};

/// One point of a frequency response: a periodic orbit inside every limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ResponsePoint {
    /// The drive frequency, in Hz.
    pub frequency: f64,
    /// Half the peak-to-peak of D, in m.
    pub amplitude: f64,
    /// The mean of D, in m.
    pub mean: f64,
    /// Whether the orbit is stable.
    pub stable: bool,
    /// The largest D over the cycle, in m.
    pub max: f64,
    /// The smallest D over the cycle, in m.
    pub min: f64,
    /// The Floquet multipliers.
    pub multipliers: [Multiplier; 2],
    /// The smallest margin over the cycle to each limit, and where.
    pub margins: OrbitMargins,
    /// How the orbit met a requested tolerance ([`SteadyMethod::Tolerance`]): the method
    /// chosen and the error estimate. Absent for the other methods; in JSON its fields
    /// (`tolerance`, `chosen`, `error_estimate`) sit beside the point's.
    #[serde(flatten)]
    pub accuracy: Option<SteadyAccuracy>,
}

/// The resonance of a frequency response, refined between grid points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Resonance {
    /// The drive frequency of the peak, in Hz.
    pub frequency: f64,
    /// The peak amplitude, in m.
    pub amplitude: f64,
    /// Whether the peak lies inside the grid (false: the largest amplitude is at an end, and
    /// the end is reported).
    pub bracketed: bool,
}

/// A frequency response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyResponse {
    /// The grid frequencies with a steady state, in grid order.
    pub points: Vec<ResponsePoint>,
    /// The grid frequencies without one, in grid order, with why.
    pub failures: Vec<FailedPoint>,
    /// The resonance of the points with a steady state.
    pub resonance: Resonance,
    /// The total cost.
    pub stats: RunStats,
}

/// The method for periodic steady states.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteadyMethod {
    /// Shooting ([`crate::shooting::periodic_orbit`]): exact to the ODE tolerance, with Floquet multipliers.
    Shooting,
    /// Harmonic balance ([`crate::harmonic::harmonic_balance`]) with this many harmonics (1 to
    /// 256); the stability comes from one monodromy integration with
    /// [`ResponseOptions::stability_solver`], and a point where harmonic balance does not
    /// converge falls back to shooting.
    HarmonicBalance(Harmonics),
    /// A target relative error on each orbit's amplitude and mean, from
    /// [`STEADY_TOLERANCE_FLOOR`] to below 1: harmonic balance with the harmonics raised until
    /// its error estimate meets it, shooting where harmonic balance cannot
    /// ([`tolerance`]); each point reports the method chosen and its estimate.
    Tolerance(f64),
}

impl SteadyMethod {
    /// `shooting`, `harmonic-balance-H` or `tolerance`, as outputs name the method.
    #[must_use]
    pub fn label(&self) -> String {
        match self {
            Self::Shooting => "shooting".into(),
            Self::HarmonicBalance(h) => format!("harmonic-balance-{h}"),
            Self::Tolerance(_) => "tolerance".into(),
        }
    }
}

/// Options of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ResponseOptions {
    /// The steady-state method. The default, harmonic balance with 8 harmonics, is chosen from
    /// the measurements in docs/performance.md: on the paper's response it agrees with
    /// shooting to 1e-9 and is about four times faster.
    pub method: SteadyMethod,
    /// Shooting options (for shooting, the fallback and the stability check).
    pub shooting: ShootingOptions,
    /// The resonance is refined until its bracket is narrower than this fraction of its
    /// frequency, in (0, 1).
    pub resonance_tolerance: f64,
    /// The solver of the one monodromy integration that decides the stability of a
    /// harmonic-balance point. The default, rtol 1e-6 and atol 1e-12, decides stability
    /// whenever a multiplier's modulus is not within about 1e-6 of 1.
    pub stability_solver: SolverOptions,
}

impl ResponseOptions {
    /// Checks every option: the shooting options, the resonance tolerance in (0, 1) and the
    /// stability solver (a number of harmonics is checked where it is made).
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.shooting.validate()?;
        match self.method {
            SteadyMethod::Tolerance(t) => {
                tolerance::check_tolerance(t)?;
            }
            SteadyMethod::HarmonicBalance(_) | SteadyMethod::Shooting => {}
        }
        check::fraction("resonance_tolerance", self.resonance_tolerance)?;
        // The stability solver's errors name it, to tell them from the shooting solver's.
        self.stability_solver.validate().map_err(|e| match e {
            DynamicsError::InvalidParameter(p) => p.within("stability_solver").into(),
            other => AnalysisError::from(other),
        })?;
        Ok(())
    }
}

impl Default for ResponseOptions {
    fn default() -> Self {
        Self {
            method: SteadyMethod::HarmonicBalance(Harmonics::DEFAULT),
            shooting: ShootingOptions::default(),
            resonance_tolerance: 1e-7,
            stability_solver: SolverOptions {
                rtol: 1e-6,
                atol: 1e-12,
                ..ShootingOptions::default().solver
            },
        }
    }
}

/// Samples of a harmonic-balance cycle on which its margins are found: the smallest margin of
/// a smooth cycle is found to a relative error of about (π/256)² of its swing.
const MARGIN_SAMPLES: usize = 256;

/// One steady state, whichever method found it, with what continuation needs.
#[derive(Debug, Clone)]
struct Steady {
    point: ResponsePoint,
    start: [f64; 2],
    coefficients: Option<Vec<f64>>,
    stats: RunStats,
}

/// What a frequency response keeps between its points: the options and the method's state
/// (for harmonic balance the workspace built once for its number of harmonics; to a
/// tolerance, one per number of harmonics used).
struct Solver<'o> {
    options: &'o ResponseOptions,
    engine: Engine,
}

enum Engine {
    Shooting,
    Harmonic(HarmonicOptions, HarmonicWorkspace),
    Tolerance(ToleranceSolver),
}

impl<'o> Solver<'o> {
    fn new(options: &'o ResponseOptions) -> Result<Self, AnalysisError> {
        options.validate()?;
        let engine = match options.method {
            SteadyMethod::HarmonicBalance(h) => Engine::Harmonic(
                HarmonicOptions {
                    harmonics: h,
                    ..HarmonicOptions::default()
                },
                HarmonicWorkspace::new(h)?,
            ),
            SteadyMethod::Tolerance(t) => {
                Engine::Tolerance(ToleranceSolver::new(t, options.shooting)?)
            }
            SteadyMethod::Shooting => Engine::Shooting,
        };
        Ok(Self { options, engine })
    }

    /// The steady state at drive frequency f by the chosen method, from the nearest known
    /// state.
    fn steady<F: SteadyFilms>(
        &mut self,
        model: &Model<F>,
        drive: &SineDrive,
        f: f64,
        near: Option<&Steady>,
    ) -> Result<Steady, AnalysisError> {
        let forcing = drive.at(f)?;
        match &mut self.engine {
            Engine::Harmonic(hb_opts, ws) => {
                let guess = near.and_then(|n| n.coefficients.as_deref());
                if let Ok(o) = harmonic_balance_in(ws, model, &forcing, guess, hb_opts) {
                    return self.harmonic_point(model, &forcing, o, None);
                }
            }
            Engine::Tolerance(t) => {
                let near = near.and_then(|n| {
                    let c = n.coefficients.as_deref()?;
                    Some((c, n.start, n.point.amplitude))
                });
                return match t.steady(model, &forcing, near)? {
                    (Found::Harmonic(o), acc) => self.harmonic_point(model, &forcing, o, Some(acc)),
                    (Found::Shooting(o), acc) => Ok(shooting_point(o, Some(acc))),
                };
            }
            Engine::Shooting => {}
        }
        let o = periodic_orbit(
            model,
            &forcing,
            near.map(|n| n.start),
            &self.options.shooting,
        )?;
        Ok(shooting_point(o, None))
    }

    /// A harmonic-balance orbit as a response point, with its stability from one monodromy
    /// integration.
    fn harmonic_point<F: SteadyFilms>(
        &self,
        model: &Model<F>,
        forcing: &SineForcing,
        o: HarmonicOrbit,
        accuracy: Option<SteadyAccuracy>,
    ) -> Result<Steady, AnalysisError> {
        let map = F::flow_map(
            model,
            &forcing.to_drive(),
            o.start,
            o.period,
            &self.options.stability_solver,
        )?;
        let mut stats = map.stats;
        stats.force_evaluations += o.force_evaluations;
        let mu = multipliers(map.jacobian);
        let margins = harmonic_margins(model, forcing, &o)?;
        Ok(Steady {
            point: ResponsePoint {
                frequency: forcing.frequency(),
                amplitude: o.amplitude,
                mean: o.mean,
                stable: is_stable(&mu),
                max: o.max,
                min: o.min,
                multipliers: mu,
                margins,
                accuracy,
            },
            start: o.start,
            coefficients: Some(o.coefficients),
            stats,
        })
    }
}

/// A shooting orbit as a response point.
fn shooting_point(o: PeriodicOrbit, accuracy: Option<SteadyAccuracy>) -> Steady {
    Steady {
        point: ResponsePoint {
            frequency: o.frequency,
            amplitude: o.amplitude,
            mean: o.mean,
            stable: o.stable,
            max: o.max,
            min: o.min,
            multipliers: o.multipliers,
            margins: o.margins,
            accuracy,
        },
        start: o.start,
        coefficients: None,
        stats: o.stats,
    }
}

/// The margins to every limit of a harmonic-balance orbit, from its series on
/// [`MARGIN_SAMPLES`] samples of the period.
pub(crate) fn harmonic_margins<F: SteadyFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    o: &HarmonicOrbit,
) -> Result<OrbitMargins, AnalysisError> {
    #[allow(clippy::cast_precision_loss)]
    let time: Vec<f64> = (0..=MARGIN_SAMPLES)
        .map(|i| o.period * i as f64 / MARGIN_SAMPLES as f64)
        .collect();
    let position: Vec<f64> = time.iter().map(|&t| o.position_at(t)).collect();
    orbit_margins(model.films(), &forcing.to_drive(), &time, &position)
}

/// The amplitude of the steady state against drive frequency for Φdc + Φac sin(2πft) (`drive`)
/// over the grid `frequencies` (Hz, each > 0, increasing), with the model's damping law
/// (constant or ζ(f)), and the resonance refined between grid points.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{SineDrive, SineVoltages};
/// use dea_analysis::response::{frequency_response, ResponseOptions};
/// use dea_dynamics::{Damping, Model};
/// let model = Model::paper().with_damping(Damping::paper_eq12())?;
/// let f: Vec<f64> = (0..9).map(|i| 22.0 + 0.5 * f64::from(i)).collect();
/// let r = frequency_response(&model, &SineDrive::new(SineVoltages { bias: 0.0, amplitude: 2e3 })?, &f, &ResponseOptions::default())?;
/// assert!(r.resonance.bracketed);
/// assert!(r.resonance.frequency > 22.0 && r.resonance.frequency < 26.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn frequency_response<F: SteadyFilms>(
    model: &Model<F>,
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ResponseOptions,
) -> Result<FrequencyResponse, AnalysisError> {
    frequency_response_observed(model, drive, frequencies, options, &mut |_, _| {})
}

/// [`frequency_response`], calling `progress(done, total)` after each grid frequency.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{SineDrive, SineVoltages};
/// use dea_analysis::response::{frequency_response_observed, ResponseOptions};
/// use dea_dynamics::Model;
/// let mut calls = Vec::new();
/// let drive = SineDrive::new(SineVoltages { bias: 0.0, amplitude: 1e3 })?;
/// frequency_response_observed(&Model::paper(), &drive, &[10.0, 12.0, 14.0], &ResponseOptions::default(),
///     &mut |done, total| calls.push((done, total)))?;
/// assert_eq!(calls, [(1, 3), (2, 3), (3, 3)]);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn frequency_response_observed<F: SteadyFilms>(
    model: &Model<F>,
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ResponseOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<FrequencyResponse, AnalysisError> {
    check::increasing_positive("frequencies", frequencies)?;
    let mut solver = Solver::new(options)?;
    let mut stats = RunStats::default();
    let mut states: Vec<Steady> = Vec::with_capacity(frequencies.len());
    let mut failures = Vec::new();
    for (i, &f) in frequencies.iter().enumerate() {
        match solver.steady(model, drive, f, states.last()) {
            Ok(s) => {
                stats = stats + s.stats;
                match SteadyFailure::crossing(&s.point.margins, s.point.amplitude) {
                    Some(failure) => failures.push(FailedPoint {
                        frequency: f,
                        failure,
                    }),
                    None => states.push(s),
                }
            }
            Err(e) => match SteadyFailure::from_error(&e) {
                Some(failure) => failures.push(FailedPoint {
                    frequency: f,
                    failure,
                }),
                None => return Err(e),
            },
        }
        progress(i + 1, frequencies.len());
    }
    let Some(imax) = (0..states.len()).max_by(|&i, &j| {
        states[i]
            .point
            .amplitude
            .total_cmp(&states[j].point.amplitude)
    }) else {
        return Err(AnalysisError::NoSteadyState { failures });
    };
    let grid_peak = Resonance {
        frequency: states[imax].point.frequency,
        amplitude: states[imax].point.amplitude,
        bracketed: false,
    };
    let resonance = if imax == 0 || imax + 1 == states.len() {
        grid_peak
    } else {
        // A refinement that meets a frequency without a steady state keeps the grid's peak.
        match refine_peak(&mut solver, model, drive, &states[imax - 1..=imax + 1]) {
            Ok((f, amp, s)) => {
                stats = stats + s;
                Resonance {
                    frequency: f,
                    amplitude: amp,
                    bracketed: true,
                }
            }
            Err(e) if SteadyFailure::from_error(&e).is_some() => grid_peak,
            Err(e) => return Err(e),
        }
    };
    Ok(FrequencyResponse {
        points: states.iter().map(|s| s.point).collect(),
        failures,
        resonance,
        stats,
    })
}

/// Golden-section search for the largest amplitude between the outer two of three states, the
/// middle one having the largest amplitude; each evaluation starts from the nearest state
/// solved so far.
fn refine_peak<F: SteadyFilms>(
    solver: &mut Solver<'_>,
    model: &Model<F>,
    drive: &SineDrive,
    three: &[Steady],
) -> Result<(f64, f64, RunStats), AnalysisError> {
    let mut stats = RunStats::default();
    let mut known: Vec<Steady> = three.to_vec();
    let tolerance = solver.options.resonance_tolerance;
    let amplitude_at = |f: f64| -> Result<f64, AnalysisError> {
        let near = known.iter().min_by(|a, b| {
            (a.point.frequency - f)
                .abs()
                .total_cmp(&(b.point.frequency - f).abs())
        });
        let s = solver.steady(model, drive, f, near)?;
        stats = stats + s.stats;
        let amp = s.point.amplitude;
        known.push(s);
        Ok(amp)
    };
    let bracket = (three[0].point.frequency, three[2].point.frequency);
    let (f, amp) = golden_section_max(amplitude_at, bracket, tolerance)?;
    Ok((f, amp, stats))
}

/// Frequency responses of several models (a parameter study, Fig. 8) in parallel, one model
/// per task; each response is computed exactly as [`frequency_response`] would serially.
///
/// # Example
/// ```
/// use dea_analysis::forcing::{SineDrive, SineVoltages};
/// use dea_analysis::response::{frequency_response, frequency_responses, ResponseOptions};
/// use dea_dynamics::{Damping, Model};
/// let models = [Model::paper(), Model::paper().with_damping(Damping::Constant(1.0))?];
/// let (drive, f, o) = (SineDrive::new(SineVoltages { bias: 0.0, amplitude: 2e3 })?, [20.0, 24.0], ResponseOptions::default());
/// let rs = frequency_responses(&models, &drive, &f, &o);
/// assert_eq!(rs[1], frequency_response(&models[1], &drive, &f, &o));
/// // More damping, smaller amplitude.
/// let amplitude = |i: usize| rs[i].clone().map(|r| r.points[1].amplitude);
/// assert!(amplitude(1)? < amplitude(0)?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn frequency_responses<F: SteadyFilms + Sync>(
    models: &[Model<F>],
    drive: &SineDrive,
    frequencies: &[f64],
    options: &ResponseOptions,
) -> Vec<Result<FrequencyResponse, AnalysisError>> {
    models
        .par_iter()
        .map(|m| frequency_response(m, drive, frequencies, options))
        .collect()
}
