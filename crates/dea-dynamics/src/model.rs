//! The models of a motion: an [`Oscillator`] is an actuator with its block mass, what the
//! small-signal (undamped) questions need; a [`Model`] adds a damping law, what a motion needs.
//! Static work needs only the [`Actuator`]; the mass and damping enter where time does.

use dea_numerics::check;
use serde::Serialize;

use crate::{Actuator, Damping, DynamicsError};

/// An actuator with its block mass M: what a natural frequency needs, without a damping law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Oscillator {
    actuator: Actuator,
    mass: f64,
}

impl Oscillator {
    /// `actuator` with block mass M (`mass`, kg, finite and positive).
    pub fn new(actuator: Actuator, mass: f64) -> Result<Self, DynamicsError> {
        Ok(Self {
            actuator,
            mass: check::positive("mass", mass)?,
        })
    }

    /// The paper's actuator with its 15.16 g block.
    #[must_use]
    pub fn paper() -> Self {
        Model::paper().oscillator()
    }

    /// The actuator.
    #[must_use]
    pub fn actuator(&self) -> &Actuator {
        &self.actuator
    }

    /// M, the block mass, in kg.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The model of this oscillator's motion with a damping law.
    pub fn with_damping(&self, damping: Damping) -> Result<Model, DynamicsError> {
        Model::new(self.actuator, self.mass, damping)
    }
}

/// An actuator with what its motion needs: the block mass and a damping law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Model {
    pub(crate) actuator: Actuator,
    pub(crate) mass: f64,
    pub(crate) damping: Damping,
}

impl Model {
    /// A model of `actuator` with block mass M (`mass`, kg, finite and positive) and a damping
    /// law.
    pub fn new(actuator: Actuator, mass: f64, damping: Damping) -> Result<Self, DynamicsError> {
        let mass = check::positive("mass", mass)?;
        damping.validate()?;
        Ok(Self {
            actuator,
            mass,
            damping,
        })
    }

    /// The paper's actuator with its 15.16 g block and the damping of its Fig. 6,
    /// ζ = 0.181 N s/m.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            actuator: Actuator::paper(),
            mass: 0.01516,
            damping: Damping::Constant(0.181),
        }
    }

    /// The same model with another damping law.
    pub fn with_damping(&self, damping: Damping) -> Result<Self, DynamicsError> {
        Self::new(self.actuator, self.mass, damping)
    }

    /// The actuator.
    #[must_use]
    pub fn actuator(&self) -> &Actuator {
        &self.actuator
    }

    /// M, the block mass, in kg.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The damping law.
    #[must_use]
    pub fn damping(&self) -> &Damping {
        &self.damping
    }

    /// The actuator and the mass without the damping law.
    #[must_use]
    pub fn oscillator(&self) -> Oscillator {
        Oscillator {
            actuator: self.actuator,
            mass: self.mass,
        }
    }
}
