//! The driving circuit: a source that feeds the active film through a series resistance, with
//! an optional leakage resistance across the film and an optional limit on the source's
//! current. With it the film's voltage v is a state rather than the drive's:
//!
//! ```text
//! i      = (Φs(t) − v) / Rs,  held to ±I_max where it would pass it    (the source's current)
//! dQ/dt  = i − v / Rl,        Q = C(D, v) v                              (the film's charge)
//! dv/dt  = (i − v/Rl − v ∂C/∂D Ḋ) / (C + 2 v² ∂C/∂(v²))
//! M D̈   = −R(D, v) − ζ Ḋ                                                (Eq. 7 at the film's v)
//! ```
//!
//! The current limit makes the right-hand side non-smooth where |i| reaches I_max. It is not
//! smoothed: a run holds one mode at a time (free, or held at +I_max or −I_max), each smooth,
//! and the switching between them is a root function located by the integrator as an event
//! ([`simulate_circuit`]); the run then restarts in the other mode from the state there.
//!
//! **Model only what a scene requires**: a model without a circuit never meets this module,
//! and its ODE keeps its two states.

mod flow;
mod run;
mod system;

pub use flow::{CircuitFlowMap, circuit_flow_map};
pub use run::{
    CircuitTrajectory, EnergyBalance, MAX_SWITCHES, Switch, simulate_circuit, simulate_circuit_from,
};

use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::{Actuator, Capacitance, DynamicsError, Films};

/// A driving circuit: the series resistance, and optionally a leakage resistance across the
/// film and the source's current limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circuit {
    /// Rs, in Ω: the electrodes' and the amplifier's output resistance.
    pub series_resistance: f64,
    /// Rl, in Ω, across the film; none for a perfect insulator.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leakage_resistance: Option<f64>,
    /// I_max, in A, the source's current limit; none for a source without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current_limit: Option<f64>,
}

impl Circuit {
    /// A circuit of series resistance Rs (`series_resistance`, Ω), with optional leakage
    /// resistance (Ω) and current limit (A), each finite and positive.
    ///
    /// # Errors
    /// [`DynamicsError::Circuit`] naming the value that is not.
    pub fn new(
        series_resistance: f64,
        leakage_resistance: Option<f64>,
        current_limit: Option<f64>,
    ) -> Result<Self, DynamicsError> {
        let c = Self {
            series_resistance,
            leakage_resistance,
            current_limit,
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks each value is finite and positive.
    ///
    /// # Errors
    /// [`DynamicsError::Circuit`] naming the value that is not.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let e = DynamicsError::Circuit;
        check::positive("series_resistance", self.series_resistance).map_err(e)?;
        if let Some(r) = self.leakage_resistance {
            check::positive("leakage_resistance", r).map_err(e)?;
        }
        if let Some(i) = self.current_limit {
            check::positive("current_limit", i).map_err(e)?;
        }
        Ok(())
    }

    /// Refuses a current limit for an analysis whose flow must be smooth (a flow map, a
    /// periodic orbit): `analysis` names it in the requirement.
    ///
    /// # Errors
    /// [`DynamicsError::Circuit`] naming `current_limit` where the circuit has one.
    pub fn without_limit(&self, analysis: &'static str) -> Result<(), DynamicsError> {
        match self.current_limit {
            Some(limit) => Err(DynamicsError::Circuit(dea_numerics::ParameterError::new(
                "current_limit",
                limit,
                analysis,
            ))),
            None => Ok(()),
        }
    }

    /// 1/Rl, in S: zero without a leakage resistance.
    #[must_use]
    pub fn leakage_conductance(&self) -> f64 {
        self.leakage_resistance.map_or(0.0, f64::recip)
    }

    /// The electrical time constant with the film's capacitance C (`capacitance`, F), in s:
    /// C Rs Rl / (Rs + Rl), or C Rs without a leakage resistance.
    #[must_use]
    pub fn time_constant(&self, capacitance: f64) -> f64 {
        let rs = self.series_resistance;
        let r = self.leakage_resistance.map_or(rs, |rl| rs * rl / (rs + rl));
        capacitance * r
    }

    /// The electrical corner frequency 1/(2π τ) with the film's capacitance C (`capacitance`,
    /// F), in Hz, τ as in [`Circuit::time_constant`].
    #[must_use]
    pub fn corner_frequency(&self, capacitance: f64) -> f64 {
        1.0 / (std::f64::consts::TAU * self.time_constant(capacitance))
    }

    /// The film voltage's steady response to the source at `frequency` (Hz) with the film's
    /// capacitance C (`capacitance`, F) held: its gain |v/Φs| and phase (rad, lagging
    /// negative), Rl/(Rs + Rl) / (1 + j ω τ).
    #[must_use]
    pub fn transfer(&self, capacitance: f64, frequency: f64) -> (f64, f64) {
        let rs = self.series_resistance;
        let divider = self.leakage_resistance.map_or(1.0, |rl| rl / (rs + rl));
        let wt = std::f64::consts::TAU * frequency * self.time_constant(capacitance);
        (divider / wt.hypot(1.0), -wt.atan())
    }
}

/// What a circuit needs of the films beyond the motion's: the active film's capacitance and
/// the energy the films store, at a block position and a film voltage.
pub trait ElectricalFilms: Films {
    /// C, ∂C/∂D and ∂C/∂(Φ²) at D (`position`, m) under Φ (`voltage`, V).
    ///
    /// # Errors
    /// Where the active film cannot be evaluated.
    fn capacitance_at(&self, position: f64, voltage: f64) -> Result<Capacitance, DynamicsError>;

    /// The energy the films store at D (`position`, m) with the active film at Φ (`voltage`,
    /// V), in J: the elastic energy of both films and the electrostatic energy ½ C Φ².
    ///
    /// # Errors
    /// Where the films cannot be evaluated.
    fn stored_energy(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError>;

    /// ∂²C/∂D² at D (`position`, m) under Φ (`voltage`, V), in F/m², for the exact Jacobian
    /// of shooting: by default a central difference of ∂C/∂D over 10⁻⁶ of the support length
    /// (one-sided at the ends of the evaluable travel).
    ///
    /// # Errors
    /// Where the active film cannot be evaluated.
    fn capacitance_curvature(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError> {
        let h = 1e-6 * self.support_length();
        let (lo, hi) = self.evaluable_travel();
        let (a, b) = ((position - h).max(lo), (position + h).min(hi));
        let slope = |d| Ok::<f64, DynamicsError>(self.capacitance_at(d, voltage)?.slope);
        Ok((slope(b)? - slope(a)?) / (b - a))
    }
}

impl ElectricalFilms for Actuator {
    fn capacitance_at(&self, position: f64, _voltage: f64) -> Result<Capacitance, DynamicsError> {
        self.capacitance(position)
    }

    /// Π(D, 0) + ½ C(D) Φ²: the potential of [`Actuator::potential`] is the elastic energy
    /// less ½ C Φ².
    fn stored_energy(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError> {
        let c = self.capacitance(position)?.capacitance;
        Ok(self.potential(position, 0.0)? + 0.5 * c * voltage * voltage)
    }
}

/// The mode of the source's current: free, or held at its limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CurrentMode {
    /// i = (Φs − v)/Rs.
    Free,
    /// i = +I_max.
    Charging,
    /// i = −I_max.
    Discharging,
}

impl CurrentMode {
    /// The mode at the source's free current i (`free_current`, A) under the limit.
    fn at(free_current: f64, limit: Option<f64>) -> Self {
        match limit {
            Some(l) if free_current >= l => Self::Charging,
            Some(l) if free_current <= -l => Self::Discharging,
            _ => Self::Free,
        }
    }
}

/// The volts of one unit of the scaled film-voltage state: a kilovolt, a DEA's scale, so that
/// the relative tolerance of the motion applies alike to the voltage.
const VOLTAGE_UNIT: f64 = 1e3;

/// Refuses a method other than dea-ode's for a run with a circuit.
fn check_solver(method: crate::Method) -> Result<(), DynamicsError> {
    if matches!(
        method,
        crate::Method::Dop853 | crate::Method::Bdf | crate::Method::Auto
    ) {
        Ok(())
    } else {
        Err(DynamicsError::CircuitMethod {
            method: method.name(),
        })
    }
}
