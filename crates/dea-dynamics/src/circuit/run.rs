//! A transient with a circuit ([`simulate_circuit`]): the motion, the film's voltage, the
//! source's current and the charge at each sample, the current limit's switches, and the
//! energy balance over the run.

use serde::{Deserialize, Serialize};

use crate::circuit::system::{CircuitField, STATES};
use crate::circuit::{Circuit, CurrentMode, ElectricalFilms, VOLTAGE_UNIT, check_solver};
use crate::events::ROOTS;
use crate::ode::own::integrate_own;
use crate::ode::{check_run, initial_state};
use crate::system::{ForceField, System};
use crate::{DynamicsError, Event, Model, RunStats, Sampling, SimulationOptions, Trajectory};
use dea_numerics::ParameterError;
use dea_ode::End;

/// The most switches of the current limit a run may make before it is refused as chattering.
pub const MAX_SWITCHES: usize = 100_000;

/// A sampled run with a circuit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CircuitTrajectory {
    /// The block's motion, the event that stopped the run, if any, and its cost.
    #[serde(flatten)]
    pub motion: Trajectory,
    /// The film's voltage v at each sample, in V.
    pub film_voltage: Vec<f64>,
    /// The source's voltage Φs at each sample, in V (the drive's).
    pub source_voltage: Vec<f64>,
    /// The source's current i at each sample, in A.
    pub current: Vec<f64>,
    /// The film's charge Q = C v at each sample, in C.
    pub charge: Vec<f64>,
    /// Where the source's current reached its limit or left it.
    pub switches: Vec<Switch>,
    /// The energies over the run.
    pub energy: EnergyBalance,
}

/// A switch of the source's current: the mode entered, and when.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Switch {
    /// When, in s.
    pub time: f64,
    /// The mode entered.
    pub mode: CurrentMode,
}

/// The energies of a run from its start to its end, in J: what the source delivered, where it
/// went, and what is left unaccounted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnergyBalance {
    /// ∫ Φ_out i dt, with Φ_out = v + i Rs the source's terminal voltage (Φs while its
    /// current is free).
    pub delivered: f64,
    /// The change of ½ C v², the electrostatic energy in the film.
    pub electrostatic: f64,
    /// The change of the mechanical energy: the block's kinetic energy and the films'
    /// elastic energy.
    pub mechanical: f64,
    /// ∫ ζ Ḋ² dt.
    pub damping_loss: f64,
    /// ∫ i² Rs dt.
    pub series_loss: f64,
    /// ∫ v²/Rl dt.
    pub leakage_loss: f64,
    /// delivered − (electrostatic + mechanical + the losses): zero up to the solver's
    /// tolerance.
    pub residual: f64,
}

/// A run of `model` under the source `drive` through `circuit`, sampled at `sampling`, from
/// the film discharged (v = 0) and the block at `options.initial` (rest at D0 by default).
/// The energies are integrated with the motion, so their balance
/// ([`EnergyBalance::residual`]) closes to the solver's tolerance.
///
/// # Errors
/// As [`crate::simulate`]; the circuit's values out of range
/// ([`DynamicsError::Circuit`]); a method other than DOP853, BDF or auto
/// ([`DynamicsError::CircuitMethod`]); a current limit that switched more than
/// [`MAX_SWITCHES`] times.
pub fn simulate_circuit<F: ElectricalFilms + Clone>(
    model: &Model<F>,
    circuit: &Circuit,
    drive: &crate::Drive,
    sampling: &Sampling,
    options: &SimulationOptions,
) -> Result<CircuitTrajectory, DynamicsError> {
    let [d, v] = initial_state(model, options.initial)?;
    simulate_circuit_from(model, circuit, drive, [d, v, 0.0], sampling, options)
}

/// [`simulate_circuit`] from the state `start` = (D, Ḋ, v) at t = 0 (in m, m/s and V; a
/// periodic orbit's start, for one), whatever `options.initial` says.
///
/// # Errors
/// As [`simulate_circuit`]; a start that is not finite or where the films cannot be evaluated.
pub fn simulate_circuit_from<F: ElectricalFilms + Clone>(
    model: &Model<F>,
    circuit: &Circuit,
    drive: &crate::Drive,
    start: [f64; 3],
    sampling: &Sampling,
    options: &SimulationOptions,
) -> Result<CircuitTrajectory, DynamicsError> {
    circuit.validate()?;
    check_solver(options.solver.method)?;
    let times = sampling.times()?;
    let t_end = times.last().copied().unwrap_or(0.0);
    let [d_start, v_start] = initial_state(model, Some([start[0], start[1]]))?;
    dea_numerics::check::finite("initial film voltage", start[2])?;
    check_run(model, drive, &options.solver, 0.0, t_end)?;
    let films = model.films();
    let field = ForceField::new(model, drive);
    let origin = field.origin;
    let energy_unit = films.capacitance_at(origin, 0.0)?.capacitance * VOLTAGE_UNIT * VOLTAGE_UNIT;
    let x0 = {
        let mut x = [0.0; STATES];
        x[0] = d_start - origin;
        x[1] = v_start;
        x[2] = start[2] / VOLTAGE_UNIT;
        x
    };
    let limit = circuit.current_limit;
    let free = (drive.voltage(0.0) - start[2]) / circuit.series_resistance;
    let mut mode = CurrentMode::at(free, limit);
    let mut out = Recorder::new(times.len());
    let mut next = 0;
    let mut x = x0;
    let mut t = 0.0;
    let mut counted = RunStats::default();
    let mut switches = Vec::new();
    let mut event = None;
    let sys = |mode| CircuitField {
        field: &field,
        circuit,
        mode,
        energy_unit,
    };
    out.record(&sys(mode), 0.0, &x0)?;
    next += 1;
    if let Some(ev) = event_at_start(&sys(mode), options, &x0) {
        event = Some(ev);
    }
    while event.is_none() && t < t_end {
        let s = sys(mode);
        let mut failure = None;
        let (end, stats) = integrate_own(
            &s,
            options,
            x,
            t,
            t_end,
            &mut |upto, interp: &mut dyn FnMut(f64) -> [f64; STATES]| {
                while next < times.len() && times[next] <= upto {
                    let tk = times[next];
                    if let Err(e) = out.record(&s, tk, &interp(tk)) {
                        failure.get_or_insert(e);
                    }
                    next += 1;
                }
            },
        )?;
        if let Some(e) = failure {
            return Err(e);
        }
        counted = counted + stats;
        counted.force_evaluations = stats.force_evaluations;
        counted.jacobian_evaluations = stats.jacobian_evaluations;
        match end {
            End::Root { time, index, state } if index < ROOTS.len() => {
                event = Some(Event {
                    kind: ROOTS[index],
                    time,
                    position: origin + state[0],
                    velocity: state[1],
                    voltage: state[2] * VOLTAGE_UNIT,
                });
                out.last = state;
            }
            End::Root { time, state, .. } => {
                mode = match mode {
                    CurrentMode::Free
                        if s.free_current(drive.voltage(time), state[2] * VOLTAGE_UNIT) > 0.0 =>
                    {
                        CurrentMode::Charging
                    }
                    CurrentMode::Free => CurrentMode::Discharging,
                    _ => CurrentMode::Free,
                };
                switches.push(Switch { time, mode });
                if switches.len() > MAX_SWITCHES {
                    return Err(DynamicsError::CircuitChatter {
                        switches: MAX_SWITCHES,
                        time,
                    });
                }
                (t, x) = (time, state);
            }
            _ => t = t_end,
        }
    }
    let energy = out.balance(model, &x0, energy_unit)?;
    Ok(CircuitTrajectory {
        motion: Trajectory {
            time: out.time,
            position: out.position,
            velocity: out.velocity,
            event,
            stats: counted,
        },
        film_voltage: out.film_voltage,
        source_voltage: out.source_voltage,
        current: out.current,
        charge: out.charge,
        switches,
        energy,
    })
}

/// An event of `crate::events::ROOTS` that already holds at the start.
fn event_at_start<F: ElectricalFilms + ?Sized>(
    sys: &CircuitField<'_, '_, F>,
    options: &SimulationOptions,
    x0: &[f64; STATES],
) -> Option<Event> {
    let mut g = [0.0; ROOTS.len()];
    sys.roots(x0, 0.0, options.events, &mut g);
    g.iter().position(|&v| v <= 0.0).map(|i| Event {
        kind: ROOTS[i],
        time: 0.0,
        position: sys.field.origin + x0[0],
        velocity: x0[1],
        voltage: x0[2] * VOLTAGE_UNIT,
    })
}

/// The samples as they are recorded, and the last state.
struct Recorder {
    time: Vec<f64>,
    position: Vec<f64>,
    velocity: Vec<f64>,
    film_voltage: Vec<f64>,
    source_voltage: Vec<f64>,
    current: Vec<f64>,
    charge: Vec<f64>,
    last: [f64; STATES],
}

impl Recorder {
    fn new(capacity: usize) -> Self {
        let v = || Vec::with_capacity(capacity);
        Self {
            time: v(),
            position: v(),
            velocity: v(),
            film_voltage: v(),
            source_voltage: v(),
            current: v(),
            charge: v(),
            last: [0.0; STATES],
        }
    }

    fn record<F: ElectricalFilms + ?Sized>(
        &mut self,
        sys: &CircuitField<'_, '_, F>,
        t: f64,
        x: &[f64; STATES],
    ) -> Result<(), DynamicsError> {
        let Some(e) = sys.electrical(x, t) else {
            return Err(sys.field.failure.take().unwrap_or_else(|| {
                ParameterError::new(
                    "film voltage",
                    x[2] * VOLTAGE_UNIT,
                    "a state where the capacitance can be evaluated",
                )
                .into()
            }));
        };
        self.time.push(t);
        self.position.push(sys.field.origin + x[0]);
        self.velocity.push(x[1]);
        self.film_voltage.push(e.voltage);
        self.source_voltage.push(e.source);
        self.current.push(e.current);
        self.charge.push(e.capacitance.capacitance * e.voltage);
        self.last = *x;
        Ok(())
    }

    /// The energy balance from the state `x0` to the last.
    fn balance<F: ElectricalFilms + Clone>(
        &self,
        model: &Model<F>,
        x0: &[f64; STATES],
        unit: f64,
    ) -> Result<EnergyBalance, DynamicsError> {
        let films = model.films();
        let origin = films.reference_position();
        let split = |x: &[f64; STATES]| -> Result<(f64, f64), DynamicsError> {
            let (d, v) = (origin + x[0], x[2] * VOLTAGE_UNIT);
            let electrostatic = 0.5 * films.capacitance_at(d, v)?.capacitance * v * v;
            let kinetic = 0.5 * model.mass() * x[1] * x[1];
            Ok((
                electrostatic,
                kinetic + films.stored_energy(d, v)? - electrostatic,
            ))
        };
        let (e0, m0) = split(x0)?;
        let (e1, m1) = split(&self.last)?;
        let x = &self.last;
        let (delivered, damping_loss, series_loss, leakage_loss) =
            (x[3] * unit, x[4] * unit, x[5] * unit, x[6] * unit);
        let (electrostatic, mechanical) = (e1 - e0, m1 - m0);
        Ok(EnergyBalance {
            delivered,
            electrostatic,
            mechanical,
            damping_loss,
            series_loss,
            leakage_loss,
            residual: delivered
                - (electrostatic + mechanical + damping_loss + series_loss + leakage_loss),
        })
    }
}
