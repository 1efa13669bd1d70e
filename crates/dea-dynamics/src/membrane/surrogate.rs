//! A surrogate of the membrane actuator's restoring force, for the analyses that evaluate it
//! many times: R(D, Φ) = F_a(D, Φ²) − F_p(L0 − D) with the active film's pull a Chebyshev
//! series on a rectangle of (D, Φ²) and the passive film's a series in D
//! ([`dea_numerics::chebyshev`]), each interpolated at Lobatto points from direct solves.
//!
//! **Built to a tolerance.** The orders start at 8 in D and 2 in Φ². Each series is checked
//! against direct solves at points it was not built from (up to 7 × 5 of the Lobatto points of
//! twice the orders that are not the build's); the largest difference, relative to the largest
//! pull on the domain, is [`MembraneSurrogate::error`]. While it exceeds the tolerance, the
//! order doubles in each direction whose last two coefficients exceed a tenth of it (in both
//! where neither does), up to 256 in D and 64 in Φ². The passive film's series doubles its
//! order until its last two coefficients are below a tenth of the tolerance.
//!
//! **The domain** is the caller's: the positions the block may take and the largest voltage.
//! Every film on it must be taut: a node where the active film is slack is refused with the
//! film's own error, naming its D and Φ.

use dea_numerics::chebyshev::{MAX_Y_INTERVALS, Series1, Series2, lobatto_points};
use dea_numerics::{ParameterError, check};

use super::{MembraneActuator, MembraneError, MembraneFilm, MembraneOptions, Start};

/// The largest order in D.
const MAX_D_INTERVALS: usize = 256;

/// The restoring force of a membrane actuator as a Chebyshev surrogate.
#[derive(Debug, Clone, PartialEq)]
pub struct MembraneSurrogate {
    active: Series2,
    passive: Series1,
    positions: (f64, f64),
    max_voltage: f64,
    orders: (usize, usize, usize),
    error: f64,
    solves: usize,
}

/// The surrogate's build: the domain and the accuracy asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurrogateDomain {
    /// The positions D of the block, (lo, hi) inside (0, L0), in m.
    pub positions: (f64, f64),
    /// The largest |Φ|, in V.
    pub max_voltage: f64,
    /// The error asked for, relative to the largest pull on the domain (1e-12 to 1e-2).
    pub tolerance: f64,
}

impl MembraneSurrogate {
    /// The surrogate of `actuator` on `domain`, each node solved to `options`.
    ///
    /// # Errors
    /// [`MembraneError::Invalid`] naming `positions`, `max_voltage` or `tolerance`; a node's
    /// solve as [`MembraneFilm::solve`] (a slack film inside the domain);
    /// [`MembraneError::SurrogateNotConverged`] where the orders reach their limits before the
    /// tolerance.
    pub fn build(
        actuator: &MembraneActuator,
        domain: &SurrogateDomain,
        options: &MembraneOptions,
    ) -> Result<Self, MembraneError> {
        let l0 = actuator.support_length();
        let (lo, hi) = domain.positions;
        check::finite("positions", lo)?;
        check::finite("positions", hi)?;
        if !(lo > 0.0 && lo < hi && hi < l0) {
            return Err(ParameterError::new("positions", hi, "0 < lo < hi < L0").into());
        }
        check::at_least(
            "max_voltage",
            domain.max_voltage,
            0.0,
            "finite and at least 0",
        )?;
        check::finite("max_voltage", domain.max_voltage)?;
        if !(1e-12..=1e-2).contains(&domain.tolerance) {
            return Err(
                ParameterError::new("tolerance", domain.tolerance, "from 1e-12 to 1e-2").into(),
            );
        }
        let mut solves = 0;
        let u_max = domain.max_voltage * domain.max_voltage;
        // A zero voltage range still needs an interval: Φ² on [0, 1 V²].
        let u_range = (0.0, u_max.max(1.0));
        let passive = passive_series(actuator, (lo, hi), domain.tolerance, options, &mut solves)?;
        let (mut nd, mut nu) = (8, 2);
        loop {
            let values = grid(actuator.active(), ((lo, hi), u_range), (nd, nu), options)?;
            solves += values.len();
            let scale = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let active = Series2::interpolate((lo, hi), u_range, nd, nu, &values)?;
            let (error, checked) = check_error(
                actuator.active(),
                &active,
                ((lo, hi), u_range),
                (nd, nu),
                options,
            )?;
            solves += checked;
            let error = error / scale;
            if error > domain.tolerance {
                // Refine where the coefficients have not yet fallen (both, where neither
                // says).
                let (td, tu) = active.tails();
                let wanted = 0.1 * domain.tolerance * scale;
                let (mut more_d, mut more_u) = (td > wanted, tu > wanted);
                if !more_d && !more_u {
                    (more_d, more_u) = (true, true);
                }
                if (more_d && nd >= MAX_D_INTERVALS) || (more_u && nu >= MAX_Y_INTERVALS) {
                    return Err(not_converged(nd, nu, error));
                }
                nd = if more_d { 2 * nd } else { nd };
                nu = if more_u { 2 * nu } else { nu };
                continue;
            }
            return Ok(Self {
                orders: (nd, nu, passive.coefficients().len() - 1),
                active,
                passive,
                positions: (lo, hi),
                max_voltage: domain.max_voltage,
                error,
                solves,
            });
        }
    }

    /// R = F_a(D, Φ²) − F_p(L0 − D) and ∂R/∂D at D (`position`, m) under Φ (`voltage`, V).
    ///
    /// # Errors
    /// [`MembraneError::Invalid`] naming `position` or `voltage` outside the domain.
    pub fn restoring_force(
        &self,
        position: f64,
        voltage: f64,
    ) -> Result<(f64, f64), MembraneError> {
        let (lo, hi) = self.positions;
        if !(position >= lo && position <= hi) {
            return Err(ParameterError::new(
                "position",
                position,
                "inside the surrogate's positions",
            )
            .into());
        }
        if voltage.is_nan() || voltage.abs() > self.max_voltage {
            return Err(ParameterError::new(
                "voltage",
                voltage,
                "within the surrogate's max_voltage",
            )
            .into());
        }
        Ok(self.force_unchecked(position, voltage))
    }

    /// [`MembraneSurrogate::restoring_force`] without the domain's check: for a caller that
    /// has kept inside it.
    #[inline]
    #[must_use]
    pub fn force_unchecked(&self, position: f64, voltage: f64) -> (f64, f64) {
        let (fa, ka) = self.active.value_and_slope_x(position, voltage * voltage);
        let (fp, kp) = self.passive.value_and_slope(position);
        (fa - fp, ka - kp)
    }

    /// The largest difference from the direct solution at the check points, relative to the
    /// largest pull on the domain.
    #[must_use]
    pub fn error(&self) -> f64 {
        self.error
    }

    /// The orders: the active film's in D and in Φ², the passive film's in D.
    #[must_use]
    pub fn orders(&self) -> (usize, usize, usize) {
        self.orders
    }

    /// The direct solves the build took.
    #[must_use]
    pub fn solves(&self) -> usize {
        self.solves
    }

    /// The domain's positions, in m.
    #[must_use]
    pub fn positions(&self) -> (f64, f64) {
        self.positions
    }

    /// The domain's largest |Φ|, in V.
    #[must_use]
    pub fn max_voltage(&self) -> f64 {
        self.max_voltage
    }
}

fn not_converged(nd: usize, nu: usize, error: f64) -> MembraneError {
    MembraneError::SurrogateNotConverged {
        orders_d: nd,
        orders_u: nu,
        error,
    }
}

/// The passive film's pull at L0 − D for D on `positions`, as a series in D built to a tenth
/// of `tolerance` by its tail.
fn passive_series(
    actuator: &MembraneActuator,
    positions: (f64, f64),
    tolerance: f64,
    options: &MembraneOptions,
    solves: &mut usize,
) -> Result<Series1, MembraneError> {
    let l0 = actuator.support_length();
    let mut n = 8;
    loop {
        let mut start: Option<Start> = None;
        let mut values = Vec::with_capacity(n + 1);
        for d in lobatto_points(positions.0, positions.1, n) {
            let e = actuator.passive().solve(l0 - d, 0.0, options, start)?;
            start = Some(e.start);
            values.push(e.force);
        }
        *solves += values.len();
        let scale = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let s = Series1::interpolate(positions, &values)?;
        if s.tail() <= 0.1 * tolerance * scale {
            return Ok(s);
        }
        if n >= MAX_D_INTERVALS {
            return Err(not_converged(n, 1, s.tail() / scale));
        }
        n *= 2;
    }
}

/// The active film's pull at the grid of `ds` × `us` (D and Φ²), row by row in Φ², each row
/// swept up in D from the last solve, its first started from the row before's first.
fn pulls(
    film: &MembraneFilm,
    ds: &[f64],
    us: &[f64],
    options: &MembraneOptions,
) -> Result<Vec<f64>, MembraneError> {
    let mut values = Vec::with_capacity(ds.len() * us.len());
    let mut row_start: Option<Start> = None;
    for &u in us {
        let mut start = row_start;
        for (i, &d) in ds.iter().enumerate() {
            let e = film.solve(d, u.sqrt(), options, start)?;
            start = Some(e.start);
            if i == 0 {
                row_start = Some(e.start);
            }
            values.push(e.force);
        }
    }
    Ok(values)
}

/// The active film's pull at the Lobatto grid of orders `nd` in D and `nu` in Φ².
fn grid(
    film: &MembraneFilm,
    (positions, u_range): ((f64, f64), (f64, f64)),
    (nd, nu): (usize, usize),
    options: &MembraneOptions,
) -> Result<Vec<f64>, MembraneError> {
    let ds = lobatto_points(positions.0, positions.1, nd);
    let us = lobatto_points(u_range.0, u_range.1, nu);
    pulls(film, &ds, &us, options)
}

/// The largest |surrogate − direct| of the active film's pull at up to 7 × 5 points it was
/// not built from: in each direction, Lobatto points of twice the order that are not the
/// build's (θ = π (m + ½)/n), spread over the interval; and the solves taken.
fn check_error(
    film: &MembraneFilm,
    series: &Series2,
    (positions, u_range): ((f64, f64), (f64, f64)),
    (nd, nu): (usize, usize),
    options: &MembraneOptions,
) -> Result<(f64, usize), MembraneError> {
    let between = |(lo, hi): (f64, f64), n: usize, count: usize| -> Vec<f64> {
        let mut ms: Vec<usize> = (0..count)
            .map(|i| (i * n) / count + n / (2 * count))
            .collect();
        ms.dedup();
        ms.into_iter()
            .filter(|&m| m < n)
            .map(|m| {
                #[allow(clippy::cast_precision_loss)]
                let theta = std::f64::consts::PI * (m as f64 + 0.5) / n as f64;
                0.5 * (lo + hi) - 0.5 * (hi - lo) * theta.cos()
            })
            .collect()
    };
    let ds = between(positions, nd, 7);
    let us = between(u_range, nu, 5);
    let direct = pulls(film, &ds, &us, options)?;
    let worst = us
        .iter()
        .flat_map(|&u| ds.iter().map(move |&d| (d, u)))
        .zip(&direct)
        .map(|((d, u), f)| (series.value_and_slope_x(d, u).0 - f).abs())
        .fold(0.0_f64, f64::max);
    Ok((worst, direct.len()))
}
