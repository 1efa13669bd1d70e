//! What the equation of motion needs of the films: their restoring force on the block, its
//! stiffness, where it can be evaluated, and how near the active film is to failing. The
//! integrators' systems ([`crate::ode`], [`crate::viscous`]) are written once against it; the
//! paper's cones ([`crate::Actuator`]) and the membrane's surrogate
//! ([`crate::membrane::MembraneFilms`]) implement it.

use crate::{Actuator, CriticalVoltages, DynamicsError};

/// The two films as the block's motion sees them.
pub trait Films {
    /// The positions D (m) where the force can be evaluated, ends included.
    fn evaluable_travel(&self) -> (f64, f64);
    /// D0, the rest position without a voltage, in m.
    fn reference_position(&self) -> f64;
    /// L0, the support length: the frames are at D = 0 and D = L0, in m.
    fn support_length(&self) -> f64;
    /// R and ∂R/∂D at D (`position`, m, within the evaluable travel) under Φ (`voltage`, V),
    /// in N and N/m.
    ///
    /// # Errors
    /// The film law's, where it cannot be evaluated.
    fn force_and_stiffness(&self, position: f64, voltage: f64)
    -> Result<(f64, f64), DynamicsError>;
    /// R alone, bit for bit the first of [`Films::force_and_stiffness`].
    ///
    /// # Errors
    /// As [`Films::force_and_stiffness`].
    fn force(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError> {
        Ok(self.force_and_stiffness(position, voltage)?.0)
    }
    /// The active film's critical voltages with the block at D (`position`, m) under Φ
    /// (`voltage`, V): the least |Φ| at which it loses tension and at which it breaks down,
    /// at its present stretches (the cone's depend on D alone, a membrane's on both).
    ///
    /// # Errors
    /// The film law's, where the film cannot be evaluated there.
    fn critical_voltages(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<CriticalVoltages, DynamicsError>;
    /// Samples of an orbit between evaluations of [`Films::critical_voltages`] when its least
    /// margin is sought: 1 (the default) evaluates every sample; a film whose critical voltages
    /// are costly (a membrane's direct solve) evaluates every stride-th and then every sample
    /// near the least.
    fn margin_stride(&self) -> usize {
        1
    }
    /// The active film's margins to loss of tension and to breakdown at (D, Φ), each positive
    /// while it holds and zero where it fails (the cone's (Φ_LT² − Φ²)/Φ_EB² and
    /// (Φ_EB² − Φ²)/Φ_EB²); `None` where they cannot be evaluated. With `screen`, a film
    /// that holds by far may answer [`dea_ode::UNSEEN`] for both.
    fn failure_margins(&self, position: f64, voltage: f64, screen: bool) -> Option<[f64; 2]>;
}

impl Films for Actuator {
    fn evaluable_travel(&self) -> (f64, f64) {
        Actuator::evaluable_travel(self)
    }

    fn reference_position(&self) -> f64 {
        Actuator::reference_position(self)
    }

    fn support_length(&self) -> f64 {
        self.geometry().support_length()
    }

    #[inline]
    fn force_and_stiffness(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<(f64, f64), DynamicsError> {
        let s = self.split(position)?;
        Ok((s.restoring_force(voltage), s.stiffness(voltage)))
    }

    #[inline]
    fn force(&self, position: f64, voltage: f64) -> Result<f64, DynamicsError> {
        let (r0, r1) = self.force_terms(position)?;
        Ok(r0 + voltage * voltage * r1)
    }

    fn critical_voltages(
        &self,
        position: f64,
        _voltage: f64,
    ) -> Result<CriticalVoltages, DynamicsError> {
        Actuator::critical_voltages(self, position)
    }

    fn failure_margins(&self, position: f64, voltage: f64, screen: bool) -> Option<[f64; 2]> {
        if screen && self.holds(position, voltage) {
            return Some([dea_ode::UNSEEN, dea_ode::UNSEEN]);
        }
        self.critical_voltages(position)
            .ok()
            .map(|c| margins(c.loss_of_tension, c.breakdown, voltage))
    }
}

/// The two failure margins of [`Films::failure_margins`] from the critical voltages Φ_LT and
/// Φ_EB (V) at Φ (`voltage`, V): (Φ_LT² − Φ²)/Φ_EB² and (Φ_EB² − Φ²)/Φ_EB².
#[must_use]
pub fn margins(loss_of_tension: f64, breakdown: f64, voltage: f64) -> [f64; 2] {
    let p2 = voltage * voltage;
    let s = breakdown * breakdown;
    [
        (loss_of_tension * loss_of_tension - p2) / s,
        (breakdown * breakdown - p2) / s,
    ]
}
