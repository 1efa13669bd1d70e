//! The actuator's standard characterisation (Carpi et al., "Standards for dielectric
//! elastomer transducers", 2015), the electrical half beside the mechanical: along the static
//! curve the capacitance, the charge, the blocked force and the force–stroke line, with the
//! capacitance's sensitivity to position for self-sensing; over a periodic orbit the energy
//! the source delivers, the power, the current and the harmonic distortion of the motion.
//!
//! The capacitance is the one consistent with the force balance's energy
//! ([`dea_dynamics::Actuator::capacitance`]): the electrostatic part of the restoring force is
//! −½ Φ² dC/dD. The charge is Q = C Φ and the current i = dQ/dt = C dΦ/dt + Φ C′(D) Ḋ (a
//! membrane's C also changes with Φ at a fixed D, which adds 2Φ² ∂C/∂(Φ²) dΦ/dt).
//! Without a circuit the film's voltage is the drive's, so over a period the energy the
//! source delivers, ∮ Φ i dt, is what the damping dissipates, ∮ ζ Ḋ² dt: each cycle reports
//! both and their difference.

use std::f64::consts::TAU;

use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};
use dea_dynamics::{Actuator, Capacitance, Model};
use dea_numerics::check;
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::failure::{Failure, FailureOptions, MembranePath, failure, first_failure};
use crate::films::{SteadyFilms, SteadyMembrane};
use crate::forcing::SineForcing;
use crate::harmonic::{HarmonicOptions, HarmonicOrbit, harmonic_balance};
use crate::statics::{EquilibriumOptions, equilibrium};

/// What the characterisation needs of a film model: its static balance, its capacitance and
/// its first failure, by direct evaluation (the cone's closed forms, a membrane's solves).
pub trait CharacterisedFilms {
    /// D0, the rest position without a voltage, in m.
    ///
    /// # Errors
    /// Where there is none.
    fn rest_position(&self) -> Result<f64, AnalysisError>;
    /// The static equilibrium's D under Φ (`voltage`, V), in m.
    ///
    /// # Errors
    /// Where there is none.
    fn equilibrium_at(&self, voltage: f64) -> Result<f64, AnalysisError>;
    /// R(D, Φ), in N.
    ///
    /// # Errors
    /// Where the films cannot be evaluated.
    fn restoring_force_at(&self, position: f64, voltage: f64) -> Result<f64, AnalysisError>;
    /// C and dC/dD at (D, Φ).
    ///
    /// # Errors
    /// Where the active film cannot be evaluated.
    fn capacitance_at(&self, position: f64, voltage: f64) -> Result<Capacitance, AnalysisError>;
    /// The first failure on the static path.
    ///
    /// # Errors
    /// As the failure walk.
    fn first_static_failure(&self) -> Result<Failure, AnalysisError>;
}

impl CharacterisedFilms for Actuator {
    fn rest_position(&self) -> Result<f64, AnalysisError> {
        Ok(self.reference_position())
    }
    fn equilibrium_at(&self, voltage: f64) -> Result<f64, AnalysisError> {
        Ok(equilibrium(self, voltage, &EquilibriumOptions::default())?.position)
    }
    fn restoring_force_at(&self, position: f64, voltage: f64) -> Result<f64, AnalysisError> {
        Ok(self.restoring_force(position, voltage)?)
    }
    fn capacitance_at(&self, position: f64, _voltage: f64) -> Result<Capacitance, AnalysisError> {
        Ok(self.capacitance(position)?)
    }
    fn first_static_failure(&self) -> Result<Failure, AnalysisError> {
        failure(self, &FailureOptions::default())
    }
}

impl CharacterisedFilms for MembraneActuator {
    fn rest_position(&self) -> Result<f64, AnalysisError> {
        self.equilibrium_at(0.0)
    }
    fn equilibrium_at(&self, voltage: f64) -> Result<f64, AnalysisError> {
        Ok(self
            .equilibrium(voltage, &MembraneOptions::default())?
            .position)
    }
    fn restoring_force_at(&self, position: f64, voltage: f64) -> Result<f64, AnalysisError> {
        let b = self.balance(position, voltage, &MembraneOptions::default(), None)?;
        Ok(b.restoring_force)
    }
    fn capacitance_at(&self, position: f64, voltage: f64) -> Result<Capacitance, AnalysisError> {
        Ok(self.capacitance(position, voltage, &MembraneOptions::default())?)
    }
    fn first_static_failure(&self) -> Result<Failure, AnalysisError> {
        let path = MembranePath::new(self, MembraneOptions::default())?;
        first_failure(&path, &FailureOptions::default())
    }
}

/// The membrane's films in motion answer by their actuator's direct solves, with their static
/// failure walked once.
impl CharacterisedFilms for SteadyMembrane {
    fn rest_position(&self) -> Result<f64, AnalysisError> {
        self.actuator().rest_position()
    }
    fn equilibrium_at(&self, voltage: f64) -> Result<f64, AnalysisError> {
        self.actuator().equilibrium_at(voltage)
    }
    fn restoring_force_at(&self, position: f64, voltage: f64) -> Result<f64, AnalysisError> {
        self.actuator().restoring_force_at(position, voltage)
    }
    fn capacitance_at(&self, position: f64, voltage: f64) -> Result<Capacitance, AnalysisError> {
        self.actuator().capacitance_at(position, voltage)
    }
    fn first_static_failure(&self) -> Result<Failure, AnalysisError> {
        self.static_failure()
    }
}

/// One point of the static characterisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticPoint {
    /// Φ, in V.
    pub voltage: f64,
    /// D at the equilibrium, in m.
    pub position: f64,
    /// D − D0, the free stroke, in m.
    pub displacement: f64,
    /// C at the equilibrium, in F.
    pub capacitance: f64,
    /// Q = C Φ, in C.
    pub charge: f64,
    /// The force that holds the block at its rest position D0 under Φ, −R(D0, Φ), in N:
    /// positive in the direction of the stroke.
    pub blocked_force: f64,
    /// dC/dD at the equilibrium, in F/m: the self-sensing sensitivity.
    pub capacitance_slope: f64,
    /// The position a capacitance noise of [`StaticOptions::capacitance_noise`] resolves,
    /// δC / |dC/dD|, in m.
    pub position_resolution: f64,
    /// The force–stroke line under Φ: (D − D0 in m, the force −R(D, Φ) in N that holds the
    /// block there), from the blocked position D0 to the free stroke.
    pub force_stroke: Vec<[f64; 2]>,
}

/// Options of the static characterisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StaticOptions {
    /// The capacitance noise δC of a measurement, in F (by default 1 pF).
    pub capacitance_noise: f64,
    /// Points of each force–stroke line, at least 2 (by default 11).
    pub line_points: usize,
}

impl Default for StaticOptions {
    fn default() -> Self {
        Self {
            capacitance_noise: 1e-12,
            line_points: 11,
        }
    }
}

impl StaticOptions {
    /// Checks each option by its name.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        check::positive("capacitance_noise", self.capacitance_noise)?;
        check::count(
            "line_points",
            self.line_points,
            2,
            10_000,
            "from 2 to 10000",
        )?;
        Ok(())
    }
}

/// The static characterisation of `actuator` at each of `voltages` (V): a voltage at or past
/// the first failure on the static path has no point and says so, the others are unaffected.
///
/// # Example
/// ```
/// use dea_analysis::characterise::{static_characterisation, StaticOptions};
/// use dea_dynamics::Actuator;
/// let points = static_characterisation(&Actuator::paper(), &[0.0, 4e3], &StaticOptions::default())?;
/// let (rest, on) = (points[0].as_ref().unwrap(), points[1].as_ref().unwrap());
/// // No voltage, no charge and (to round-off) no blocked force; under 4 kV the block moves
/// // and pushes.
/// assert!(rest.charge == 0.0 && rest.blocked_force.abs() < 1e-12);
/// assert!(on.displacement > 0.0 && on.blocked_force > 0.0 && on.capacitance > rest.capacitance);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn static_characterisation(
    films: &impl CharacterisedFilms,
    voltages: &[f64],
    options: &StaticOptions,
) -> Result<Vec<Result<StaticPoint, AnalysisError>>, AnalysisError> {
    options.validate()?;
    for &v in voltages {
        check::finite("voltages", v)?;
    }
    let f = films.first_static_failure()?;
    let d0 = films.rest_position()?;
    Ok(voltages
        .iter()
        .map(|&phi| {
            f.admit(phi)?;
            static_point(films, d0, phi, options)
        })
        .collect())
}

fn static_point(
    films: &impl CharacterisedFilms,
    d0: f64,
    phi: f64,
    options: &StaticOptions,
) -> Result<StaticPoint, AnalysisError> {
    let position = films.equilibrium_at(phi)?;
    let c = films.capacitance_at(position, phi)?;
    let force_at =
        |d: f64| -> Result<f64, AnalysisError> { Ok(-films.restoring_force_at(d, phi)?) };
    let n = options.line_points;
    let force_stroke = (0..n)
        .map(|i| {
            #[allow(clippy::cast_precision_loss)]
            let d = d0 + (position - d0) * i as f64 / (n - 1) as f64;
            Ok([d - d0, force_at(d)?])
        })
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    Ok(StaticPoint {
        voltage: phi,
        position,
        displacement: position - d0,
        capacitance: c.capacitance,
        charge: c.capacitance * phi,
        blocked_force: force_at(d0)?,
        capacitance_slope: c.slope,
        position_resolution: options.capacitance_noise / c.slope.abs(),
        force_stroke,
    })
}

/// The electrical figures of one period of the drive (1/f) on the settled orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    /// The drive frequency f, in Hz.
    pub frequency: f64,
    /// ∮ Φ i dt over 1/f, what the source delivers, in J.
    pub electrical_energy: f64,
    /// `electrical_energy` × f, in W.
    pub average_power: f64,
    /// The largest |i| over the period, in A.
    pub peak_current: f64,
    /// The root-mean-square current over the period, in A.
    pub rms_current: f64,
    /// The power factor: the average power over the product of the rms voltage and the rms
    /// current (`None` without a current).
    pub power_factor: Option<f64>,
    /// ∮ ζ Ḋ² dt over 1/f, what the damping dissipates, in J: without a circuit, the same
    /// as `electrical_energy` (their difference is the orbit's and the quadrature's error).
    pub damping_loss: f64,
    /// The total harmonic distortion of D, √(Σ_{k≥2} |X_k|²) / |X_1|, over the harmonics of
    /// `distortion_fundamental` (`None` where the motion has no fundamental).
    pub thd: Option<f64>,
    /// The fundamental of the motion the distortion is taken over, in Hz: f with a bias, 2f
    /// without (the force goes with Φ²).
    pub distortion_fundamental: f64,
    /// The orbit, by harmonic balance.
    pub orbit: HarmonicOrbit,
}

/// Samples of the drive's period for the cycle's integrals (the trapezoid rule, spectrally
/// accurate on a smooth periodic integrand).
const CYCLE_SAMPLES: usize = 1024;

/// The electrical figures of `model`'s steady state under `forcing`, its orbit by harmonic
/// balance with `options`.
///
/// # Example
/// ```
/// use dea_analysis::characterise::cycle;
/// use dea_analysis::forcing::{Sine, SineForcing};
/// use dea_analysis::harmonic::HarmonicOptions;
/// use dea_dynamics::Model;
/// let forcing = SineForcing::new(Sine { bias: 0.0, amplitude: 2e3, frequency: 24.1 })?;
/// let c = cycle(&Model::paper(), &forcing, &HarmonicOptions::default())?;
/// // What the source delivers, the damping dissipates.
/// assert!((c.electrical_energy / c.damping_loss - 1.0).abs() < 1e-6);
/// assert_eq!(c.distortion_fundamental, 2.0 * 24.1);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn cycle<F: SteadyFilms + CharacterisedFilms>(
    model: &Model<F>,
    forcing: &SineForcing,
    options: &HarmonicOptions,
) -> Result<Cycle, AnalysisError> {
    let orbit = harmonic_balance(model, forcing, None, options)?;
    let f = forcing.frequency();
    let (bias, amplitude) = (forcing.bias(), forcing.amplitude());
    let zeta = model.damping().at_frequency(f);
    let a = model.films();
    let n = CYCLE_SAMPLES;
    #[allow(clippy::cast_precision_loss)]
    let dt = 1.0 / (f * n as f64);
    let (mut energy, mut loss, mut i2, mut v2, mut peak) = (0.0, 0.0, 0.0, 0.0, 0.0_f64);
    for k in 0..n {
        #[allow(clippy::cast_precision_loss)]
        let t = k as f64 * dt;
        let (s, c) = (TAU * f * t).sin_cos();
        let (phi, dphi) = (bias + amplitude * s, TAU * f * amplitude * c);
        let [d, v] = orbit.state_at(t);
        let cap = a.capacitance_at(d, phi)?;
        // Q = C(D, Φ) Φ: dQ/dt = (C + 2Φ² ∂C/∂Φ²) dΦ/dt + Φ ∂C/∂D Ḋ.
        let current =
            (cap.capacitance + 2.0 * phi * phi * cap.voltage_slope) * dphi + phi * cap.slope * v;
        energy += phi * current * dt;
        loss += zeta * v * v * dt;
        i2 += current * current * dt;
        v2 += phi * phi * dt;
        peak = peak.max(current.abs());
    }
    let rms_current = (i2 * f).sqrt();
    let rms_voltage = (v2 * f).sqrt();
    let average_power = energy * f;
    let harmonics: Vec<f64> = orbit.coefficients[1..]
        .chunks(2)
        .map(|ab| ab[0].hypot(ab[1]))
        .collect();
    let first = harmonics.first().copied().unwrap_or(0.0);
    let rest: f64 = harmonics.iter().skip(1).map(|x| x * x).sum();
    Ok(Cycle {
        frequency: f,
        electrical_energy: energy,
        average_power,
        peak_current: peak,
        rms_current,
        power_factor: (rms_current > 0.0 && rms_voltage > 0.0)
            .then(|| average_power / (rms_voltage * rms_current)),
        damping_loss: loss,
        thd: (first > 0.0).then(|| rest.sqrt() / first),
        distortion_fundamental: 1.0 / orbit.period,
        orbit,
    })
}
