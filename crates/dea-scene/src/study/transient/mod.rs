//! `transient`: a run from rest at D0 (Fig. 6). Under a sine, also its Poincaré section, the
//! periodic orbit found by shooting and one sampled cycle of it; under a constant voltage,
//! the run alone. On a membrane scene (`actuator.shape = "membrane"`) the run alone under
//! either drive, its force from the membrane's surrogate (built to
//! `solver.surrogate_tolerance`, 1e-8 by default, on the travel and the drive's voltages),
//! which the summary names with its error; the section and the orbit are the cone's alone so
//! far.

use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::poincare::PoincareSection;
use dea_dynamics::{
    Circuit, CircuitTrajectory, Drive, Sampling, SimulationOptions, Trajectory, simulate,
};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::{bias, invalid, simulation, with_drive};
use super::limits::{MAX_SAMPLES, samples};
use super::membrane::Motion;
pub use super::membrane::SurrogateUsed;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::Answer;
use crate::charts::{ChartError, Charts, MM};
use crate::plot::{Mark, Series};
use crate::scene::{FilmShape, Scene};
use crate::tables::{Table, number};

mod circuit;
mod membrane;
mod periodic;

pub(crate) use circuit::{CIRCUIT_COLUMNS, circuit_summary, circuit_table};

use circuit::circuit_run;
use membrane::membrane_run;
use periodic::periodic_run;

/// Samples of the periodic orbit's one drawn cycle.
const CYCLE_SAMPLES: u32 = 200;


/// The keys of a `transient` study: the drive (the scene's where not given), and how long and
/// how finely to record it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Transient {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub periods: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_rate: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples_per_period: Option<usize>,
}

/// A transient: with a sine drive, the Poincaré section, the orbit and one sampled cycle.
#[derive(Debug, Clone)]
pub enum TransientRun {
    /// A sine drive: the section (its transient included) and one period of the orbit.
    Periodic {
        /// The transient, its section and the fixed point.
        section: Box<PoincareSection>,
        /// One period of the orbit, 200 intervals.
        cycle: Trajectory,
    },
    /// A constant drive: the transient.
    Plain(Trajectory),
    /// Either drive through a driving circuit: the transient with the film's voltage, the
    /// source's current and the energy balance.
    Circuit(Box<CircuitTrajectory>),
}

/// A transient from rest at D0.
#[derive(Debug, Clone)]
pub struct TransientOutcome {
    /// D0, in m.
    pub reference_position: f64,
    /// Φdc, in V.
    pub bias: f64,
    /// Φac, in V.
    pub amplitude: f64,
    /// f, in Hz, of a sine drive.
    pub frequency: Option<f64>,
    /// The run.
    pub run: TransientRun,
    /// On a membrane scene, the surrogate the force came from.
    pub surrogate: Option<SurrogateUsed>,
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Timing {
    Periodic {
        frequency: f64,
        periods: usize,
        samples_per_period: usize,
    },
    Plain {
        duration: f64,
        sample_rate: f64,
    },
}

/// A transient, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    motion: Motion,
    /// The scene's driving circuit: the run alone, with the film's voltage as a state.
    circuit: Option<Circuit>,
    bias: f64,
    amplitude: f64,
    timing: Timing,
    simulation: SimulationOptions,
}

impl Transient {
    /// Under a constant voltage: `duration` and `sample_rate`.
    fn plain(&self) -> Result<Timing, SceneError> {
        let (Some(duration), Some(rate)) = (self.duration, self.sample_rate) else {
            return Err(SceneError::missing(
                "duration",
                "a transient under a constant voltage needs duration and sample_rate",
            ));
        };
        let duration = dea_numerics::check::positive("duration", duration).map_err(invalid)?;
        let rate = dea_numerics::check::positive("sample_rate", rate).map_err(invalid)?;
        samples(duration * rate, "sample_rate")?;
        Ok(Timing::Plain {
            duration,
            sample_rate: rate,
        })
    }

    /// Under a sine of `s`'s drive: `duration` or `periods`, and `sample_rate` or
    /// `samples_per_period`, in whole forcing periods.
    fn periodic(&self, s: &Scene, amplitude: f64) -> Result<Timing, SceneError> {
        let frequency = s.drive.and_then(|d| d.frequency).ok_or_else(|| {
            SceneError::missing(
                "frequency",
                "a sine transient needs its frequency (or [drive] frequency)",
            )
        })?;
        let period = SineForcing::new(Sine {
            bias: bias(s),
            amplitude,
            frequency,
        })
        .map_err(invalid)?
        .period();
        one_of(self.duration.is_some(), self.periods.is_some(), "duration periods")?;
        one_of(
            self.sample_rate.is_some(),
            self.samples_per_period.is_some(),
            "sample_rate samples_per_period",
        )?;
        let periods = match (self.periods, self.duration) {
            (Some(n), _) => dea_numerics::check::at_least_one("periods", n).map_err(invalid)?,
            (None, Some(d)) => whole(d / period, "duration")?,
            (None, None) => 0,
        };
        let spp = match (self.samples_per_period, self.sample_rate) {
            (Some(n), _) => {
                dea_numerics::check::at_least_one("samples_per_period", n).map_err(invalid)?
            }
            (None, Some(r)) => whole(r * period, "sample_rate")?,
            (None, None) => 0,
        };
        #[allow(clippy::cast_precision_loss)]
        samples((periods * spp) as f64, "samples_per_period")?;
        Ok(Timing::Periodic {
            frequency,
            periods,
            samples_per_period: spp,
        })
    }
}

impl Plan {
    /// The plan's drive (a sine, or its bias alone under a constant voltage) and its samples.
    fn drive_and_sampling(&self) -> Result<(Drive, Sampling), dea_analysis::AnalysisError> {
        Ok(match self.timing {
            Timing::Periodic {
                frequency,
                periods,
                samples_per_period,
            } => {
                let forcing = SineForcing::new(Sine {
                    bias: self.bias,
                    amplitude: self.amplitude,
                    frequency,
                })?;
                #[allow(clippy::cast_precision_loss)]
                let (n, per) = ((periods * samples_per_period) as f64, samples_per_period as f64);
                let period = forcing.period();
                (
                    forcing.to_drive(),
                    Sampling::Rate {
                        rate: per / period,
                        duration: period * n / per,
                    },
                )
            }
            Timing::Plain {
                duration,
                sample_rate,
            } => (
                Drive::Constant { voltage: self.bias },
                Sampling::Rate {
                    rate: sample_rate,
                    duration,
                },
            ),
        })
    }
}

/// Exactly one of two keys (`keys`, the first named in the error) is given.
fn one_of(a: bool, b: bool, keys: &str) -> Result<(), SceneError> {
    if a == b {
        Err(SceneError::invalid(
            keys.split(' ').next().unwrap_or(keys),
            if a { "both given" } else { "neither given" },
            format!("exactly one of {keys}"),
        ))
    } else {
        Ok(())
    }
}

/// `x` rounded to a whole count of at least one, named `key`.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn whole(x: f64, key: &'static str) -> Result<usize, SceneError> {
    let n = dea_numerics::check::positive(key, x)
        .map_err(invalid)?
        .round();
    #[allow(clippy::cast_precision_loss)]
    if n < 1.0 || n > MAX_SAMPLES as f64 {
        return Err(SceneError::invalid(
            key,
            x,
            "enough for at least one whole forcing period (or sample a period)",
        ));
    }
    Ok(n as usize)
}

impl Kind for Transient {
    type Plan = Plan;
    type Outcome = TransientOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let s = with_drive(
            scene,
            [
                ("bias", self.bias),
                ("amplitude", self.amplitude),
                ("frequency", self.frequency),
            ],
        )?;
        let circuit = s.circuit()?;
        let motion = match circuit {
            Some(_) => Motion::Cone(Box::new(s.circuit_model()?.0)),
            None => Motion::of(&s)?,
        };
        let amplitude = s.drive.and_then(|d| d.amplitude).unwrap_or(0.0);
        let timing = if amplitude == 0.0 {
            self.plain()?
        } else {
            self.periodic(&s, amplitude)?
        };
        Ok(Plan {
            bias: bias(&s),
            amplitude,
            motion,
            circuit,
            timing,
            simulation: simulation(&s)?,
        })
    }

    fn size(_: &Plan) -> usize {
        1
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<TransientOutcome> {
        let (run, surrogate, reference_position) = match (&plan.motion, plan.circuit) {
            (Motion::Cone(model), Some(circuit)) => (
                circuit_run(plan, model, &circuit)?,
                None,
                model.actuator().reference_position(),
            ),
            (Motion::Membrane(motion), _) => {
                let (run, used, d0) = membrane_run(plan, motion)?;
                (run, Some(used), d0)
            }
            (Motion::Cone(model), None) => {
                let run = match plan.timing {
                    Timing::Periodic {
                        frequency,
                        periods,
                        samples_per_period,
                    } => periodic_run(plan, model, frequency, periods, samples_per_period)?,
                    Timing::Plain {
                        duration,
                        sample_rate,
                    } => {
                        let t = simulate(
                            model,
                            &Drive::Constant { voltage: plan.bias },
                            &Sampling::Rate {
                                rate: sample_rate,
                                duration,
                            },
                            &plan.simulation,
                        )?;
                        if let Some(ev) = t.event {
                            return Err(dea_analysis::AnalysisError::TransientStopped(ev).into());
                        }
                        TransientRun::Plain(t)
                    }
                };
                (run, None, model.actuator().reference_position())
            }
        };
        tick(1);
        Ok(TransientOutcome {
            reference_position,
            bias: plan.bias,
            amplitude: plan.amplitude,
            frequency: match plan.timing {
                Timing::Periodic { frequency, .. } => Some(frequency),
                Timing::Plain { .. } => None,
            },
            run,
            surrogate,
        })
    }

    fn tables(outcome: &TransientOutcome, name: &str) -> Vec<Table> {
        let d0 = outcome.reference_position;
        let header = ["time", "displacement", "velocity"];
        let trajectory = |n: String, t: &Trajectory| {
            let mut table = Table::new(n, &header);
            for ((t, d), v) in t.time.iter().zip(&t.position).zip(&t.velocity) {
                table
                    .rows
                    .push(vec![number(*t), number(d - d0), number(*v)]);
            }
            table
        };
        match &outcome.run {
            TransientRun::Plain(t) => vec![trajectory(name.to_string(), t)],
            TransientRun::Circuit(run) => vec![circuit_table(name, run, d0)],
            TransientRun::Periodic { section, cycle } => {
                let mut s = Table::new(
                    format!("{name}_section"),
                    &["period", "displacement", "velocity"],
                );
                for (k, [d, v]) in section.section.iter().enumerate() {
                    s.rows.push(vec![k.to_string(), number(d - d0), number(*v)]);
                }
                vec![
                    trajectory(name.to_string(), &section.transient),
                    s,
                    trajectory(format!("{name}_cycle"), cycle),
                ]
            }
        }
    }

    fn charts(outcome: &TransientOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let d0 = outcome.reference_position;
        let (transient, cycle, section) = match &outcome.run {
            TransientRun::Plain(t) => (t, None, None),
            TransientRun::Circuit(run) => (&run.motion, None, None),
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
        charts.add(
            "",
            format!("{name}: displacement"),
            "time (s)",
            "displacement D - D0 (mm)",
            vec![Series::line("transient from rest", time)],
        )?;
        let phase = |t: &Trajectory| -> Vec<(f64, f64)> {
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
        charts.add(
            "_phase",
            format!("{name}: phase portrait"),
            "displacement (mm)",
            "velocity (mm/s)",
            s,
        )?;
        if let TransientRun::Circuit(run) = &outcome.run {
            circuit::circuit_charts(run, charts)?;
        }
        if let Some(p) = section {
            let pts = p
                .section
                .iter()
                .map(|[d, v]| ((d - d0) * MM, v * MM))
                .collect();
            let fixed = vec![((p.orbit.start[0] - d0) * MM, p.orbit.start[1] * MM)];
            charts.add(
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
        Ok(())
    }

    fn summary(outcome: &TransientOutcome) -> Value {
        let d0 = outcome.reference_position;
        let orbit = match &outcome.run {
            TransientRun::Periodic { section, .. } => {
                let o = &section.orbit;
                json!({
                    "period": o.period, "amplitude": o.amplitude,
                    "mean": o.mean - d0,
                    "multipliers": o.multipliers.iter().map(|m| json!({"re": m.re, "im": m.im})).collect::<Vec<_>>(),
                    "stable": o.stable, "crosses_failure": o.crosses_failure,
                })
            }
            TransientRun::Plain(t) => json!({
                "final_displacement": t.position.last().map(|d| d - d0),
            }),
            TransientRun::Circuit(run) => json!({
                "final_displacement": run.motion.position.last().map(|d| d - d0),
            }),
        };
        let mut v = json!({ "bias": outcome.bias, "amplitude": outcome.amplitude,
                "frequency": outcome.frequency, "orbit": orbit });
        if let Some(s) = outcome.surrogate {
            s.add_to(&mut v);
        }
        if let TransientRun::Circuit(run) = &outcome.run {
            v["circuit"] = circuit_summary(run);
        }
        v
    }
}
