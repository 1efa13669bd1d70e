//! The state-space systems that diffsol integrates: the plain (D − D0, Ḋ) system of Eq. 7/11
//! with its analytic Jacobian, and its variational extension for the flow map's Jacobian.
//! Nothing here allocates; a failure inside a right-hand side (lock-up, a drive that returns
//! NaN) is kept in the [`ForceField`] and returned after the step.

use std::cell::Cell;

use dea_numerics::ParameterError;

use crate::events::root_values;
use crate::films::Films;
use crate::{Actuator, Damping, Drive, DynamicsError, Events, Model};

/// The force and stiffness of the films at any D, continued linearly past the admissible
/// travel, and counting its evaluations; failures are kept to be reported after the step.
/// Written once for every film model ([`Films`]); the cone's is the default.
pub(crate) struct ForceField<'a, F: Films + ?Sized = Actuator> {
    pub(crate) films: &'a F,
    pub(crate) damping_law: &'a Damping,
    pub(crate) drive: &'a Drive,
    /// The admissible travel, nudged inside where an end is a lock-up.
    pub(crate) inner: (f64, f64),
    /// D0: the ODE's state is the displacement D − D0, so that the relative tolerance applies
    /// to the motion rather than to the block's distance from the frame (a 10⁻⁸ tolerance on
    /// D = 14 mm would be 10⁻⁵ of a 10 µm response).
    pub(crate) origin: f64,
    pub(crate) evaluations: Cell<u64>,
    pub(crate) jacobians: Cell<u64>,
    pub(crate) failure: Cell<Option<DynamicsError>>,
    /// The last (t, Φ(t)): BDF's Newton iterations and the root functions after a step ask
    /// for Φ at one t several times, and a swept sine's sine is a tenth of a force evaluation.
    voltage_at: Cell<(f64, f64)>,
    /// The last (t, ζ(t)), for the same reason.
    damping_at: Cell<(f64, f64)>,
    /// 1/M, in 1/kg: a multiplication where a division lay on the path of every evaluation.
    pub(crate) per_mass: f64,
}

impl<'a, F: Films + Clone> ForceField<'a, F> {
    /// The field of a model's films.
    pub(crate) fn new(model: &'a Model<F>, drive: &'a Drive) -> Self {
        ForceField::of(model.films(), model.mass(), model.damping(), drive)
    }
}

impl<'a, F: Films + ?Sized> ForceField<'a, F> {
    /// The field of `films` on a block of `mass` (kg) with the damping law `damping`.
    pub(crate) fn of(films: &'a F, mass: f64, damping: &'a Damping, drive: &'a Drive) -> Self {
        Self {
            films,
            damping_law: damping,
            drive,
            inner: films.evaluable_travel(),
            origin: films.reference_position(),
            evaluations: Cell::new(0),
            jacobians: Cell::new(0),
            failure: Cell::new(None),
            voltage_at: Cell::new((f64::NAN, f64::NAN)),
            damping_at: Cell::new((f64::NAN, f64::NAN)),
            per_mass: 1.0 / mass,
        }
    }

    /// Φ(t), bit for bit the drive's, remembered for the last t.
    pub(crate) fn voltage(&self, time: f64) -> f64 {
        let (t, phi) = self.voltage_at.get();
        if t.to_bits() == time.to_bits() {
            return phi;
        }
        let phi = self.drive.voltage(time);
        self.voltage_at.set((time, phi));
        phi
    }

    /// A run's statistics: the integrator's counts with this field's evaluations.
    pub(crate) fn stats(&self, c: dea_ode::Counts) -> crate::RunStats {
        crate::RunStats {
            steps: c.accepted,
            rejected_steps: c.rejected,
            force_evaluations: self.evaluations.get(),
            jacobian_evaluations: self.jacobians.get(),
            newton_iterations: c.newton_iterations,
            factorisations: c.factorisations,
        }
    }

    pub(crate) fn fail(&self, e: DynamicsError) {
        // Keep the first failure: it is the cause.
        let first = self.failure.take().unwrap_or(e);
        self.failure.set(Some(first));
    }

    /// True once a failure has been kept.
    pub(crate) fn has_failed(&self) -> bool {
        let kept = self.failure.take();
        let failed = kept.is_some();
        self.failure.set(kept);
        failed
    }

    /// (R, ∂R/∂D) at (D, t), in N and N/m.
    pub(crate) fn force(&self, position: f64, time: f64) -> (f64, f64) {
        self.force_at_voltage(position, self.voltage(time))
    }

    /// (R, ∂R/∂D) at D under the film voltage Φ (`voltage`, V), in N and N/m: the drive's in
    /// [`ForceField::force`], a state where a circuit feeds the film (`crate::circuit`).
    pub(crate) fn force_at_voltage(&self, position: f64, phi: f64) -> (f64, f64) {
        if !phi.is_finite() {
            self.fail(ParameterError::new("drive voltage", phi, "finite at every time").into());
            return (0.0, 0.0);
        }
        let clamped = position.clamp(self.inner.0, self.inner.1);
        match self.films.force_and_stiffness(clamped, phi) {
            Ok((r, k)) => (r + k * (position - clamped), k),
            Err(e) => {
                self.fail(e);
                (0.0, 0.0)
            }
        }
    }

    /// ζ(t), in N s/m, remembered for the last t.
    pub(crate) fn damping(&self, time: f64) -> f64 {
        let (t, zeta) = self.damping_at.get();
        if t.to_bits() == time.to_bits() {
            return zeta;
        }
        let f = self.drive.frequency(time).unwrap_or(0.0);
        let zeta = self.damping_law.at_frequency(f);
        self.damping_at.set((time, zeta));
        zeta
    }

    /// R at (D, t), in N: inside the travel without the stiffness (bit for bit the force of
    /// [`ForceField::force`]), outside it continued linearly as there.
    pub(crate) fn force_only(&self, position: f64, time: f64) -> f64 {
        if !(self.inner.0..=self.inner.1).contains(&position) {
            return self.force(position, time).0;
        }
        let phi = self.voltage(time);
        if !phi.is_finite() {
            self.fail(ParameterError::new("drive voltage", phi, "finite at every time").into());
            return 0.0;
        }
        match self.films.force(position, phi) {
            Ok(r) => r,
            Err(e) => {
                self.fail(e);
                0.0
            }
        }
    }

    /// dx/dt for x = (D − D0, Ḋ).
    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]) {
        self.evaluations.set(self.evaluations.get() + 1);
        let r = self.force_only(self.origin + x[0], t);
        y[0] = x[1];
        y[1] = -(r + self.damping(t) * x[1]) * self.per_mass;
    }

    /// J v for x = (D − D0, Ḋ).
    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        self.jacobians.set(self.jacobians.get() + 1);
        let (_, k) = self.force(self.origin + x[0], t);
        self.product(k, self.damping(t), v, y);
    }

    /// J v, with the stiffness k and the damping z where J is taken.
    fn product(&self, k: f64, z: f64, v: &[f64], y: &mut [f64]) {
        y[0] = v[1];
        y[1] = -(k * v[0] + z * v[1]) * self.per_mass;
    }

    /// The event functions of `crate::events::ROOTS`, each positive while the run may go on.
    pub(crate) fn roots(&self, x: &[f64], t: f64, events: Events, g: &mut [f64]) {
        self.root_functions(x, t, events, false, g);
    }

    /// [`ForceField::roots`], with the failure margins given as `UNSEEN` where
    /// `Actuator::holds` shows the film far from both failures
    /// (`dea_ode::Ode::screened_roots`).
    pub(crate) fn screened_roots(&self, x: &[f64], t: f64, events: Events, g: &mut [f64]) {
        self.root_functions(x, t, events, true, g);
    }

    fn root_functions(&self, x: &[f64], t: f64, events: Events, screen: bool, g: &mut [f64]) {
        let phi = if events.failure { self.voltage(t) } else { 0.0 };
        self.roots_at_voltage(x, phi, events, screen, g);
    }

    /// The event functions of `crate::events::ROOTS` at the state x with the film at Φ
    /// (`phi`, V).
    pub(crate) fn roots_at_voltage(
        &self,
        x: &[f64],
        phi: f64,
        events: Events,
        screen: bool,
        g: &mut [f64],
    ) {
        let d = self.origin + x[0];
        let evaluable = d.clamp(self.inner.0, self.inner.1);
        root_values(self.films, events, (d, evaluable), phi, screen, g);
    }
}

/// A state-space system that diffsol integrates: the plain (D, Ḋ) system or its variational
/// extension.
pub(crate) trait System {
    /// The film model of the system's force field.
    type Films: Films + ?Sized;
    const N: usize;
    /// The leading states whose block of the Jacobian holds its whole spectrum
    /// (`dea_ode::Ode::spectral_states`): all of them, or the base system's for a
    /// variational extension, whose Jacobian is block triangular with the base Jacobian on its
    /// diagonal.
    const SPECTRAL_STATES: usize = Self::N;
    /// Root functions after those of `crate::events::ROOTS` at which the run stops to switch
    /// the system's mode rather than to end (a circuit's current limit, `crate::circuit`):
    /// watched in every run of the system, whether or not its events are.
    const SWITCHES: usize = 0;
    fn field(&self) -> &ForceField<'_, Self::Films>;
    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]);
    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]);
    /// The leading `columns.len() / N` columns of the Jacobian at (x, t), column c (J e_c) in
    /// `columns[c N..(c + 1) N]`, from one evaluation of the force, and true; or false where
    /// the system builds them only as products [`System::jacobian`] (the default).
    fn jacobian_columns(&self, x: &[f64], t: f64, columns: &mut [f64]) -> bool {
        let _ = (x, t, columns);
        false
    }
    /// The event functions of `crate::events::ROOTS`, each positive while the run may go on.
    fn roots(&self, x: &[f64], t: f64, events: Events, g: &mut [f64]) {
        self.field().roots(x, t, events, g);
    }
    /// The root functions where one may have reached zero; the others may be `UNSEEN`
    /// (`dea_ode::Ode::screened_roots`). By default [`System::roots`].
    fn screened_roots(&self, x: &[f64], t: f64, events: Events, g: &mut [f64]) {
        self.roots(x, t, events, g);
    }
}

impl<F: Films + ?Sized> System for ForceField<'_, F> {
    type Films = F;
    const N: usize = 2;
    fn field(&self) -> &ForceField<'_, F> {
        self
    }
    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]) {
        ForceField::rhs(self, x, t, y);
    }
    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        ForceField::jacobian(self, x, t, v, y);
    }
    fn jacobian_columns(&self, x: &[f64], t: f64, columns: &mut [f64]) -> bool {
        self.jacobians.set(self.jacobians.get() + 1);
        let (_, k) = self.force(self.origin + x[0], t);
        let z = self.damping(t);
        for (c, y) in columns.chunks_exact_mut(2).enumerate() {
            let mut e = [0.0; 2];
            e[c] = 1.0;
            self.product(k, z, &e, y);
        }
        true
    }
    fn screened_roots(&self, x: &[f64], t: f64, events: Events, g: &mut [f64]) {
        ForceField::screened_roots(self, x, t, events, g);
    }
}

/// The state (D, Ḋ) with the two columns of ∂x/∂x0, six states in all: each column obeys
/// dY/dt = A(t) Y with A the Jacobian of the plain system.
pub(crate) struct Variational<'f, 'a, F: Films + ?Sized = Actuator>(
    pub(crate) &'f ForceField<'a, F>,
);

impl<F: Films + ?Sized> System for Variational<'_, '_, F> {
    type Films = F;
    const N: usize = 6;
    const SPECTRAL_STATES: usize = 2;
    fn field(&self) -> &ForceField<'_, F> {
        self.0
    }
    fn rhs(&self, x: &[f64], t: f64, y: &mut [f64]) {
        let f = self.0;
        f.evaluations.set(f.evaluations.get() + 1);
        let (r, k) = f.force(f.origin + x[0], t);
        let z = f.damping(t);
        let m = f.per_mass;
        y[0] = x[1];
        y[1] = -(r + z * x[1]) * m;
        for c in [2, 4] {
            y[c] = x[c + 1];
            y[c + 1] = -(k * x[c] + z * x[c + 1]) * m;
        }
    }
    /// The Jacobian of the six-state system, without the terms in ∂²R/∂D² that couple the
    /// columns back to the state: an inexact Newton Jacobian, which the implicit methods accept
    /// (it changes their convergence rate, not their answer).
    fn jacobian(&self, x: &[f64], t: f64, v: &[f64], y: &mut [f64]) {
        let f = self.0;
        f.jacobians.set(f.jacobians.get() + 1);
        let (_, k) = f.force(f.origin + x[0], t);
        let z = f.damping(t);
        let m = f.per_mass;
        for c in [0, 2, 4] {
            y[c] = v[c + 1];
            y[c + 1] = -(k * v[c] + z * v[c + 1]) * m;
        }
    }
}
