//! Harmonic balance through a circuit: the film's charge Q is the one internal state of the
//! balance of [`crate::harmonic::problem`], beside the block's D,
//!
//! ```text
//! force:  M D̈ + ζ Ḋ + R(D, v),               v = Q / C(D)
//! flow:   τ0 (q̇ − r(τ, D, q)),                 r = ((Φs(τ) − v)/Rs − v/Rl) / (C0 V)
//! ```
//!
//! with q = Q/(C0 V) the charge in units of C0 = C(D0) at a kilovolt V, and τ0 the circuit's
//! time constant at D0. The charge rather than the voltage is the unknown because its rate
//! depends on D and Q alone (the voltage's depends on Ḋ as well, through v C′(D) Ḋ), which is
//! the structure the one balance solves; the film's voltage then follows pointwise, and its
//! Fourier series is taken from the solution on the error-estimate grid. The Jacobian is
//! exact, the cone's capacitance independent of v:
//!
//! ```text
//! ∂R/∂D|Q = k + v² C′² / C,   ∂R/∂q = −v C′ C0 V / C,
//! ∂r/∂D = (1/Rs + 1/Rl) v C′ / (C C0 V),   ∂r/∂q = −(1/Rs + 1/Rl) / C
//! ```
//!
//! The cycle's energies are the trapezoidal sums over the same grid, spectrally accurate on a
//! periodic series; the multipliers come from one variational integration over the period
//! from the orbit's start ([`dea_dynamics::circuit_flow_map`]).

use std::f64::consts::TAU;
use std::ops::Range;

use dea_dynamics::{
    Actuator, Circuit, Drive, DynamicsError, EnergyBalance, Films, Model, SolverOptions,
    circuit_flow_map,
};

use super::orbit::{CircuitModel, CircuitOrbit};
use super::{CircuitSeries, PeriodSamples, cycle_of};
use crate::AnalysisError;
use crate::forcing::SineForcing;
use crate::harmonic::{
    Block, HarmonicModel, HarmonicOptions, HarmonicProblem, HarmonicWorkspace, Rates,
    check_workspace, converge_model, film_block, finish,
};
use crate::margins::film_voltage_margins;
use crate::viscous::monodromy_moduli;

/// The volts of the charge's unit: a kilovolt on C(D0).
const VOLTAGE_UNIT: f64 = 1e3;

/// A model through its circuit under one sine forcing: its [`HarmonicProblem`], the charge
/// the one internal state (module docs).
pub struct CircuitProblem<'a> {
    films: &'a Actuator,
    circuit: &'a Circuit,
    drive: Drive,
    bias: f64,
    block: Block,
    /// C0 V, the charge's unit, in C.
    charge_unit: f64,
    /// τ0, the flow's scale, in s.
    scales: [f64; 1],
    groups: [Range<usize>; 1],
}

impl<'a> CircuitProblem<'a> {
    fn new(
        driven: &CircuitModel<'a>,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<Self, AnalysisError> {
        let films = driven.model.actuator();
        let c0 = films.capacitance(films.reference_position())?.capacitance;
        Ok(Self {
            films,
            circuit: driven.circuit,
            drive: forcing.to_drive(),
            bias: forcing.bias(),
            block: film_block(driven.model, forcing, period)?,
            charge_unit: c0 * VOLTAGE_UNIT,
            scales: [driven.circuit.time_constant(c0)],
            groups: [0..1; 1],
        })
    }

    /// (v, C) at D (`position`, m) and the scaled charge `q`.
    fn film_voltage(&self, position: f64, q: f64) -> Result<(f64, f64), DynamicsError> {
        let c = self.films.capacitance(position)?.capacitance;
        Ok((q * self.charge_unit / c, c))
    }
}

impl HarmonicProblem for CircuitProblem<'_> {
    fn block(&self) -> Block {
        self.block
    }
    fn flow_scales(&self) -> &[f64] {
        &self.scales
    }
    fn groups(&self) -> &[Range<usize>] {
        &self.groups
    }
    fn evaluate(
        &self,
        tau: f64,
        d: f64,
        z: &[f64],
        rates: &mut Rates<'_>,
    ) -> Result<[f64; 2], DynamicsError> {
        let cap = self.films.capacitance(d)?;
        let (c, slope) = (cap.capacitance, cap.slope);
        let v = z[0] * self.charge_unit / c;
        let (force, k) = self.films.force_and_stiffness(d, v)?;
        let rs = self.circuit.series_resistance;
        let g = 1.0 / rs + self.circuit.leakage_conductance();
        let unit = self.charge_unit;
        rates.rate[0] =
            ((self.drive.voltage(tau) - v) / rs - v * self.circuit.leakage_conductance()) / unit;
        rates.rate_d_position[0] = g * v * slope / (c * unit);
        rates.rate_d_internal[0] = -g / c;
        // ∂R/∂v = −v C′ (R's Φ² term is −½ Φ² C′), and ∂v/∂D|Q = −v C′/C, ∂v/∂q = C0 V/C.
        rates.force_d_internal[0] = -v * slope * unit / c;
        Ok([force, k + v * v * slope * slope / c])
    }
    fn stiffness_near(&self, mean: f64) -> f64 {
        let (lo, hi) = self.films.evaluable_travel();
        self.films
            .force_and_stiffness(mean.clamp(lo, hi), self.bias)
            .map_or(self.block.stiffness, |(_, k)| k)
            .abs()
            .max(f64::MIN_POSITIVE)
    }
}

impl HarmonicModel for CircuitModel<'_> {
    type Problem<'b>
        = CircuitProblem<'b>
    where
        Self: 'b;

    fn problem(
        &self,
        forcing: &SineForcing,
        period: f64,
    ) -> Result<CircuitProblem<'_>, AnalysisError> {
        CircuitProblem::new(self, forcing, period)
    }

    /// The films' static failure above the drive's peak, and no current limit: the balance's
    /// flow is smooth.
    fn check_forcing(&self, forcing: &SineForcing) -> Result<(), AnalysisError> {
        self.circuit.without_limit(
            "absent for harmonic balance: the flow is not smooth across the limit's switches",
        )?;
        forcing.check_below_failure(self.model.actuator())
    }

    /// D at the equilibrium under the drive's rms voltage, and the charge of the film voltage
    /// the circuit's transfer function gives with the capacitance held there.
    fn first_guess(
        &self,
        forcing: &SineForcing,
        harmonics: usize,
    ) -> Result<Vec<f64>, AnalysisError> {
        let films = self.model.actuator();
        let dim = 2 * harmonics + 1;
        let mut c = vec![0.0; 2 * dim];
        c[0] = forcing.rms_position(films)?;
        let cap = films.capacitance(c[0])?.capacitance;
        let (gain, phase) = self.circuit.transfer(cap, forcing.frequency());
        let (held, _) = self.circuit.transfer(cap, 0.0);
        let unit = films.capacitance(films.reference_position())?.capacitance * VOLTAGE_UNIT;
        let per_volt = cap / unit;
        c[dim] = forcing.bias() * held * per_volt;
        // A gain·sin(ωt + φ) = A gain (sin φ cos ωt + cos φ sin ωt).
        c[dim + 1] = forcing.amplitude() * gain * phase.sin() * per_volt;
        c[dim + 2] = forcing.amplitude() * gain * phase.cos() * per_volt;
        Ok(c)
    }

    /// 1/f: the film's voltage changes sign with the drive's.
    fn period(&self, forcing: &SineForcing) -> f64 {
        1.0 / forcing.frequency()
    }
}

/// The periodic orbit of `model` through `circuit` under `forcing` by harmonic balance in `ws`
/// (built for `options.harmonics`, of 1/f), from `guess` (a neighbouring orbit's series) or
/// from D's equilibrium at the drive's rms voltage with the circuit's linear charge; its
/// multipliers from one integration by `stability`.
///
/// # Errors
/// A circuit with a current limit ([`DynamicsError::Circuit`] naming `current_limit`);
/// invalid options or a workspace of other harmonics; a guess of other harmonics;
/// [`AnalysisError::OrbitLeavesTravel`] where the orbit leaves the travel between samples;
/// as [`crate::harmonic::harmonic_balance`] otherwise.
pub fn circuit_harmonic_balance(
    ws: &mut HarmonicWorkspace,
    model: &Model,
    circuit: &Circuit,
    forcing: &SineForcing,
    guess: Option<&CircuitSeries>,
    (options, stability): (&HarmonicOptions, &SolverOptions),
) -> Result<CircuitOrbit, AnalysisError> {
    options.validate()?;
    check_workspace(ws, options.harmonics)?;
    let driven = CircuitModel { model, circuit };
    let problem = driven.problem(forcing, driven.period(forcing))?;
    let guess = guess.map(|g| {
        let per_unit = 1.0 / problem.charge_unit;
        let mut c = g.position.clone();
        c.extend(g.charge.iter().map(|q| q * per_unit));
        c
    });
    let converged = converge_model(
        ws,
        &driven,
        forcing,
        guess.as_deref(),
        (options.tolerance, options.max_iterations),
    )?;
    let s = finish(ws, &problem, converged);
    let frequency = forcing.frequency();
    if let Some((_, e)) = s.unevaluated {
        return Err(AnalysisError::OrbitLeavesTravel {
            frequency,
            cause: Box::new(e.into()),
        });
    }
    let dim = 2 * ws.harmonics() + 1;
    let (position, charge) = s.coefficients.split_at(dim);
    let (sampled, energy) = sample_period(ws, &problem, position, charge)?;
    let (v0, _) = problem.film_voltage(s.start[0], s.start[2])?;
    let start = [s.start[0], s.start[1], v0];
    let period = problem.block.period;
    let map = circuit_flow_map(
        model,
        circuit,
        &problem.drive,
        0.0,
        start,
        period,
        stability,
    )?;
    let multipliers =
        monodromy_moduli(&map.jacobian.iter().map(|r| r.to_vec()).collect::<Vec<_>>())?;
    let magnitudes: Vec<f64> = std::iter::once(position[0].abs())
        .chain(position[1..].chunks(2).map(|ab| ab[0].hypot(ab[1])))
        .collect();
    let samples = PeriodSamples {
        source_voltage: &sampled[0],
        current: &sampled[1],
        film_voltage: &sampled[2],
    };
    #[allow(clippy::cast_precision_loss)]
    let times: Vec<f64> = (0..ws.fine.n)
        .map(|j| period * j as f64 / ws.fine.n as f64)
        .collect();
    let margins = film_voltage_margins(model.actuator(), &times, &sampled[3], &sampled[2])?;
    let film_voltage = coefficients_on(&ws.fine, &sampled[2]);
    Ok(CircuitOrbit {
        frequency,
        period,
        start,
        amplitude: s.amplitude,
        mean: s.mean,
        stable: multipliers.first().is_some_and(|m| *m < 1.0),
        multipliers,
        iterations: s.iterations,
        residual: s.error_estimate / problem.block.length_scale,
        cycle: cycle_of(&samples, &energy, &magnitudes, forcing),
        margins,
        stats: map.stats,
        series: Some(CircuitSeries {
            position: position.to_vec(),
            charge: charge.iter().map(|q| q * problem.charge_unit).collect(),
            film_voltage,
            max: s.max,
            min: s.min,
            residual_force: s.residual_force,
            error_estimate: s.error_estimate,
            force_evaluations: s.force_evaluations,
        }),
    })
}

/// Φs, the source's current, v and D at the samples of the error-estimate grid, and the energies
/// over the period by the trapezoidal sums there (the stored energies' changes zero on a
/// periodic series).
fn sample_period(
    ws: &HarmonicWorkspace,
    p: &CircuitProblem<'_>,
    position: &[f64],
    charge: &[f64],
) -> Result<([Vec<f64>; 4], EnergyBalance), DynamicsError> {
    let grid = &ws.fine;
    let period = p.block.period;
    let omega = TAU / period;
    #[allow(clippy::cast_precision_loss)]
    let dt = period / grid.n as f64;
    let rs = p.circuit.series_resistance;
    let g = p.circuit.leakage_conductance();
    let mut out: [Vec<f64>; 4] = std::array::from_fn(|_| Vec::with_capacity(grid.n));
    let (mut delivered, mut damping, mut series, mut leakage) = (0.0, 0.0, 0.0, 0.0);
    for j in 0..grid.n {
        let [d, speed, _] = grid.state(position, omega, j);
        let [q, _, _] = grid.state(charge, omega, j);
        let (v, _) = p.film_voltage(d, q)?;
        #[allow(clippy::cast_precision_loss)]
        let source = p.drive.voltage(dt * j as f64);
        let i = (source - v) / rs;
        delivered += source * i * dt;
        damping += p.block.damping * speed * speed * dt;
        series += i * i * rs * dt;
        leakage += v * v * g * dt;
        out[0].push(source);
        out[1].push(i);
        out[2].push(v);
        out[3].push(d);
    }
    let energy = EnergyBalance {
        delivered,
        electrostatic: 0.0,
        mechanical: 0.0,
        damping_loss: damping,
        series_loss: series,
        leakage_loss: leakage,
        residual: delivered - damping - series - leakage,
    };
    Ok((out, energy))
}

/// The first 2H + 1 Fourier coefficients of the signal `x` on the samples of `grid`.
fn coefficients_on(grid: &crate::harmonic::Basis, x: &[f64]) -> Vec<f64> {
    #[allow(clippy::cast_precision_loss)]
    let nf = grid.n as f64;
    let mut c = vec![0.0; 2 * grid.h + 1];
    for (j, xj) in x.iter().enumerate() {
        c[0] += xj / nf;
        for k in 1..=grid.h {
            let at = j * grid.h + k - 1;
            c[2 * k - 1] += 2.0 * xj * grid.cos[at] / nf;
            c[2 * k] += 2.0 * xj * grid.sin[at] / nf;
        }
    }
    c
}
