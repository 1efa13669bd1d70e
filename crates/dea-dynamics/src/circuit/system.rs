//! The system dea-ode's integrators take with a circuit: x = (D − D0, Ḋ, v/V, Es/E, Eζ/E,
//! Er/E, El/E), the film voltage in kilovolts (V = [`super::VOLTAGE_UNIT`]) and four energies
//! integrated with the motion in units of E (the energy delivered by the source, and the
//! losses in the damping, the series resistance and the leakage), so that their balance
//! closes to the solver's tolerance. One mode of the source's current at a time
//! ([`CurrentMode`]); its switch is the one root function after `crate::events::ROOTS`.

use crate::circuit::{Circuit, CurrentMode, ElectricalFilms, VOLTAGE_UNIT};
use crate::events::ROOTS;
use crate::system::{ForceField, System};
use crate::{Capacitance, Events};

/// The states: motion (2), voltage (1), energies (4).
pub(crate) const STATES: usize = 7;

/// The force field of the films at the film's voltage, with the circuit that feeds them in one
/// current mode.
pub(crate) struct CircuitField<'f, 'a, F: ElectricalFilms + ?Sized> {
    pub(crate) field: &'f ForceField<'a, F>,
    pub(crate) circuit: &'f Circuit,
    pub(crate) mode: CurrentMode,
    /// E, in J: the unit of the energy states.
    pub(crate) energy_unit: f64,
}

/// What the circuit gives at one state.
pub(crate) struct Electrical {
    /// The film's voltage, in V.
    pub(crate) voltage: f64,
    /// The source's voltage Φs(t), in V.
    pub(crate) source: f64,
    /// The source's current in this mode, in A.
    pub(crate) current: f64,
    /// The film's capacitance there.
    pub(crate) capacitance: Capacitance,
}

impl<F: ElectricalFilms + ?Sized> CircuitField<'_, '_, F> {
    /// The source's current were it free, (Φs − v)/Rs, in A.
    pub(crate) fn free_current(&self, source: f64, voltage: f64) -> f64 {
        (source - voltage) / self.circuit.series_resistance
    }

    /// The source's current in this mode, in A.
    fn current(&self, source: f64, voltage: f64) -> f64 {
        let limit = self.circuit.current_limit.unwrap_or(f64::INFINITY);
        match self.mode {
            CurrentMode::Free => self.free_current(source, voltage),
            CurrentMode::Charging => limit,
            CurrentMode::Discharging => -limit,
        }
    }

    /// The circuit at (x, t); `None` (the failure kept) where the capacitance cannot be
    /// evaluated.
    pub(crate) fn electrical(&self, x: &[f64], t: f64) -> Option<Electrical> {
        let f = self.field;
        let d = (f.origin + x[0]).clamp(f.inner.0, f.inner.1);
        let voltage = x[2] * VOLTAGE_UNIT;
        let source = f.voltage(t);
        match f.films.capacitance_at(d, voltage) {
            Ok(capacitance) => Some(Electrical {
                voltage,
                source,
                current: self.current(source, voltage),
                capacitance,
            }),
            Err(e) => {
                f.fail(e);
                None
            }
        }
    }

    /// dv/dt, in V/s, at the film's voltage and the block's speed Ḋ (`speed`, m/s).
    fn voltage_rate(&self, e: &Electrical, speed: f64) -> f64 {
        let c = &e.capacitance;
        let v = e.voltage;
        let film = e.current - v * self.circuit.leakage_conductance() - v * c.slope * speed;
        film / (c.capacitance + 2.0 * v * v * c.voltage_slope)
    }

    /// J v (`dir` the direction), with the stiffness k, the damping z, the speed Ḋ and the
    /// circuit `e`
    /// where J is taken. The derivative of the voltage's rate in D through ∂C/∂D is left out
    /// (an inexact Jacobian, which the integrators accept: it is of the motional current's
    /// order), and the energies, which feed nothing back, have rows of zero.
    fn product(&self, e: &Electrical, (k, z, speed): (f64, f64, f64), dir: &[f64], y: &mut [f64]) {
        let f = self.field;
        let c = &e.capacitance;
        let v = e.voltage;
        // ∂R/∂v = −v ∂C/∂D, from R's Φ² term −½ Φ² ∂C/∂D.
        let force_per_volt = -v * c.slope;
        let di_dv = match self.mode {
            CurrentMode::Free => -1.0 / self.circuit.series_resistance,
            _ => 0.0,
        };
        let per_c = 1.0 / c.capacitance;
        let g = self.circuit.leakage_conductance();
        y[0] = dir[1];
        y[1] = -(k * dir[0] + z * dir[1] + force_per_volt * VOLTAGE_UNIT * dir[2]) * f.per_mass;
        y[2] =
            ((di_dv - g - c.slope * speed) * dir[2] - v * c.slope * dir[1] / VOLTAGE_UNIT) * per_c;
        y[3..].fill(0.0);
    }
}

impl<F: ElectricalFilms + ?Sized> System for CircuitField<'_, '_, F> {
    type Films = F;
    const N: usize = STATES;
    const SPECTRAL_STATES: usize = 3;
    const SWITCHES: usize = 1;

    fn field(&self) -> &ForceField<'_, F> {
        self.field
    }

    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]) {
        let f = self.field;
        f.evaluations.set(f.evaluations.get() + 1);
        if !x[..3].iter().all(|v| v.is_finite()) {
            // A trial stage of a step too long for the circuit's time constant: a derivative
            // that is not finite rejects the step (dea-ode shrinks it), where a kept failure
            // would end the run.
            y.fill(f64::NAN);
            return;
        }
        let Some(e) = self.electrical(x, t) else {
            y.fill(0.0);
            return;
        };
        let (r, _) = f.force_at_voltage(f.origin + x[0], e.voltage);
        let zeta = f.damping(t);
        let speed = x[1];
        let i = e.current;
        let rs = self.circuit.series_resistance;
        y[0] = speed;
        y[1] = -(r + zeta * speed) * f.per_mass;
        y[2] = self.voltage_rate(&e, speed) / VOLTAGE_UNIT;
        let per_unit = 1.0 / self.energy_unit;
        // The source's terminal voltage is v + i Rs: Φs while the current is free.
        y[3] = (e.voltage + i * rs) * i * per_unit;
        y[4] = zeta * speed * speed * per_unit;
        y[5] = i * i * rs * per_unit;
        y[6] = e.voltage * e.voltage * self.circuit.leakage_conductance() * per_unit;
    }

    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        let f = self.field;
        f.jacobians.set(f.jacobians.get() + 1);
        let Some(e) = self.electrical(x, t) else {
            y.fill(0.0);
            return;
        };
        let (_, k) = f.force_at_voltage(f.origin + x[0], e.voltage);
        self.product(&e, (k, f.damping(t), x[1]), v, y);
    }

    fn jacobian_columns(&self, x: &[f64], t: f64, columns: &mut [f64]) -> bool {
        let f = self.field;
        f.jacobians.set(f.jacobians.get() + 1);
        let Some(e) = self.electrical(x, t) else {
            columns.fill(0.0);
            return true;
        };
        let (_, k) = f.force_at_voltage(f.origin + x[0], e.voltage);
        let z = f.damping(t);
        for (c, y) in columns.chunks_exact_mut(STATES).enumerate() {
            let mut dir = [0.0; STATES];
            dir[c] = 1.0;
            self.product(&e, (k, z, x[1]), &dir, y);
        }
        true
    }

    /// The events at the film's voltage; after them, where the run watches it, the switch of
    /// the current's mode: 1 − |i|/I_max while free, |i|/I_max − 1 (with i the free current,
    /// of the held sign) while held, each positive while the mode holds.
    fn roots(&self, x: &[f64], t: f64, events: Events, g: &mut [f64]) {
        let f = self.field;
        let voltage = x[2] * VOLTAGE_UNIT;
        let phi = if events.failure { voltage } else { 0.0 };
        f.roots_at_voltage(x, phi, events, false, &mut g[..ROOTS.len()]);
        if let Some(switch) = g.get_mut(ROOTS.len()) {
            *switch = match self.circuit.current_limit {
                None => 1.0,
                Some(limit) => {
                    let i = self.free_current(f.voltage(t), voltage) / limit;
                    match self.mode {
                        CurrentMode::Free => 1.0 - i.abs(),
                        CurrentMode::Charging => i - 1.0,
                        CurrentMode::Discharging => -i - 1.0,
                    }
                }
            };
        }
    }
}
