//! Two membrane films on one block: the push-pull actuator with its films' own shape in place
//! of the paper's cones. The active film (under Φ) is deflected by D, the passive one by
//! L0 − D; the restoring force on the block is R(D, Φ) = F_a(D, Φ) − F_p(L0 − D, 0), as the
//! cone's R = M G of Eq. 8, its stiffness ∂R/∂D = k_a(D) + k_p(L0 − D), and its equilibria are
//! its roots in D. Its first failure on the static path is `dea_analysis::failure`'s, the walk
//! written once for both shapes.

use dea_geometry::Geometry;
use dea_material::Material;
use dea_numerics::roots::newton_bracketed;

use super::{MembraneEquilibrium, MembraneError, MembraneFilm, MembraneOptions};

/// The push-pull actuator with membrane films.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembraneActuator {
    active: MembraneFilm,
    passive: MembraneFilm,
    support_length: f64,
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

    /// L0, the support length, in m.
    #[must_use]
    pub fn support_length(&self) -> f64 {
        self.support_length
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

    /// The active film's capacitance C and its slopes ∂C/∂D and ∂C/∂(Φ²) with the block at D
    /// (`position`, m) under Φ (`voltage`, V) ([`MembraneFilm::capacitance`]): the first by a
    /// central difference over 1e-5 L0, the second over 1 % of Φ² (or of (100 V)² near
    /// zero; forward where Φ² is smaller than that), each to about 1e-5 relative.
    ///
    /// # Errors
    /// As [`MembraneFilm::solve`] at the neighbouring positions and voltages.
    pub fn capacitance(
        &self,
        position: f64,
        voltage: f64,
        options: &MembraneOptions,
    ) -> Result<crate::Capacitance, MembraneError> {
        let film = &self.active;
        let at = |d: f64, phi: f64, start| -> Result<(f64, super::Start), MembraneError> {
            let e = film.solve(d, phi, options, start)?;
            Ok((film.capacitance(&e, options.tolerance)?, e.start))
        };
        let (c, start) = at(position, voltage, None)?;
        let h = 1e-5 * self.support_length;
        let (above, _) = at(position + h, voltage, Some(start))?;
        let (below, _) = at(position - h, voltage, Some(start))?;
        let u = voltage * voltage;
        let du = 0.01 * u.max(1e4);
        let (hi, _) = at(position, (u + du).sqrt(), Some(start))?;
        let voltage_slope = if u >= du {
            let (lo, _) = at(position, (u - du).sqrt(), Some(start))?;
            (hi - lo) / (2.0 * du)
        } else {
            (hi - c) / du
        };
        Ok(crate::Capacitance {
            capacitance: c,
            slope: (above - below) / (2.0 * h),
            voltage_slope,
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
