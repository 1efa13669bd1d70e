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

    /// The Jacobian of the motion and the voltage (the leading three states) at (x, t), rows,
    /// with the films' curvature of C in D; `None` (the failure kept) where the films cannot
    /// be evaluated. It takes C as independent of v (∂C/∂(v²) = 0, the cone's).
    pub(crate) fn jacobian3(&self, x: &[f64], t: f64) -> Option<[[f64; 3]; 3]> {
        let f = self.field;
        let e = self.electrical(x, t)?;
        let d = (f.origin + x[0]).clamp(f.inner.0, f.inner.1);
        let curvature = match f.films.capacitance_curvature(d, e.voltage) {
            Ok(c) => c,
            Err(err) => {
                f.fail(err);
                return None;
            }
        };
        let (_, k) = f.force_at_voltage(f.origin + x[0], e.voltage);
        let z = f.damping(t);
        let c = &e.capacitance;
        let (v, w) = (e.voltage, x[1]);
        let per_c = 1.0 / c.capacitance;
        let di_dv = match self.mode {
            CurrentMode::Free => -1.0 / self.circuit.series_resistance,
            _ => 0.0,
        };
        let g = self.circuit.leakage_conductance();
        let rate = self.voltage_rate(&e, w);
        // ∂R/∂v = −v ∂C/∂D, from R's Φ² term −½ Φ² ∂C/∂D.
        let m = f.per_mass;
        Some([
            [0.0, 1.0, 0.0],
            [-k * m, -z * m, v * c.slope * VOLTAGE_UNIT * m],
            [
                (-v * curvature * w - rate * c.slope) * per_c / VOLTAGE_UNIT,
                -v * c.slope * per_c / VOLTAGE_UNIT,
                (di_dv - g - c.slope * w) * per_c,
            ],
        ])
    }

    /// The motion's and the voltage's rates (the leading three states) at (x, t) with the
    /// circuit `e` there, and the force evaluated.
    fn rates(&self, x: &[f64], t: f64, e: &Electrical) -> [f64; 3] {
        let f = self.field;
        let (r, _) = f.force_at_voltage(f.origin + x[0], e.voltage);
        let speed = x[1];
        [
            speed,
            -(r + f.damping(t) * speed) * f.per_mass,
            self.voltage_rate(e, speed) / VOLTAGE_UNIT,
        ]
    }
}

/// J v for a Jacobian `j` of the leading three states (rows) and the energies' rows of zero.
fn product(j: &[[f64; 3]; 3], dir: &[f64], y: &mut [f64]) {
    times(j, &dir[..3], &mut y[..3]);
    y[3..].fill(0.0);
}

/// y = J x for the 3 × 3 `j` (rows).
fn times(j: &[[f64; 3]; 3], x: &[f64], y: &mut [f64]) {
    for (yi, row) in y.iter_mut().zip(j) {
        *yi = row[0] * x[0] + row[1] * x[1] + row[2] * x[2];
    }
}

/// True where the leading three states are finite: a trial stage of a step too long for the
/// circuit's time constant may overflow, and a derivative that is not finite then rejects the
/// step (dea-ode shrinks it), where a kept failure would end the run.
fn finite(x: &[f64]) -> bool {
    x[..3].iter().all(|v| v.is_finite())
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
        let Some(e) = finite(x).then(|| self.electrical(x, t)).flatten() else {
            y.fill(f64::NAN);
            return;
        };
        y[..3].copy_from_slice(&self.rates(x, t, &e));
        let zeta = f.damping(t);
        let speed = x[1];
        let i = e.current;
        let rs = self.circuit.series_resistance;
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
        match self.jacobian3(x, t) {
            Some(j) => product(&j, v, y),
            None => y.fill(0.0),
        }
    }

    fn jacobian_columns(&self, x: &[f64], t: f64, columns: &mut [f64]) -> bool {
        let f = self.field;
        f.jacobians.set(f.jacobians.get() + 1);
        let Some(j) = self.jacobian3(x, t) else {
            columns.fill(0.0);
            return true;
        };
        for (c, y) in columns.chunks_exact_mut(STATES).enumerate() {
            let mut dir = [0.0; STATES];
            dir[c] = 1.0;
            product(&j, &dir, y);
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

/// The states of the variational system: the motion and the voltage, and the three columns of
/// their Jacobian in the start.
pub(crate) const VARIATIONAL_STATES: usize = 12;

/// The circuit's motion and voltage with the columns of ∂x/∂x0, for the flow map of shooting:
/// each column obeys dY/dt = J(t) Y with J the exact Jacobian of [`CircuitField::jacobian3`].
/// No energies and no switch: a flow map is taken without a current limit.
pub(crate) struct CircuitVariational<'c, 'f, 'a, F: ElectricalFilms + ?Sized>(
    pub(crate) &'c CircuitField<'f, 'a, F>,
);

impl<F: ElectricalFilms + ?Sized> System for CircuitVariational<'_, '_, '_, F> {
    type Films = F;
    const N: usize = VARIATIONAL_STATES;
    const SPECTRAL_STATES: usize = 3;

    fn field(&self) -> &ForceField<'_, F> {
        self.0.field
    }

    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]) {
        let c = self.0;
        c.field.evaluations.set(c.field.evaluations.get() + 1);
        let Some((e, j)) = finite(x)
            .then(|| Some((c.electrical(x, t)?, c.jacobian3(x, t)?)))
            .flatten()
        else {
            y.fill(f64::NAN);
            return;
        };
        y[..3].copy_from_slice(&c.rates(x, t, &e));
        for col in 1..4 {
            times(&j, &x[3 * col..3 * col + 3], &mut y[3 * col..3 * col + 3]);
        }
    }

    /// Block diagonal with the Jacobian of the motion and the voltage on each block, without
    /// the second derivatives that couple the columns back to the state (an inexact Newton
    /// Jacobian, as for the elastic variational system).
    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        let c = self.0;
        c.field.jacobians.set(c.field.jacobians.get() + 1);
        let Some(j) = c.jacobian3(x, t) else {
            y.fill(0.0);
            return;
        };
        for col in 0..4 {
            times(&j, &v[3 * col..3 * col + 3], &mut y[3 * col..3 * col + 3]);
        }
    }
}
