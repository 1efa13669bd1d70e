//! Analyses of viscoelastic actuators ([`ViscousModel`]): the static curve's two limits, creep
//! under a DC step, and the small-signal modes.
//!
//! - **Relaxed** (long-time) equilibrium: the branches carry no stress once relaxed, so it is
//!   the elastic equilibrium of the equilibrium spring alone ([`crate::statics::equilibrium`]);
//!   the static failure of a viscous film is that of its relaxed curve.
//! - **Instantaneous** equilibrium: the branches frozen at their reference state (z = 0), so
//!   each adds its spring about D0: the root of R(D, Φ) + Σβ Rβ(D, 0) above D0.
//! - **Creep**: a step to Φ from rest at D0 with the branches relaxed at D0; the block moves
//!   (after its ring-down) from the instantaneous towards the relaxed equilibrium.
//! - **Modes**: the eigenvalues of the (2 + 4 a branch)-state Jacobian at the relaxed
//!   equilibrium under a bias: one complex pair, the vibration (natural frequency |λ|/2π and
//!   damping ratio −Re λ/|λ|), and real modes, the branches' relaxations.
//! - **Dynamic stiffness** K*(iω): what the branches add to the stiffness and the damping at
//!   a frequency of the motion.
//! - **Periodic orbits** by shooting with the internal states ([`viscous_orbit`]) and by
//!   harmonic balance with them ([`viscous_harmonic_balance`]), with their Floquet
//!   multipliers, and frequency responses ([`viscous_response`]).

mod harmonic;
mod orbit;
mod steady;

pub use harmonic::{
    ViscousHarmonicOptions, ViscousHarmonicOrbit, ViscousProblem, viscous_harmonic_balance,
    viscous_harmonic_balance_in,
};
pub use orbit::{ViscousOrbit, ViscousShootingOptions, viscous_orbit};
pub use steady::{ViscousResponseOptions, viscous_response};

use std::f64::consts::TAU;

use dea_dynamics::{
    Drive, Sampling, SimulationOptions, SolverOptions, ViscousActuator, ViscousModel,
    ViscousTrajectory, simulate_viscous,
};
use dea_numerics::check;
use dea_numerics::roots::bisect;
use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::AnalysisError;
use crate::failure::{FailureOptions, check_below_failure};
use crate::statics::{EquilibriumOptions, equilibrium};

/// The instantaneous equilibrium under Φ (`voltage`, V): the position D (m) where the elastic
/// force and the branches frozen at their reference state balance.
pub fn instantaneous_equilibrium(
    viscous: &ViscousActuator,
    voltage: f64,
) -> Result<f64, AnalysisError> {
    let phi = check::finite("voltage", voltage)?;
    let a = viscous.actuator();
    let zero = vec![0.0; viscous.internal_states()];
    let force =
        |d: f64| -> Result<f64, AnalysisError> { Ok(viscous.restoring_force(d, phi, &zero)?) };
    let d0 = a.reference_position();
    let f0 = force(d0)?;
    // R ≤ 0 at D0 under a voltage (the Maxwell stress pulls the block up): the root lies
    // above, where the frozen springs and the passive film pull it back. A positive R at D0
    // is the round-off of the films' tensions there, which the voltage's pull is below (a
    // soak drew a film failing at 0.04 V, driven at half of it): the equilibrium is D0.
    if f0 >= 0.0 {
        return Ok(d0);
    }
    let (_, hi) = a.evaluable_travel();
    let f_hi = force(hi)?;
    if f_hi <= 0.0 {
        return Err(AnalysisError::NoInstantaneousEquilibrium { voltage: phi });
    }
    // bisect keeps g > 0 at the low end: g = −R.
    let (lo, hi) = bisect(
        |d| Ok::<_, AnalysisError>(-force(d)?),
        (d0, hi),
        -f0,
        1e-15 * hi,
        0.0,
    )?;
    Ok(0.5 * (lo + hi))
}

/// A creep run: the step response and its two ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Creep {
    /// Φ, in V.
    pub voltage: f64,
    /// The run from rest at D0, the branches relaxed at D0.
    pub run: ViscousTrajectory,
    /// The instantaneous equilibrium (branches frozen), in m.
    pub instantaneous: f64,
    /// The relaxed equilibrium (branches relaxed), in m.
    pub relaxed: f64,
}

/// The creep of `viscous` under a step to Φ (`voltage`, V) for `duration` (s), sampled at
/// `sample_rate` (Hz), integrated with `solver`. Errors for a voltage at or past the relaxed
/// curve's first failure.
pub fn creep(
    viscous: &ViscousModel,
    voltage: f64,
    duration: f64,
    sample_rate: f64,
    solver: &SolverOptions,
) -> Result<Creep, AnalysisError> {
    let phi = check::finite("voltage", voltage)?;
    let a = viscous.model().actuator();
    check_below_failure(a, phi, &FailureOptions::default())?;
    let relaxed = equilibrium(a, phi, &EquilibriumOptions::default())?.position;
    let instantaneous = instantaneous_equilibrium(viscous.film(), phi)?;
    let run = simulate_viscous(
        viscous,
        &Drive::Constant { voltage: phi },
        &Sampling::Rate {
            rate: sample_rate,
            duration,
        },
        &SimulationOptions {
            solver: *solver,
            ..SimulationOptions::default()
        },
        None,
    )?;
    if let Some(ev) = run.trajectory.event {
        return Err(AnalysisError::TransientStopped(ev));
    }
    Ok(Creep {
        voltage: phi,
        run,
        instantaneous,
        relaxed,
    })
}

/// The small-signal modes of a viscous actuator at its relaxed equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViscousModes {
    /// Φdc, in V.
    pub bias: f64,
    /// The relaxed equilibrium, in m.
    pub position: f64,
    /// |λ| / 2π of the vibration's complex pair, in Hz (the undamped natural frequency of the
    /// equivalent oscillator). Where the vibration is overdamped, that of the pair without
    /// the damping law (ζ = 0, the frequency at which ζ(f) was evaluated), or √(K/M) / 2π
    /// with K the relaxed stiffness where the branches alone overdamp it.
    pub frequency: f64,
    /// Im λ / 2π, the damped frequency, in Hz; `None` where the vibration is overdamped.
    pub damped_frequency: Option<f64>,
    /// −Re λ / |λ|, the damping ratio of the vibration (dashpots and ζ together); `None`
    /// where the vibration is overdamped (a ratio of at least 1: no complex pair).
    pub damping_ratio: Option<f64>,
    /// True where the vibration is overdamped: every eigenvalue is real, and the vibration's
    /// two are among `real_modes`.
    pub overdamped: bool,
    /// The real eigenvalues (1/s, negative for a stable film): the branches' relaxations.
    pub real_modes: Vec<f64>,
}

/// The modes of `viscous` under the bias Φdc (`bias`, V), from the eigenvalues of its
/// Jacobian at the relaxed equilibrium with the branches relaxed there. A damping law that
/// depends on frequency is evaluated at the vibration's own frequency (by fixed point).
pub fn viscous_modes(viscous: &ViscousModel, bias: f64) -> Result<ViscousModes, AnalysisError> {
    let phi = check::finite("bias", bias)?;
    let model = viscous.model();
    let a = model.actuator();
    check_below_failure(a, phi, &FailureOptions::default())?;
    let eq = equilibrium(a, phi, &EquilibriumOptions::default())?;
    let z = viscous.relaxed_at(eq.position)?;
    let b = viscous.branch_forces(eq.position, &z)?;
    let n = 2 + z.len();
    let m = model.mass();
    let modes = |zeta: f64| -> Result<Vec<faer::complex::Complex<f64>>, AnalysisError> {
        let mut j = Mat::<f64>::zeros(n, n);
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -(eq.stiffness + b.d_position) / m;
        j[(1, 1)] = -zeta / m;
        for i in 0..z.len() {
            j[(1, 2 + i)] = -b.d_internal[i] / m;
            j[(2 + i, 0)] = b.rates_d_position[i];
            let first = i - i % 2;
            j[(2 + i, 2 + first)] = b.rates_d_internal[i][0];
            j[(2 + i, 3 + first)] = b.rates_d_internal[i][1];
        }
        j.eigenvalues()
            .map_err(|_| AnalysisError::ViscousEigenvalues { size: n })
    };
    let pair = |l: &[faer::complex::Complex<f64>]| {
        l.iter()
            .copied()
            .filter(|c| c.im > 0.0)
            .max_by(|p, q| p.im.total_cmp(&q.im))
    };
    let stiffness = eq.stiffness + b.d_position;
    if stiffness.is_nan() || stiffness <= 0.0 {
        return Err(AnalysisError::Unstable {
            position: eq.position,
            stiffness,
        });
    }
    // Without the damping law (ζ = 0): the frequency at which ζ(f) is first evaluated. The
    // fixed point starts there, not at 0 Hz, where Eq. 12's 68 N s/m overdamps the film and
    // leaves no frequency to go on from.
    let undamped = modes(0.0)?;
    let start = pair(&undamped).map_or((stiffness / m).sqrt(), |p| p.re.hypot(p.im)) / TAU;
    let damping = model.damping();
    let mut zeta = damping.at_frequency(start);
    let mut lambdas = modes(zeta)?;
    if damping.depends_on_frequency() {
        // ζ at the damped frequency of the pair it gives, at most 50 times (a contraction
        // for the laws in use: some ten iterations to 1e-12); an overdamped vibration ends it.
        for _ in 0..50 {
            let Some(p) = pair(&lambdas) else { break };
            let next = damping.at_frequency(p.im / TAU);
            if (next - zeta).abs() <= 1e-12 * zeta.abs().max(1e-300) {
                break;
            }
            zeta = next;
            lambdas = modes(zeta)?;
        }
    }
    let mut real_modes: Vec<f64> = lambdas
        .iter()
        .filter(|c| c.im == 0.0)
        .map(|c| c.re)
        .collect();
    real_modes.sort_by(f64::total_cmp);
    let (frequency, damped_frequency, damping_ratio) = match pair(&lambdas) {
        Some(p) => {
            let r = p.re.hypot(p.im);
            (r / TAU, Some(p.im / TAU), Some(-p.re / r))
        }
        None => (start, None, None),
    };
    Ok(ViscousModes {
        bias: phi,
        position: eq.position,
        frequency,
        overdamped: damped_frequency.is_none(),
        damped_frequency,
        damping_ratio,
        real_modes,
    })
}

/// The dynamic stiffness of the film about its relaxed equilibrium at one frequency of the
/// motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicStiffness {
    /// The motion's frequency, in Hz (twice the drive's for an unbiased sine).
    pub frequency: f64,
    /// Re K*(ω), the storage stiffness, in N/m: the relaxed stiffness at ω → 0, the frozen
    /// one at ω → ∞.
    pub storage: f64,
    /// Im K*(ω), the loss stiffness, in N/m.
    pub loss: f64,
    /// Im K*(ω) / ω, the damping coefficient the branches add to ζ, in N s/m.
    pub equivalent_damping: f64,
}

/// K*(s) of the linearised force balance at the relaxed equilibrium under Φdc (`bias`, V):
/// δR = K*(s) δD for a motion δD e^(st), the branches' states following. With the internal
/// block A (2 × 2 a branch and film) and its couplings a (to D) and c (into R),
/// K*(s) = k + ∂Rβ/∂D + c (sI − A)⁻¹ a. Returns (Re, Im) of K*(s) for s = (Re, Im).
pub fn complex_stiffness(
    viscous: &ViscousModel,
    bias: f64,
    s: (f64, f64),
) -> Result<(f64, f64), AnalysisError> {
    let phi = check::finite("bias", bias)?;
    let a = viscous.model().actuator();
    check_below_failure(a, phi, &FailureOptions::default())?;
    let eq = equilibrium(a, phi, &EquilibriumOptions::default())?;
    let z = viscous.relaxed_at(eq.position)?;
    let b = viscous.branch_forces(eq.position, &z)?;
    let (sr, si) = s;
    let (mut re, mut im) = (eq.stiffness + b.d_position, 0.0);
    for pair in (0..z.len()).step_by(2) {
        // (sI − A) x = a for the pair, by Cramer's rule in complex arithmetic.
        let [a11, a12] = b.rates_d_internal[pair];
        let [a21, a22] = b.rates_d_internal[pair + 1];
        let (m11, m12, m21, m22) = ((sr - a11, si), (-a12, 0.0), (-a21, 0.0), (sr - a22, si));
        let mul = |p: (f64, f64), q: (f64, f64)| (p.0 * q.0 - p.1 * q.1, p.0 * q.1 + p.1 * q.0);
        let sub = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0, p.1 - q.1);
        let det = sub(mul(m11, m22), mul(m12, m21));
        let n2 = det.0 * det.0 + det.1 * det.1;
        let div = |p: (f64, f64)| {
            (
                (p.0 * det.0 + p.1 * det.1) / n2,
                (p.1 * det.0 - p.0 * det.1) / n2,
            )
        };
        let (r1, r2) = (
            (b.rates_d_position[pair], 0.0),
            (b.rates_d_position[pair + 1], 0.0),
        );
        let x1 = div(sub(mul(r1, m22), mul(m12, r2)));
        let x2 = div(sub(mul(m11, r2), mul(m21, r1)));
        re += b.d_internal[pair] * x1.0 + b.d_internal[pair + 1] * x2.0;
        im += b.d_internal[pair] * x1.1 + b.d_internal[pair + 1] * x2.1;
    }
    Ok((re, im))
}

/// The dynamic stiffness at each motion frequency of `frequencies` (Hz, positive) under
/// Φdc (`bias`, V): how much stiffness and damping the branches add at that frequency.
pub fn dynamic_stiffness(
    viscous: &ViscousModel,
    bias: f64,
    frequencies: &[f64],
) -> Result<Vec<DynamicStiffness>, AnalysisError> {
    frequencies
        .iter()
        .map(|&f| {
            let f = check::positive("frequency", f)?;
            let w = TAU * f;
            let (storage, loss) = complex_stiffness(viscous, bias, (0.0, w))?;
            Ok(DynamicStiffness {
                frequency: f,
                storage,
                loss,
                equivalent_damping: loss / w,
            })
        })
        .collect()
}

/// The instantaneous static path of a viscous actuator: the branches frozen at their
/// reference state (z = 0), so the holding voltage is Φ(D) = √(−(r0 + Rβ(D, 0)) / r1) and the
/// active film's tension includes the frozen branches' hoop stress.
#[derive(Debug, Clone, Copy)]
pub struct InstantaneousPath<'a>(pub &'a ViscousActuator);

impl crate::failure::StaticPath for InstantaneousPath<'_> {
    fn span(&self) -> (f64, f64) {
        let a = self.0.actuator();
        (a.reference_position(), a.evaluable_travel().1)
    }

    fn point(&self, position: f64) -> Result<crate::failure::PathPoint, AnalysisError> {
        use dea_material::StrainEnergy;
        let v = self.0;
        let a = v.actuator();
        let s = a.split(position)?;
        let zero = vec![0.0; v.internal_states()];
        let b = v.branch_forces(position, &zero)?;
        let mechanical = s.mechanical + b.force;
        let phi = if mechanical > 0.0 && s.electrical < 0.0 {
            (-mechanical / s.electrical).sqrt()
        } else {
            0.0
        };
        let critical = a.critical_voltages_of(&s.active)?;
        let c = &s.active;
        let [_, w2] = a
            .material()
            .elastic()
            .gradient(c.radial_stretch, c.hoop_stretch)
            .map_err(AnalysisError::Material)?;
        let tension = c.hoop_stretch * w2 + b.active_hoop_stress;
        let h = a.geometry().thickness() / (c.radial_stretch * c.hoop_stretch);
        let loss_of_tension = if tension > 0.0 {
            h * (tension / a.material().permittivity()).sqrt()
        } else {
            0.0
        };
        Ok(crate::failure::PathPoint {
            voltage: phi,
            loss_of_tension,
            breakdown: critical.breakdown,
            stiffness: s.stiffness(phi) + b.d_position,
            places: None,
        })
    }
}

/// The first failure on the instantaneous static path (branches frozen): the failure of a
/// voltage applied faster than the branches relax. The relaxed film's is
/// [`crate::failure::failure`] of the actuator.
pub fn instantaneous_failure(
    viscous: &ViscousActuator,
    options: &FailureOptions,
) -> Result<crate::failure::Failure, AnalysisError> {
    crate::failure::first_failure(&InstantaneousPath(viscous), options)
}

/// The moduli of the eigenvalues of a monodromy matrix (rows), largest first.
pub(crate) fn monodromy_moduli(jacobian: &[Vec<f64>]) -> Result<Vec<f64>, AnalysisError> {
    let n = jacobian.len();
    let monodromy = Mat::<f64>::from_fn(n, n, |r, c| jacobian[r][c]);
    let mut moduli: Vec<f64> = monodromy
        .eigenvalues()
        .map_err(|_| AnalysisError::ViscousEigenvalues { size: n })?
        .iter()
        .map(|c| c.re.hypot(c.im))
        .collect();
    moduli.sort_by(|p, q| q.total_cmp(p));
    Ok(moduli)
}
