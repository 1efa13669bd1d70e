//! `characterisation`: the actuator's standard figures (issue 34). Along the static curve at
//! `voltages`: the capacitance, charge, blocked force, self-sensing sensitivity and the
//! force–stroke line at each voltage; with an `amplitude` and a `frequency` (and a `bias`),
//! the cycle's energy, power, current and the motion's harmonic distortion. Either film
//! shape: a membrane's capacitance from its meridian, its cycle on its surrogate's orbit.
//! With a `[circuit]` (the cone's films): the corner frequency, the cycle on the orbit through
//! the circuit and the roll-off about the corner (the private `circuit` module).

mod circuit;

pub use circuit::CircuitFigures;
pub(crate) use circuit::{circuit_cycle_json, circuit_json};
use circuit::{circuit_cycle, circuit_figures, roll_off_table};

use dea_analysis::characterise::{
    Cycle, StaticOptions, StaticPoint, cycle as cycle_of, static_characterisation,
};
use dea_analysis::forcing::{Sine, SineForcing};
use dea_analysis::harmonic::HarmonicOptions;
use dea_analysis::AnalysisError;
use dea_dynamics::membrane::MembraneActuator;
use dea_analysis::circuit::CircuitOrbit;
use dea_dynamics::{Actuator, Circuit, Model};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::drive::invalid;
use super::limits::values;
use super::membrane::MembraneMotion;
use super::{Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, PointError};
use crate::charts::{ChartError, Charts, KV, MM, ok_points};
use crate::plot::Series;
use crate::scene::{FilmShape, Scene};
use crate::summary::{count_err, failed};
use crate::tables::{Table, number, point_rows};
use crate::values::Values;

/// The keys of a `characterisation` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Characterisation {
    /// The static curve's voltages, in V.
    pub voltages: Values,
    /// δC, the capacitance noise the position resolution is for, in F (1 pF by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capacitance_noise: Option<f64>,
    /// Φac of the cycle, in V: with `frequency`, the cycle's figures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// f of the cycle, in Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    /// Φdc of the cycle, in V (0 by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias: Option<f64>,
}

/// A characterisation: the static points and, where a drive was given, the cycle.
#[derive(Debug, Clone)]
pub struct CharacterisationOutcome {
    /// Each voltage (V) with its point.
    pub points: Vec<(f64, Answer<StaticPoint>)>,
    /// The capacitance noise the resolution is for, in F.
    pub capacitance_noise: f64,
    /// The cycle under the drive, if one was asked for.
    pub cycle: Option<Result<CycleFigures, AnalysisError>>,
    /// With a circuit: its corner frequency and the roll-off.
    pub circuit: Option<Result<CircuitFigures, AnalysisError>>,
}

/// A cycle's figures: with the film at the drive's voltage (by harmonic balance), or through
/// a circuit (by shooting).
#[derive(Debug, Clone)]
pub enum CycleFigures {
    /// The film at the drive's voltage.
    Direct(Box<Cycle>),
    /// Through the scene's circuit.
    Circuit(Box<CircuitOrbit>),
}

impl CycleFigures {
    /// The cycle with the film at the drive's voltage, if it is one.
    #[must_use]
    pub fn direct(&self) -> Option<&Cycle> {
        match self {
            Self::Direct(c) => Some(c),
            Self::Circuit(_) => None,
        }
    }
}

/// A characterisation, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    films: Characterised,
    voltages: Vec<f64>,
    options: StaticOptions,
    forcing: Option<SineForcing>,
}

/// The static options with the capacitance noise asked for (1 pF by default), checked by
/// its name.
pub(crate) fn static_options(
    capacitance_noise: Option<f64>,
) -> Result<StaticOptions, dea_analysis::AnalysisError> {
    let mut options = StaticOptions::default();
    if let Some(n) = capacitance_noise {
        options.capacitance_noise = n;
    }
    options.validate()?;
    Ok(options)
}

/// A scene's films as the characterisation asks them, of either shape: the static films
/// (the cone's closed forms, the membrane's solves) and, for a cycle, the model of the motion
/// (a membrane's with its surrogate, built when the cycle is run).
#[derive(Debug, Clone)]
pub(crate) enum Characterised {
    /// The paper's cones.
    Cone(Box<Actuator>, Option<Box<Model>>),
    /// The paper's cones through a circuit.
    Circuit(Box<Actuator>, Option<Box<Model>>, Circuit),
    /// The membranes.
    Membrane(Box<MembraneActuator>, Option<MembraneMotion>),
}

impl Characterised {
    /// The scene's, with the model of its motion where a cycle is asked for (`cycle`), each
    /// refused by its key.
    pub(crate) fn of(scene: &Scene, cycle: bool) -> Result<Self, SceneError> {
        if let Some(circuit) = scene.circuit()? {
            return Ok(Characterised::Circuit(
                Box::new(scene.actuator()?),
                cycle
                    .then(|| scene.circuit_model().map(|(m, _)| Box::new(m)))
                    .transpose()?,
                circuit,
            ));
        }
        Ok(match scene.shape() {
            FilmShape::Cone => Characterised::Cone(
                Box::new(scene.actuator()?),
                cycle.then(|| scene.model().map(Box::new)).transpose()?,
            ),
            FilmShape::Membrane => Characterised::Membrane(
                Box::new(scene.membrane_actuator()?),
                cycle.then(|| MembraneMotion::of(scene)).transpose()?,
            ),
        })
    }

    /// The static figures at each voltage, and the cycle under `forcing` if one is asked for.
    pub(crate) fn characterise(
        &self,
        voltages: &[f64],
        options: &StaticOptions,
        forcing: Option<&SineForcing>,
    ) -> Result<CharacterisationOutcome, AnalysisError> {
        let hb = HarmonicOptions::default();
        let direct = |c: Cycle| CycleFigures::Direct(Box::new(c));
        let mut circuit = None;
        let (points, cycle) = match self {
            Characterised::Cone(a, model) => (
                static_characterisation(a.as_ref(), voltages, options)?,
                model
                    .as_ref()
                    .zip(forcing)
                    .map(|(m, f)| cycle_of(m.as_ref(), f, &hb).map(direct)),
            ),
            Characterised::Circuit(a, model, c) => {
                let motion = model.as_deref().zip(forcing);
                circuit = Some(circuit_figures(a, c, motion));
                (
                    static_characterisation(a.as_ref(), voltages, options)?,
                    motion.map(|(m, f)| {
                        circuit_cycle(m, c, f).map(|o| CycleFigures::Circuit(Box::new(o)))
                    }),
                )
            }
            Characterised::Membrane(a, motion) => (
                static_characterisation(a.as_ref(), voltages, options)?,
                motion.as_ref().zip(forcing).map(|(m, f)| {
                    let (model, _) = m.steady_model(f.bias().abs() + f.amplitude().abs())?;
                    cycle_of(&model, f, &hb).map(direct)
                }),
            ),
        };
        Ok(CharacterisationOutcome {
            points: points
                .into_iter()
                .zip(voltages)
                .map(|(p, &v)| (v, p.map_err(PointError::from)))
                .collect(),
            capacitance_noise: options.capacitance_noise,
            cycle,
            circuit,
        })
    }
}

/// A static point's JSON: the contract's fields and the self-sensing ones.
pub(crate) fn point_json(p: &StaticPoint) -> Value {
    json!({
        "voltage": p.voltage, "position": p.position, "displacement": p.displacement,
        "capacitance": p.capacitance, "charge": p.charge, "blocked_force": p.blocked_force,
        "capacitance_slope": p.capacitance_slope, "position_resolution": p.position_resolution,
        "force_stroke": p.force_stroke,
    })
}

/// A cycle's JSON: the contract's fields, with what the distortion is taken over.
pub(crate) fn cycle_json(c: &CycleFigures) -> Value {
    match c {
        CycleFigures::Direct(c) => direct_cycle_json(c),
        CycleFigures::Circuit(o) => circuit_cycle_json(o),
    }
}

/// What a cycle's distortion is taken over, for its drive frequency and the fundamental.
pub(crate) fn thd_over(frequency: f64, fundamental: f64) -> &'static str {
    if (fundamental - frequency).abs() <= 1e-12 * frequency {
        "harmonics of f (a biased drive)"
    } else {
        "harmonics of 2f (no bias: the force goes with the voltage squared)"
    }
}

fn direct_cycle_json(c: &Cycle) -> Value {
    json!({
        "frequency": c.frequency,
        "electrical_energy": c.electrical_energy,
        "average_power": c.average_power,
        "peak_current": c.peak_current,
        "rms_current": c.rms_current,
        "power_factor": c.power_factor,
        "damping_loss": c.damping_loss,
        "thd": c.thd,
        "thd_fundamental": c.distortion_fundamental,
        "thd_over": thd_over(c.frequency, c.distortion_fundamental),
        "amplitude": c.orbit.amplitude,
        "mean": c.orbit.mean,
    })
}

impl Kind for Characterisation {
    type Plan = Plan;
    type Outcome = CharacterisationOutcome;
    const SHAPES: &'static [FilmShape] = &[FilmShape::Cone, FilmShape::Membrane];

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let voltages = values(&self.voltages, "voltages")?;
        let options = static_options(self.capacitance_noise).map_err(invalid)?;
        let why = "a characterisation's cycle needs both amplitude and frequency";
        let forcing = match (self.amplitude, self.frequency) {
            (Some(amplitude), Some(frequency)) => Some(
                SineForcing::new(Sine {
                    bias: self.bias.unwrap_or(0.0),
                    amplitude,
                    frequency,
                })
                .map_err(invalid)?,
            ),
            (None, None) if self.bias.is_none() => None,
            (Some(_), None) => return Err(SceneError::missing("frequency", why)),
            (None, _) => return Err(SceneError::missing("amplitude", why)),
        };
        Ok(Plan {
            films: Characterised::of(scene, forcing.is_some())?,
            voltages,
            options,
            forcing,
        })
    }

    fn size(plan: &Plan) -> usize {
        plan.voltages.len() + usize::from(plan.forcing.is_some())
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<CharacterisationOutcome> {
        let out = plan
            .films
            .characterise(&plan.voltages, &plan.options, plan.forcing.as_ref())?;
        tick(Self::size(plan));
        Ok(out)
    }

    fn tables(outcome: &CharacterisationOutcome, name: &str) -> Vec<Table> {
        let mut t = Table::new(
            name,
            &[
                "voltage",
                "position",
                "displacement",
                "capacitance",
                "charge",
                "blocked_force",
                "capacitance_slope",
                "position_resolution",
                "status",
            ],
        );
        point_rows(&mut t, &outcome.points, 7, |p| {
            vec![
                number(p.position),
                number(p.displacement),
                number(p.capacitance),
                number(p.charge),
                number(p.blocked_force),
                number(p.capacitance_slope),
                number(p.position_resolution),
            ]
        });
        let mut lines = Table::new(
            format!("{name}_force_stroke"),
            &["voltage", "displacement", "force"],
        );
        for (v, p) in &outcome.points {
            if let Ok(p) = p {
                for [d, f] in &p.force_stroke {
                    lines.rows.push(vec![number(*v), number(*d), number(*f)]);
                }
            }
        }
        let mut out = vec![t, lines];
        if let Some(Ok(c)) = &outcome.circuit
            && !c.roll_off.is_empty()
        {
            out.push(roll_off_table(&format!("{name}_roll_off"), c));
        }
        out
    }

    fn charts(
        outcome: &CharacterisationOutcome,
        charts: &mut Charts<'_>,
    ) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        charts.add(
            "",
            format!("{name}: capacitance"),
            "voltage (kV)",
            "capacitance (nF)",
            vec![Series::line(
                "C at the equilibrium",
                ok_points(&outcome.points, |v, p| (v * KV, p.capacitance * 1e9)),
            )],
        )?;
        let lines: Vec<Series> = outcome
            .points
            .iter()
            .filter_map(|(v, p)| p.as_ref().ok().map(|p| (v, p)))
            .filter(|(v, _)| **v != 0.0)
            .map(|(v, p)| {
                Series::line(
                    format!("{} kV", v * KV),
                    p.force_stroke.iter().map(|[d, f]| (d * MM, f * 1e3)).collect(),
                )
            })
            .collect();
        charts.add(
            "_force_stroke",
            format!("{name}: force against stroke"),
            "stroke D − D0 (mm)",
            "force (mN)",
            lines,
        )
    }

    fn summary(outcome: &CharacterisationOutcome) -> Value {
        let (bad, n) = count_err(outcome.points.iter().map(|p| &p.1));
        let mut v = json!({
            "capacitance_noise": outcome.capacitance_noise,
            "static": {
                "points": outcome.points.iter().map(|(v, p)| match p {
                    Ok(p) => point_json(p),
                    Err(e) => json!({ "voltage": v, "error": e.to_string() }),
                }).collect::<Vec<_>>(),
                "count": failed(bad, n),
            },
        });
        if let Some(c) = &outcome.cycle {
            v["cycle"] = match c {
                Ok(c) => cycle_json(c),
                Err(e) => json!({ "error": e.to_string() }),
            };
        }
        if let Some(c) = &outcome.circuit {
            v["circuit"] = match c {
                Ok(c) => circuit_json(c),
                Err(e) => json!({ "error": e.to_string() }),
            };
        }
        v
    }
}
