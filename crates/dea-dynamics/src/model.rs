//! The models of a motion: an [`Oscillator`] is an actuator with its block mass, what the
//! small-signal (undamped) questions need; a [`Model`] adds a damping law, what a motion needs.
//! Static work needs only the [`Actuator`]; the mass and damping enter where time does. Both
//! are generic over the film model ([`Films`]), the paper's cones by default; a membrane
//! scene's is `crate::membrane::MembraneFilms`.

use dea_numerics::check;
use serde::Serialize;

use crate::{Actuator, Damping, DynamicsError, Films};

/// An actuator with its block mass M: what a natural frequency needs, without a damping law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Oscillator<F = Actuator> {
    actuator: F,
    mass: f64,
}

impl<F: Films + Clone> Oscillator<F> {
    /// `films` with block mass M (`mass`, kg, finite and positive).
    pub fn new(films: F, mass: f64) -> Result<Self, DynamicsError> {
        Ok(Self {
            actuator: films,
            mass: check::positive("mass", mass).map_err(DynamicsError::Mass)?,
        })
    }

    /// The films.
    #[must_use]
    pub fn films(&self) -> &F {
        &self.actuator
    }

    /// M, the block mass, in kg.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The model of this oscillator's motion with a damping law.
    pub fn with_damping(&self, damping: Damping) -> Result<Model<F>, DynamicsError> {
        damping.validate()?;
        Ok(Model {
            oscillator: self.clone(),
            damping,
        })
    }
}

impl Oscillator {
    /// The paper's actuator with its 15.16 g block.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            actuator: Actuator::paper(),
            mass: 0.01516,
        }
    }

    /// The actuator.
    #[must_use]
    pub fn actuator(&self) -> &Actuator {
        &self.actuator
    }
}

/// An actuator with what its motion needs: the block mass and a damping law, that is an
/// [`Oscillator`] with a damping law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Model<F = Actuator> {
    #[serde(flatten)]
    oscillator: Oscillator<F>,
    damping: Damping,
}

impl<F: Films + Clone> Model<F> {
    /// A model of `films` with block mass M (`mass`, kg, finite and positive) and a damping
    /// law.
    pub fn new(films: F, mass: f64, damping: Damping) -> Result<Self, DynamicsError> {
        Oscillator::new(films, mass)?.with_damping(damping)
    }

    /// The films.
    #[must_use]
    pub fn films(&self) -> &F {
        self.oscillator.films()
    }

    /// M, the block mass, in kg.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.oscillator.mass()
    }

    /// The damping law.
    #[must_use]
    pub fn damping(&self) -> &Damping {
        &self.damping
    }

    /// The same model with another damping law.
    pub fn with_damping(&self, damping: Damping) -> Result<Self, DynamicsError> {
        self.oscillator.with_damping(damping)
    }

    /// The films and the mass without the damping law.
    #[must_use]
    pub fn oscillator(&self) -> Oscillator<F> {
        self.oscillator.clone()
    }
}

impl Model {
    /// The paper's actuator with its 15.16 g block and the damping of its Fig. 6,
    /// ζ = 0.181 N s/m.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            oscillator: Oscillator::paper(),
            damping: Damping::Constant(0.181),
        }
    }

    /// The actuator.
    #[must_use]
    pub fn actuator(&self) -> &Actuator {
        self.oscillator.actuator()
    }
}
