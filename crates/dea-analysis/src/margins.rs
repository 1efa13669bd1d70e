//! Failure along a periodic orbit: over one cycle, the smallest margin to each limit the film
//! and the frames set (the active film's loss-of-tension and breakdown voltages at the current
//! stretch, Eqs. 9–10 with |Φ(t)| and D(t); the two frames, 0 < D < L0), and where in the
//! cycle each is smallest. A negative margin means the orbit crosses that limit.

use dea_dynamics::{Drive, Films};
use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;

/// The smallest margin to one limit over a cycle, and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Margin {
    /// The margin: V for the voltage limits (critical voltage − |Φ|), m for the frames (D, or
    /// L0 − D). Negative where the orbit crosses the limit.
    pub value: f64,
    /// The time in the cycle, from its start, in s.
    pub time: f64,
    /// D there, in m.
    pub position: f64,
    /// Φ there, in V.
    pub voltage: f64,
}

/// The margins of an orbit to every limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitMargins {
    /// To the active film's loss of tension (Eq. 9), in V.
    pub loss_of_tension: Margin,
    /// To the active film's electrical breakdown (Eq. 10), in V.
    pub breakdown: Margin,
    /// To the lower frame (D = 0), in m.
    pub lower_frame: Margin,
    /// To the upper frame (D = L0), in m.
    pub upper_frame: Margin,
}

impl OrbitMargins {
    /// The first film limit the orbit crosses (the one with the most negative margin, relative
    /// to its critical voltage), if any: `(is_breakdown, margin)`.
    #[must_use]
    pub fn crossed_film_limit(&self) -> Option<(bool, Margin)> {
        let lt = self.loss_of_tension;
        let eb = self.breakdown;
        match (lt.value < 0.0, eb.value < 0.0) {
            (false, false) => None,
            (true, false) => Some((false, lt)),
            (false, true) => Some((true, eb)),
            (true, true) => Some(if eb.value < lt.value {
                (true, eb)
            } else {
                (false, lt)
            }),
        }
    }

    /// Whether the orbit crosses loss of tension or breakdown.
    #[must_use]
    pub fn crosses_failure(&self) -> bool {
        self.crossed_film_limit().is_some()
    }
}

/// The margins of a cycle sampled at `time` (s, from the cycle's start) with D at `position`
/// (m), under `drive`. The samples should cover one period (a sampled minimum is exact to the
/// sampling: 1024 samples a period by default in shooting).
///
/// # Example
/// ```
/// use dea_analysis::margins::orbit_margins;
/// use dea_dynamics::{Actuator, Drive};
/// let a = Actuator::paper();
/// let d0 = a.reference_position();
/// // At rest at D0 under 1 kV: the frames are D0 and L0 − D0 away.
/// let m = orbit_margins(&a, &Drive::Constant { voltage: 1e3 }, &[0.0, 1.0], &[d0, d0])?;
/// assert!((m.lower_frame.value - d0).abs() < 1e-15);
/// assert!(m.loss_of_tension.value > 0.0 && m.breakdown.value > 0.0);
/// # Ok::<(), dea_analysis::AnalysisError>(())
/// ```
pub fn orbit_margins(
    films: &impl Films,
    drive: &Drive,
    time: &[f64],
    position: &[f64],
) -> Result<OrbitMargins, AnalysisError> {
    let n = time.len().min(position.len());
    let voltage: Vec<f64> = time[..n].iter().map(|&t| drive.voltage(t)).collect();
    film_voltage_margins(films, &time[..n], &position[..n], &voltage)
}

/// [`orbit_margins`] of a cycle whose film sees `voltage` (V) at each sample rather than a
/// drive's: a film behind a driving circuit.
///
/// # Errors
/// No samples; a film that cannot be evaluated at a sample.
pub fn film_voltage_margins(
    films: &impl Films,
    time: &[f64],
    position: &[f64],
    voltage: &[f64],
) -> Result<OrbitMargins, AnalysisError> {
    let n = time.len().min(position.len()).min(voltage.len());
    if n == 0 {
        return Err(dea_numerics::ParameterError::count(
            "samples",
            0,
            "at least one sample of the cycle",
        )
        .into());
    }
    let l0 = films.support_length();
    let far = Margin {
        value: f64::MAX,
        time: 0.0,
        position: 0.0,
        voltage: 0.0,
    };
    let mut m = OrbitMargins {
        loss_of_tension: far,
        breakdown: far,
        lower_frame: far,
        upper_frame: far,
    };
    let keep = |slot: &mut Margin, value: f64, t: f64, d: f64, phi: f64| {
        if value < slot.value {
            *slot = Margin {
                value,
                time: t,
                position: d,
                voltage: phi,
            };
        }
    };
    let film = film_margins(films, &position[..n], &voltage[..n])?;
    for i in 0..n {
        let (t, d, phi) = (time[i], position[i], voltage[i]);
        keep(&mut m.lower_frame, d, t, d, phi);
        keep(&mut m.upper_frame, l0 - d, t, d, phi);
        if let Some([lt, eb]) = film[i] {
            keep(&mut m.loss_of_tension, lt, t, d, phi);
            keep(&mut m.breakdown, eb, t, d, phi);
        }
    }
    Ok(m)
}

/// The film's two margins (critical voltage − |Φ|, V) at the samples where they decide the
/// least: every sample for a film whose [`Films::margin_stride`] is 1 (the cone's); else every
/// stride-th sample and the last, and every sample within a stride of the two least local
/// minima of each margin among those.
fn film_margins(
    films: &impl Films,
    position: &[f64],
    voltage: &[f64],
) -> Result<Vec<Option<[f64; 2]>>, AnalysisError> {
    let n = position.len();
    let stride = films.margin_stride().max(1);
    let mut out: Vec<Option<[f64; 2]>> = vec![None; n];
    let at = |i: usize, out: &mut Vec<Option<[f64; 2]>>| -> Result<(), AnalysisError> {
        if out[i].is_none() {
            let phi = voltage[i];
            let c = films.critical_voltages(position[i], phi)?;
            out[i] = Some([c.loss_of_tension - phi.abs(), c.breakdown - phi.abs()]);
        }
        Ok(())
    };
    let coarse: Vec<usize> = (0..n).filter(|&i| i % stride == 0 || i + 1 == n).collect();
    for &i in &coarse {
        at(i, &mut out)?;
    }
    if stride == 1 {
        return Ok(out);
    }
    for mode in 0..2 {
        let value = |k: usize| out[coarse[k]].map_or(f64::INFINITY, |v| v[mode]);
        // The coarse local minima, least first; the samples are of one period, so the ends
        // are neighbours.
        let m = coarse.len();
        let mut minima: Vec<usize> = (0..m)
            .filter(|&k| {
                let (prev, next) = ((k + m - 1) % m, (k + 1) % m);
                value(k) <= value(prev) && value(k) <= value(next)
            })
            .collect();
        minima.sort_by(|&a, &b| value(a).total_cmp(&value(b)));
        for &k in minima.iter().take(2) {
            let c = coarse[k];
            for i in c.saturating_sub(stride)..(c + stride + 1).min(n) {
                at(i, &mut out)?;
            }
        }
    }
    Ok(out)
}
