//! Two membrane films on one block: the push-pull actuator with its films' own shape in place
//! of the paper's cones. The active film (under Φ) is deflected by D, the passive one by
//! L0 − D; the restoring force on the block is R(D, Φ) = F_a(D, Φ) − F_p(L0 − D, 0), as the
//! cone's R = M G of Eq. 8, its stiffness ∂R/∂D = k_a(D) + k_p(L0 − D), and its equilibria are
//! its roots in D.

use dea_geometry::Geometry;
use dea_material::Material;
use dea_numerics::roots::newton_bracketed;

use super::{MembraneEquilibrium, MembraneError, MembraneFilm, MembraneOptions, Place};

/// The push-pull actuator with membrane films.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneActuator {
    active: MembraneFilm,
    passive: MembraneFilm,
    support_length: f64,
}

/// How a membrane actuator first fails on its static path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MembraneFailureMode {
    /// A true stress of the active film reaches zero somewhere on it: it wrinkles there.
    LossOfTension,
    /// The field reaches the breakdown law of Eq. 10, applied pointwise, somewhere on the
    /// active film.
    ElectricalBreakdown,
}

/// The first failure of a membrane actuator's static path, from Φ = 0 up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneFailure {
    /// The mode.
    pub mode: MembraneFailureMode,
    /// The critical voltage, in V.
    pub voltage: f64,
    /// The equilibrium there (the last one that holds, within the voltage's tolerance).
    pub balance: MembraneBalance,
    /// Where on the active film it fails.
    pub place: Place,
}

/// The two films in equilibrium with the block at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneBalance {
    /// D, in m.
    pub position: f64,
    /// Φ, in V.
    pub voltage: f64,
    /// The active film at D under Φ.
    pub active: MembraneEquilibrium,
    /// The passive film at L0 − D.
    pub passive: MembraneEquilibrium,
    /// R = F_a − F_p, in N: positive pulls the block back towards the active frame.
    pub restoring_force: f64,
    /// ∂R/∂D, in N/m.
    pub stiffness: f64,
}

impl MembraneActuator {
    /// The actuator of `geometry` (A, B, L0, H0 and both pre-stretches) with films of
    /// `material`.
    ///
    /// # Errors
    /// As [`MembraneFilm::new`].
    pub fn new(geometry: &Geometry, material: &Material) -> Result<Self, MembraneError> {
        let film = |prestretch| {
            MembraneFilm::new(
                material,
                geometry.thickness(),
                prestretch,
                geometry.block_radius(),
                geometry.frame_radius(),
            )
        };
        Ok(Self {
            active: film(geometry.active_prestretch())?,
            passive: film(geometry.passive_prestretch())?,
            support_length: geometry.support_length(),
        })
    }

    /// The active film.
    #[must_use]
    pub fn active(&self) -> &MembraneFilm {
        &self.active
    }

    /// The passive film.
    #[must_use]
    pub fn passive(&self) -> &MembraneFilm {
        &self.passive
    }

    /// The two films at D (`position`, m) under Φ (`voltage`, V), each started from `near`'s
    /// film where given (a neighbouring balance).
    ///
    /// # Errors
    /// As [`MembraneFilm::solve`]: a position outside (0, L0) is refused naming `position`.
    pub fn balance(
        &self,
        position: f64,
        voltage: f64,
        options: &MembraneOptions,
        near: Option<&MembraneBalance>,
    ) -> Result<MembraneBalance, MembraneError> {
        let l0 = self.support_length;
        if !(position > 0.0 && position < l0) {
            return Err(dea_numerics::ParameterError::new(
                "position",
                position,
                "inside the travel, 0 < D < L0",
            )
            .into());
        }
        let active = self
            .active
            .solve(position, voltage, options, near.map(|b| b.active.start))?;
        let passive =
            self.passive
                .solve(l0 - position, 0.0, options, near.map(|b| b.passive.start))?;
        let k =
            self.active.stiffness(&active, options)? + self.passive.stiffness(&passive, options)?;
        Ok(MembraneBalance {
            position,
            voltage,
            restoring_force: active.force - passive.force,
            stiffness: k,
            active,
            passive,
        })
    }

    /// The first failure of the static path: the voltage is raised from 0 in steps of a
    /// twentieth of the flat active film's breakdown voltage, each equilibrium started from
    /// the last, until the active film's least true stress falls to zero or its field reaches
    /// the breakdown law anywhere (`MembraneFilm::local_margins`, 65 points), or the film can
    /// no longer be taut; the step that crosses is then halved down to 10⁻⁷ of the voltage.
    ///
    /// # Errors
    /// As [`MembraneActuator::equilibrium`] at a voltage below the failure.
    pub fn first_failure(
        &self,
        options: &MembraneOptions,
    ) -> Result<MembraneFailure, MembraneError> {
        const POINTS: usize = 65;
        const MAX_STEPS: usize = 10_000;
        type Checked = (MembraneBalance, Option<(MembraneFailureMode, Place)>);
        // Whether the path holds at `voltage`: the balance and, where it has failed, how.
        let check =
            |voltage: f64, near: &MembraneBalance| -> Result<Option<Checked>, MembraneError> {
                let b = match self.equilibrium_near(voltage, options, Some(near)) {
                    Ok(b) => b,
                    Err(MembraneError::NoTautMembrane { .. }) => return Ok(None),
                    Err(e) => return Err(e),
                };
                let m = self
                    .active
                    .local_margins(&b.active, POINTS, options.tolerance)?;
                let failed = if m.least_stress <= 0.0 {
                    Some((MembraneFailureMode::LossOfTension, m.least_stress_at))
                } else if m.breakdown_ratio >= 1.0 {
                    Some((MembraneFailureMode::ElectricalBreakdown, m.breakdown_at))
                } else {
                    None
                };
                Ok(Some((b, failed)))
            };
        let step = 0.05 * self.active.flat_breakdown_voltage()?;
        let mut lo = (0.0, self.equilibrium(0.0, options)?);
        let mut hi = None;
        for k in 1..=MAX_STEPS {
            #[allow(clippy::cast_precision_loss)]
            let v = step * k as f64;
            match check(v, &lo.1)? {
                Some((b, None)) => lo = (v, b),
                other => {
                    hi = Some((v, other));
                    break;
                }
            }
        }
        let Some(mut hi) = hi else {
            return Err(MembraneError::NoEquilibrium {
                voltage: step * 1e4,
            });
        };
        while hi.0 - lo.0 > 1e-7 * hi.0 {
            let v = 0.5 * (lo.0 + hi.0);
            match check(v, &lo.1)? {
                Some((b, None)) => lo = (v, b),
                other => hi = (v, other),
            }
        }
        // How it failed: as the crossing's end says, or (a film that can no longer be taut)
        // by loss of tension where the last taut one was least tense.
        let (mode, place) = match hi.1 {
            Some((_, Some(how))) => how,
            _ => {
                let m = self
                    .active
                    .local_margins(&lo.1.active, POINTS, options.tolerance)?;
                (MembraneFailureMode::LossOfTension, m.least_stress_at)
            }
        };
        Ok(MembraneFailure {
            mode,
            voltage: hi.0,
            balance: lo.1,
            place,
        })
    }

    /// The equilibrium under Φ (`voltage`, V): the root of R in D inside the travel, by
    /// Newton's method safeguarded by the travel, each balance started from the last.
    ///
    /// # Errors
    /// As [`MembraneActuator::balance`]; [`MembraneError::NoEquilibrium`] where the root
    /// lies at an end of the travel (R does not change sign inside it).
    pub fn equilibrium(
        &self,
        voltage: f64,
        options: &MembraneOptions,
    ) -> Result<MembraneBalance, MembraneError> {
        self.equilibrium_near(voltage, options, None)
    }

    /// [`MembraneActuator::equilibrium`], its films started from `near`'s.
    fn equilibrium_near(
        &self,
        voltage: f64,
        options: &MembraneOptions,
        near: Option<&MembraneBalance>,
    ) -> Result<MembraneBalance, MembraneError> {
        let l0 = self.support_length;
        let edge = 1e-6 * l0;
        let mut last: Option<MembraneBalance> = near.copied();
        let root = newton_bracketed(
            |d| {
                let b = self.balance(d, voltage, options, last.as_ref())?;
                last = Some(b);
                Ok::<_, MembraneError>((b.restoring_force, b.stiffness))
            },
            (edge, l0 - edge),
            1e-3 * options.tolerance.sqrt() * l0,
            60,
        )?;
        if !(root > 2.0 * edge && root < l0 - 2.0 * edge) {
            return Err(MembraneError::NoEquilibrium { voltage });
        }
        self.balance(root, voltage, options, last.as_ref())
    }
}
