//! The scratch memory of harmonic balance: the Fourier basis on the solution grid and on the
//! error-estimate grid, the FFT plan and the buffers, built once per number of harmonics.

use std::f64::consts::TAU;

use dea_numerics::ParameterError;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use super::Harmonics;
use crate::error::AnalysisError;

/// The basis cos(kωτ_j), sin(kωτ_j) for k = 1..H on N equally spaced samples of a period,
/// row-major by j: the same for every period, since ωτ_j = 2πj/N.
pub(crate) struct Basis {
    pub(crate) h: usize,
    pub(crate) n: usize,
    pub(crate) cos: Vec<f64>,
    pub(crate) sin: Vec<f64>,
}

impl Basis {
    pub(crate) fn new(h: usize, n: usize) -> Self {
        let mut cos = Vec::with_capacity(n * h);
        let mut sin = Vec::with_capacity(n * h);
        for j in 0..n {
            for k in 1..=h {
                #[allow(clippy::cast_precision_loss)]
                let x = TAU * (k * j) as f64 / n as f64;
                cos.push(x.cos());
                sin.push(x.sin());
            }
        }
        Self { h, n, cos, sin }
    }

    /// (D, Ḋ, D̈) of the series with coefficients `c` at sample j, for ω = `omega`.
    pub(crate) fn state(&self, c: &[f64], omega: f64, j: usize) -> [f64; 3] {
        let (mut d, mut v, mut a) = (c[0], 0.0, 0.0);
        for k in 1..=self.h {
            #[allow(clippy::cast_precision_loss)]
            let kw = k as f64 * omega;
            let (ck, sk) = (self.cos[j * self.h + k - 1], self.sin[j * self.h + k - 1]);
            let (ak, bk) = (c[2 * k - 1], c[2 * k]);
            d += ak * ck + bk * sk;
            v += kw * (bk * ck - ak * sk);
            a -= kw * kw * (ak * ck + bk * sk);
        }
        [d, v, a]
    }
}

/// The scratch memory of harmonic balance with H harmonics: the basis on the solution grid
/// (N samples) and on the error-estimate grid (8N), the FFT plan and buffers. Build it once
/// with [`HarmonicWorkspace::new`] and pass it to [`super::harmonic_balance_in`] for every orbit.
pub struct HarmonicWorkspace {
    pub(crate) coarse: Basis,
    pub(crate) fine: Basis,
    pub(crate) fft: std::sync::Arc<dyn Fft<f64>>,
    pub(crate) buf: Vec<Complex<f64>>,
}

impl std::fmt::Debug for HarmonicWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HarmonicWorkspace")
            .field("harmonics", &self.coarse.h)
            .field("samples", &self.coarse.n)
            .finish_non_exhaustive()
    }
}

impl HarmonicWorkspace {
    /// The workspace for `harmonics` harmonics. N is the smallest power of two at least 4H
    /// and 16.
    pub fn new(harmonics: Harmonics) -> Result<Self, AnalysisError> {
        Self::with_samples(harmonics, default_samples(harmonics.get()))
    }

    /// The workspace for `harmonics` harmonics on `samples` samples of the period
    /// (a power of two, at least 4H and 16): more samples than [`HarmonicWorkspace::new`]'s
    /// change the aliasing of the force's higher harmonics, which is how an error estimate
    /// sees it. The error-estimate grid stays eight times the default N.
    pub fn with_samples(harmonics: Harmonics, samples: usize) -> Result<Self, AnalysisError> {
        let h = harmonics.get();
        let n = default_samples(h);
        if samples < n || !samples.is_power_of_two() {
            return Err(ParameterError::count(
                "samples",
                samples,
                "a power of two, at least 4H and 16",
            )
            .into());
        }
        Ok(Self {
            coarse: Basis::new(h, samples),
            fine: Basis::new(h, 8 * n),
            fft: FftPlanner::new().plan_fft_forward(samples),
            buf: vec![Complex::new(0.0, 0.0); samples],
        })
    }

    /// N, the samples of the solution grid.
    #[must_use]
    pub fn samples(&self) -> usize {
        self.coarse.n
    }

    /// H, the number of harmonics.
    #[must_use]
    pub fn harmonics(&self) -> usize {
        self.coarse.h
    }
}

/// The default N for H harmonics: the smallest power of two at least 4H and 16.
pub(crate) fn default_samples(h: usize) -> usize {
    (4 * h).max(16).next_power_of_two()
}
