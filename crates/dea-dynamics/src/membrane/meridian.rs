//! The membrane equations along the meridian as an ODE in ρ = R/R_b, and one shot of them
//! from the block's rim to the frame with dea-ode's DOP853.

use std::cell::RefCell;

use dea_material::{ElasticModel, MaterialError, StrainEnergy};
use dea_ode::{End, Ode, Settings, rk8};

use super::{MembraneError, MembraneFilm, Slack, Start};

/// The state along the meridian, in ρ = R/R_b (R_b = B/λ, the frame's reference radius):
/// λ1, λ2, φ, the drop ∫ λ1 sin φ dρ (in units of R_b) and the energy ∫ ρ W̃/μ dρ.
pub(super) const STATES: usize = 5;

/// The membrane equations of a film at one voltage, in ρ.
struct Meridian<'f> {
    film: &'f MembraneFilm,
    /// ε Φ² / H0², in Pa.
    maxwell: f64,
    failed: RefCell<Option<Slack>>,
}

/// W̃ at (λ1, λ2) and what the meridian needs of it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Nominal {
    /// The nominal stresses s1 = ∂W̃/∂λ1, s2 = ∂W̃/∂λ2, in Pa.
    pub(super) s1: f64,
    pub(super) s2: f64,
    /// ∂s1/∂λ1 and ∂s1/∂λ2, in Pa.
    pub(super) s11: f64,
    pub(super) s12: f64,
    /// W̃ itself, in J/m³.
    pub(super) energy: f64,
}

/// W̃ = W − (ε/2) Φ² λ1² λ2² / H0² at (λ1, λ2), `maxwell` being ε Φ² / H0².
pub(super) fn nominal(
    elastic: &ElasticModel,
    maxwell: f64,
    l1: f64,
    l2: f64,
) -> Result<Nominal, MaterialError> {
    let d = elastic.energy_and_derivatives(l1, l2)?;
    let [w1, w2] = d.gradient;
    Ok(Nominal {
        s1: w1 - maxwell * l1 * l2 * l2,
        s2: w2 - maxwell * l1 * l1 * l2,
        s11: d.second_11 - maxwell * l2 * l2,
        s12: d.second_12 - 2.0 * maxwell * l1 * l2,
        energy: d.energy - 0.5 * maxwell * (l1 * l2).powi(2),
    })
}

impl Meridian<'_> {
    fn fail(&self, why: Slack) {
        let mut failed = self.failed.borrow_mut();
        if failed.is_none() {
            *failed = Some(why);
        }
    }
}

impl Ode<STATES> for Meridian<'_> {
    fn derivative(&self, rho: f64, y: &[f64; STATES], dy: &mut [f64; STATES]) {
        let [l1, l2, phi, _, _] = *y;
        let film = self.film;
        let Nominal {
            s1,
            s2,
            s11,
            s12,
            energy,
        } = match nominal(&film.elastic, self.maxwell, l1, l2) {
            Ok(n) => n,
            Err(e) => {
                self.fail(Slack::Material(e));
                *dy = [0.0; STATES];
                return;
            }
        };
        if s1 <= 0.0 {
            self.fail(Slack::MeridionalStress);
        } else if s11 <= 0.0 {
            self.fail(Slack::MeridionalStiffness);
        }
        let (sin, cos) = phi.sin_cos();
        let dl2 = (l1 * cos - l2) / rho;
        let dl1 = (s2 * cos - s1 - rho * s12 * dl2) / (rho * s11);
        *dy = [
            dl1,
            dl2,
            -s2 * sin / (rho * s1),
            l1 * sin,
            rho * energy / film.elastic.shear_modulus(),
        ];
    }

    fn roots(&self, _: f64, _: &[f64; STATES], _: &mut [f64]) {}

    fn failed(&self) -> bool {
        self.failed.borrow().is_some()
    }
}

/// What one shot from the block's rim gives at the frame.
pub(super) struct Shot {
    /// λ2 at the frame less λ, and D/R_b less the drop.
    pub(super) residual: [f64; 2],
    /// The energy integral ∫ ρ W̃/μ dρ.
    pub(super) energy: f64,
}

impl MembraneFilm {
    fn settings(tolerance: f64) -> Settings {
        Settings {
            rtol: tolerance,
            atol: tolerance,
            max_steps: 100_000,
            ..Settings::default()
        }
    }

    /// The state at the block's rim for the unknowns `start`.
    pub(super) fn initial(&self, start: Start) -> [f64; STATES] {
        [
            start.meridional_stretch,
            self.prestretch,
            start.slope,
            0.0,
            0.0,
        ]
    }

    /// Integrates from the block's rim to the frame, handing the state at each ρ of
    /// `samples` (increasing, inside the span) to `sample`.
    pub(super) fn integrate(
        &self,
        deflection: f64,
        voltage: f64,
        start: Start,
        tolerance: f64,
        samples: &[f64],
        sample: &mut dyn FnMut(f64, [f64; STATES]),
    ) -> Result<[f64; STATES], MembraneError> {
        let ode = Meridian {
            film: self,
            maxwell: self.maxwell(voltage),
            failed: RefCell::new(None),
        };
        let y0 = self.initial(start);
        let mut last = y0;
        let mut next = 0;
        let (end, _) = rk8::integrate(
            &ode,
            &Self::settings(tolerance),
            y0,
            self.rho_inner(),
            1.0,
            &mut |rho, at| {
                while next < samples.len() && samples[next] <= rho {
                    sample(samples[next], at(samples[next]));
                    next += 1;
                }
                last = at(rho);
            },
        )?;
        if let Some(reason) = ode.failed.into_inner() {
            return Err(MembraneError::NoTautMembrane {
                deflection,
                voltage,
                reason,
            });
        }
        match end {
            End::Reached => Ok(last),
            End::Failed { .. } | End::Root { .. } | End::Paused { .. } => {
                Err(MembraneError::NoTautMembrane {
                    deflection,
                    voltage,
                    reason: Slack::MeridionalStress,
                })
            }
        }
    }

    pub(super) fn shoot(
        &self,
        deflection: f64,
        voltage: f64,
        start: Start,
        tolerance: f64,
    ) -> Result<Shot, MembraneError> {
        let y = self.integrate(deflection, voltage, start, tolerance, &[], &mut |_, _| {})?;
        Ok(Shot {
            residual: [
                y[1] - self.prestretch,
                deflection / self.reference_outer() - y[3],
            ],
            energy: y[4],
        })
    }
}
