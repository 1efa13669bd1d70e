//! What the steady-state analyses need of a film model beyond the motion's
//! ([`dea_dynamics::Films`]): the static path's first failure, which a drive's peak voltage
//! must stay below, and the static equilibrium the searches start from. Shooting, harmonic
//! balance and the orbits' margins are written once against [`SteadyFilms`]; the paper's cones
//! ([`Actuator`]) and a membrane actuator's films ([`SteadyMembrane`]) implement it. Below it,
//! [`FilmRuns`] is what a run to a tolerance needs: the run itself.

use dea_dynamics::membrane::MembraneFilms;
use dea_dynamics::{
    Actuator, CriticalVoltages, Drive, DynamicsError, Films, FlowMap, Model, SimulationOptions,
    SolverOptions, Trajectory, flow_map, flow_map_films, simulate, simulate_films,
};
use dea_dynamics::{Sampling, membrane::MembraneActuator};

use crate::AnalysisError;
use crate::failure::{Failure, FailureOptions, MembranePath, failure, first_failure};
use crate::statics::{EquilibriumOptions, equilibrium};

/// A film model whose runs the analyses make: the flow map and the run of its model, by
/// default dea-dynamics' generic ones. The cone's are the ones compiled in dea-dynamics, for
/// their speed (generic, they were compiled in each caller's crate and ran 11 % slower).
pub trait FilmRuns: Films + Clone {
    /// The flow map of `model` ([`dea_dynamics::flow_map_films`]) from t = 0.
    ///
    /// # Errors
    /// As [`dea_dynamics::flow_map_films`].
    fn flow_map(
        model: &Model<Self>,
        drive: &Drive,
        start: [f64; 2],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<FlowMap, DynamicsError> {
        flow_map_films(model, drive, 0.0, start, duration, solver)
    }

    /// A run of `model` ([`dea_dynamics::simulate_films`]).
    ///
    /// # Errors
    /// As [`dea_dynamics::simulate_films`].
    fn simulate(
        model: &Model<Self>,
        drive: &Drive,
        sampling: &Sampling,
        options: &SimulationOptions,
    ) -> Result<Trajectory, DynamicsError> {
        simulate_films(model, drive, sampling, options)
    }
}

/// A film model the steady-state analyses can serve.
pub trait SteadyFilms: FilmRuns {
    /// The first failure along the static path from D0 ([`crate::failure`]).
    ///
    /// # Errors
    /// As the failure walk.
    fn static_failure(&self) -> Result<Failure, AnalysisError>;

    /// The static equilibrium's D under Φ (`voltage`, V), on the branch from D0, in m.
    ///
    /// # Errors
    /// Where there is none.
    fn equilibrium_position(&self, voltage: f64) -> Result<f64, AnalysisError>;
}

impl FilmRuns for Actuator {
    fn flow_map(
        model: &Model,
        drive: &Drive,
        start: [f64; 2],
        duration: f64,
        solver: &SolverOptions,
    ) -> Result<FlowMap, DynamicsError> {
        flow_map(model, drive, 0.0, start, duration, solver)
    }

    fn simulate(
        model: &Model,
        drive: &Drive,
        sampling: &Sampling,
        options: &SimulationOptions,
    ) -> Result<Trajectory, DynamicsError> {
        simulate(model, drive, sampling, options)
    }
}

impl FilmRuns for MembraneFilms {}

impl FilmRuns for SteadyMembrane {}

impl SteadyFilms for Actuator {
    fn static_failure(&self) -> Result<Failure, AnalysisError> {
        failure(self, &FailureOptions::default())
    }

    fn equilibrium_position(&self, voltage: f64) -> Result<f64, AnalysisError> {
        Ok(equilibrium(self, voltage, &EquilibriumOptions::default())?.position)
    }
}

/// A membrane actuator's films ([`MembraneFilms`]) with the first failure of their static path,
/// found once (a walk of direct solves, about 50 ms) so that every orbit of a response is
/// checked against it without walking again.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyMembrane {
    films: MembraneFilms,
    failure: Failure,
}

impl SteadyMembrane {
    /// `films` and their static path's first failure, walked with `options`.
    ///
    /// # Errors
    /// As [`MembranePath::new`] and [`first_failure`].
    pub fn new(films: MembraneFilms, options: &FailureOptions) -> Result<Self, AnalysisError> {
        let path = MembranePath::new(films.actuator(), *films.options())?;
        let failure = first_failure(&path, options)?;
        Ok(Self { films, failure })
    }

    /// The films.
    #[must_use]
    pub fn films(&self) -> &MembraneFilms {
        &self.films
    }

    /// The actuator.
    #[must_use]
    pub fn actuator(&self) -> &MembraneActuator {
        self.films.actuator()
    }
}

impl Films for SteadyMembrane {
    fn evaluable_travel(&self) -> (f64, f64) {
        self.films.evaluable_travel()
    }
    fn reference_position(&self) -> f64 {
        self.films.reference_position()
    }
    fn support_length(&self) -> f64 {
        self.films.support_length()
    }
    #[inline]
    fn force_and_stiffness(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<(f64, f64), DynamicsError> {
        self.films.force_and_stiffness(position, voltage)
    }
    fn critical_voltages(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<CriticalVoltages, DynamicsError> {
        self.films.critical_voltages(position, voltage)
    }
    fn margin_stride(&self) -> usize {
        self.films.margin_stride()
    }
    fn failure_margins(&self, position: f64, voltage: f64, screen: bool) -> Option<[f64; 2]> {
        self.films.failure_margins(position, voltage, screen)
    }
}

impl SteadyFilms for SteadyMembrane {
    fn static_failure(&self) -> Result<Failure, AnalysisError> {
        Ok(self.failure)
    }

    fn equilibrium_position(&self, voltage: f64) -> Result<f64, AnalysisError> {
        self.failure.admit(voltage)?;
        Ok(self
            .films
            .actuator()
            .equilibrium(voltage, self.films.options())?
            .position)
    }
}
