//! A membrane actuator's films as the block's motion sees them ([`Films`]): the restoring
//! force and stiffness from its surrogate ([`MembraneSurrogate`], about 150 ns an evaluation),
//! and the active film's margins to failure from a direct solve of it, where the voltage comes
//! near the least critical voltage met on the surrogate's domain.
//!
//! The force can be asked anywhere in the travel: outside the surrogate's domain (a twentieth
//! of L0 from each frame by default) it is an error naming `position`, so a run that leaves the
//! domain stops there and says so, never continued from an extrapolated force. A voltage above
//! the domain's is an error naming `voltage` in the same way.

use dea_ode::UNSEEN;

use super::{MembraneActuator, MembraneError, MembraneOptions, MembraneSurrogate, SurrogateDomain};
use crate::{CriticalVoltages, DynamicsError, Films};

/// Points of the meridian scanned for the failure margins.
const MERIDIAN_POINTS: usize = 65;

/// The films of a membrane actuator, for the motion.
#[derive(Debug, Clone, PartialEq)]
pub struct MembraneFilms {
    actuator: MembraneActuator,
    surrogate: MembraneSurrogate,
    options: MembraneOptions,
    reference_position: f64,
    /// |Φ| below which the failure margins need no solve: 0.8 of the least critical voltage
    /// found on the domain's grid.
    safe_voltage: f64,
}

impl MembraneFilms {
    /// The films of `actuator` with their surrogate on D from L0/20 to 19 L0/20 and |Φ| up to
    /// `max_voltage` (V), built to `tolerance` (relative to the largest pull), each film solved
    /// to `options`.
    ///
    /// # Errors
    /// As [`MembraneSurrogate::build`] (a film that cannot be taut somewhere on that domain,
    /// naming its D and Φ); as `MembraneActuator::equilibrium` at Φ = 0.
    pub fn new(
        actuator: MembraneActuator,
        max_voltage: f64,
        tolerance: f64,
        options: MembraneOptions,
    ) -> Result<Self, MembraneError> {
        let l0 = actuator.support_length();
        let domain = SurrogateDomain {
            positions: (0.05 * l0, 0.95 * l0),
            max_voltage,
            tolerance,
        };
        let surrogate = MembraneSurrogate::build(&actuator, &domain, &options)?;
        let reference_position = actuator.equilibrium(0.0, &options)?.position;
        // The least critical voltage over a coarse grid of the domain: far below it the
        // margins cannot be near zero.
        let mut least = f64::INFINITY;
        let mut start = None;
        for phi in [0.0, 0.5 * max_voltage, max_voltage] {
            for k in 0..=16 {
                let d = domain.positions.0
                    + (domain.positions.1 - domain.positions.0) * f64::from(k) / 16.0;
                let e = actuator.active().solve(d, phi, &options, start)?;
                start = Some(e.start);
                let m = actuator
                    .active()
                    .local_margins(&e, MERIDIAN_POINTS, options.tolerance)?;
                least = least
                    .min(m.loss_of_tension_voltage)
                    .min(m.breakdown_voltage);
            }
        }
        Ok(Self {
            actuator,
            surrogate,
            options,
            reference_position,
            safe_voltage: 0.8 * least,
        })
    }

    /// The surrogate.
    #[must_use]
    pub fn surrogate(&self) -> &MembraneSurrogate {
        &self.surrogate
    }

    /// The actuator.
    #[must_use]
    pub fn actuator(&self) -> &MembraneActuator {
        &self.actuator
    }

    /// The options each film is solved to.
    #[must_use]
    pub fn options(&self) -> &MembraneOptions {
        &self.options
    }
}

impl Films for MembraneFilms {
    fn evaluable_travel(&self) -> (f64, f64) {
        (0.0, self.actuator.support_length())
    }

    fn reference_position(&self) -> f64 {
        self.reference_position
    }

    fn support_length(&self) -> f64 {
        self.actuator.support_length()
    }

    #[inline]
    fn force_and_stiffness(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<(f64, f64), DynamicsError> {
        Ok(self.surrogate.restoring_force(position, voltage)?)
    }

    fn critical_voltages(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<CriticalVoltages, DynamicsError> {
        let film = self.actuator.active();
        let e = film.solve(position, voltage, &self.options, None)?;
        let m = film.local_margins(&e, MERIDIAN_POINTS, self.options.tolerance)?;
        Ok(CriticalVoltages {
            loss_of_tension: m.loss_of_tension_voltage,
            breakdown: m.breakdown_voltage,
        })
    }

    /// A direct solve each: every 16th sample of an orbit, and every sample near the least.
    fn margin_stride(&self) -> usize {
        16
    }

    fn failure_margins(&self, position: f64, voltage: f64, screen: bool) -> Option<[f64; 2]> {
        if screen && voltage.abs() < self.safe_voltage {
            return Some([UNSEEN, UNSEEN]);
        }
        let c = self.critical_voltages(position, voltage).ok()?;
        Some(crate::films::margins(
            c.loss_of_tension,
            c.breakdown,
            voltage,
        ))
    }
}
