//! The ladder of harmonics, climbed once for every film model ([`HarmonicModel`]): the
//! harmonic-balance half of a steady state to a tolerance ([`super::tolerance`]).
//!
//! Each point starts at the rung its neighbour started from, from the neighbour's coefficients
//! resized (every state's block cut or padded); each rung's Newton tolerance is set from the
//! target and the amplitude, re-converged once the amplitude is known when it asks for a
//! tighter one; two rungs whose D agree to the target (their coefficient difference, never
//! below round-off or Newton's floor) give the finer one as the answer. Every rung runs on
//! twice the default samples, so that two rungs alias differently.

use crate::error::AnalysisError;
use crate::forcing::SineForcing;
use crate::harmonic::{
    Converged, HarmonicModel, HarmonicWorkspace, Harmonics, converge_model, default_samples,
    sampled_amplitude,
};

/// The numbers of harmonics tried, in order.
pub(crate) const LADDER: [usize; 11] = [1, 2, 4, 6, 8, 12, 16, 24, 32, 48, 64];

/// Newton's tolerance in harmonic balance and shooting, as a fraction of L0, is kept between
/// these: the lower one is about a hundred round-offs of the force balance.
const NEWTON_TOLERANCE: (f64, f64) = (1e-15, 1e-12);

/// The workspaces of the rungs (each built when first needed) and the rung the last point
/// started from.
#[derive(Debug)]
pub(crate) struct Ladder {
    tolerance: f64,
    /// Newton iterations allowed at each rung.
    max_iterations: usize,
    /// L0, in m: Newton's tolerance is a fraction of it.
    support_length: f64,
    workspaces: Vec<Option<HarmonicWorkspace>>,
    level: usize,
}

/// A neighbour's harmonic-balance answer: every state's coefficients, its H and amplitude.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Neighbour<'a> {
    pub(crate) coefficients: &'a [f64],
    pub(crate) harmonics: usize,
    pub(crate) amplitude: f64,
}

/// The rung that met the tolerance.
#[derive(Debug, Clone)]
pub(crate) struct Climbed {
    /// The finer rung's solution (its force evaluations those of every rung solved).
    pub(crate) converged: Converged,
    /// Its number of harmonics.
    pub(crate) harmonics: usize,
    /// The estimated relative error of its amplitude and mean.
    pub(crate) estimate: f64,
}

impl Ladder {
    /// A ladder for a relative `tolerance` (checked by the caller) on films of support length
    /// `support_length`, with `max_iterations` Newton steps at each rung.
    pub(crate) fn new(tolerance: f64, support_length: f64, max_iterations: usize) -> Self {
        Self {
            tolerance,
            max_iterations,
            support_length,
            workspaces: LADDER.iter().map(|_| None).collect(),
            level: 0,
        }
    }

    /// The workspace of the rung of `harmonics` harmonics (twice the default samples).
    pub(crate) fn workspace(
        &mut self,
        harmonics: usize,
    ) -> Result<&mut HarmonicWorkspace, AnalysisError> {
        let level = LADDER
            .iter()
            .position(|&h| h == harmonics)
            .unwrap_or(LADDER.len() - 1);
        let h = LADDER[level];
        Ok(match &mut self.workspaces[level] {
            Some(ws) => ws,
            slot => slot.insert(HarmonicWorkspace::with_samples(
                Harmonics::trusted(h),
                2 * default_samples(h),
            )?),
        })
    }

    /// The rung that meets the tolerance under `forcing`, from the neighbour's answer when
    /// there is one; `None` where harmonic balance cannot (Newton does not converge, a floor
    /// is above the target, or the ladder ends), for shooting to try.
    pub(crate) fn climb<M: HarmonicModel>(
        &mut self,
        model: &M,
        forcing: &SineForcing,
        near: Option<Neighbour<'_>>,
    ) -> Result<Option<Climbed>, AnalysisError> {
        let mut level = self.level;
        let guess = near.map(|n| blocks_resized(n.coefficients, n.harmonics, LADDER[level]));
        let hint = near.map(|n| n.amplitude);
        let Ok((mut coarse, mut amplitude, _)) =
            self.rung(model, forcing, level, guess.as_deref(), hint)
        else {
            return Ok(None);
        };
        let mut evaluations = coarse.force_evaluations;
        while level + 1 < LADDER.len() {
            let (h, fine_h) = (LADDER[level], LADDER[level + 1]);
            let guess = blocks_resized(&coarse.coefficients, h, fine_h);
            let Ok((mut fine, fine_amplitude, newton)) =
                self.rung(model, forcing, level + 1, Some(&guess), Some(amplitude))
            else {
                break;
            };
            evaluations += fine.force_evaluations;
            let floor = round_off(fine.coefficients[0], fine_amplitude)
                .max(newton * self.support_length / fine_amplitude.max(f64::MIN_POSITIVE));
            if floor > self.tolerance {
                // More harmonics cannot help: Newton's floor or round-off is the error.
                break;
            }
            let estimate = coefficient_difference(
                &coarse.coefficients[..2 * h + 1],
                &fine.coefficients[..2 * fine_h + 1],
                fine_amplitude,
            )
            .max(floor);
            if estimate <= self.tolerance {
                self.level = if estimate < 1e-3 * self.tolerance {
                    level.saturating_sub(1)
                } else {
                    level
                };
                fine.force_evaluations = evaluations;
                return Ok(Some(Climbed {
                    converged: fine,
                    harmonics: fine_h,
                    estimate,
                }));
            }
            level += 1;
            (coarse, amplitude) = (fine, fine_amplitude);
        }
        Ok(None)
    }

    /// Newton's method at rung `level`, its tolerance set from the amplitude (the hint's, or,
    /// without one, polished once the amplitude is known): the solution, its sampled
    /// amplitude and the Newton tolerance used (a fraction of L0).
    fn rung<M: HarmonicModel>(
        &mut self,
        model: &M,
        forcing: &SineForcing,
        level: usize,
        guess: Option<&[f64]>,
        hint: Option<f64>,
    ) -> Result<(Converged, f64, f64), AnalysisError> {
        let (l0, tol, max_iterations) = (self.support_length, self.tolerance, self.max_iterations);
        let h = LADDER[level];
        let ws = self.workspace(h)?;
        let newton = |amplitude: Option<f64>| newton_tolerance(tol, amplitude, l0);
        let first = newton(hint);
        let o = converge_model(ws, model, forcing, guess, (first, max_iterations))?;
        let amplitude = sampled_amplitude(ws, &o.coefficients[..2 * h + 1]);
        let needed = newton(Some(amplitude));
        if needed < first {
            let mut polished = converge_model(
                ws,
                model,
                forcing,
                Some(&o.coefficients),
                (needed, max_iterations),
            )?;
            polished.force_evaluations += o.force_evaluations;
            let amplitude = sampled_amplitude(ws, &polished.coefficients[..2 * h + 1]);
            return Ok((polished, amplitude, needed));
        }
        Ok((o, amplitude, first))
    }
}

/// Every state's block of coefficients (2 `from` + 1 each) cut or padded to `to` harmonics.
pub(crate) fn blocks_resized(c: &[f64], from: usize, to: usize) -> Vec<f64> {
    c.chunks(2 * from + 1)
        .flat_map(|b| resized(b, to))
        .collect()
}

/// Newton's tolerance (a fraction of L0) for a relative target on an orbit of `amplitude`.
pub(crate) fn newton_tolerance(tolerance: f64, amplitude: Option<f64>, l0: f64) -> f64 {
    amplitude.map_or(NEWTON_TOLERANCE.1, |a| {
        (1e-3 * tolerance * a / l0).clamp(NEWTON_TOLERANCE.0, NEWTON_TOLERANCE.1)
    })
}

/// The relative error in an amplitude that the round-off of D itself makes: a few units in the
/// last place of the mean position, over the amplitude. An estimate is never below it.
pub(crate) fn round_off(mean: f64, amplitude: f64) -> f64 {
    4.0 * f64::EPSILON * mean.abs() / amplitude.max(f64::MIN_POSITIVE)
}

/// The larger of the bound Σₖ |Δcₖ| on the change of D − a0 over the cycle (which bounds the
/// change of the amplitude) relative to `amplitude`, and the relative change of the mean a0,
/// between two series (the shorter padded with zeros).
pub(crate) fn coefficient_difference(a: &[f64], b: &[f64], amplitude: f64) -> f64 {
    let at = |c: &[f64], i: usize| c.get(i).copied().unwrap_or(0.0);
    let harmonics = (a.len().max(b.len()) - 1) / 2;
    let change: f64 = (1..=harmonics)
        .map(|k| {
            let (da, db) = (
                at(a, 2 * k - 1) - at(b, 2 * k - 1),
                at(a, 2 * k) - at(b, 2 * k),
            );
            da.hypot(db)
        })
        .sum();
    let mean = (a[0] - b[0]).abs() / b[0].abs().max(f64::MIN_POSITIVE);
    (change / amplitude.max(f64::MIN_POSITIVE)).max(mean)
}

/// Fourier coefficients [a0, a1, b1, …] cut or padded with zeros to `h` harmonics.
pub(crate) fn resized(c: &[f64], h: usize) -> Vec<f64> {
    let mut out = vec![0.0; 2 * h + 1];
    let n = out.len().min(c.len());
    out[..n].copy_from_slice(&c[..n]);
    out
}
