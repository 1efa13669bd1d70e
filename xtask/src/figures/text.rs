//! The paper-comparison text: each figure's title, what the paper states, and what the model
//! gives, written from the data. Where a number could not be computed the text says so.

use dea_analysis::failure::FailureMode;
use dea_analysis::maps::Grid;
use dea_scene::engine::Answer;

use super::compute::{
    DisplacementMaps, Envelopes, FailureMaps, Resonance, StaticCurve, Study8 as Study, Transient,
};
use super::{KV, MM};

/// A figure's title, the paper's statement and the model's.
pub struct Prose {
    pub title: String,
    pub paper: String,
    pub model: String,
}

fn prose(title: impl Into<String>, paper: impl Into<String>, model: String) -> Prose {
    Prose {
        title: title.into(),
        paper: paper.into(),
        model,
    }
}

/// A number for the text, or "n/a" where it could not be computed.
struct Maybe(Option<f64>, usize);

impl std::fmt::Display for Maybe {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(x) => write!(f, "{x:.*}", self.1),
            None => f.write_str("n/a"),
        }
    }
}

fn mm(grid: &Grid<Answer<f64>>, i: usize, j: usize) -> Maybe {
    Maybe(
        grid.get(i, j).and_then(|r| r.as_ref().ok()).map(|x| x * MM),
        4,
    )
}

pub fn fig3b(d: &StaticCurve) -> Prose {
    let at = |k: usize| Maybe(d.at[k].1.as_ref().ok().map(|x| x * MM), 4);
    prose(
        "Fig. 3b: static actuation of the paper's actuator",
        "Model and experiment agree (no numbers given); the curve is drawn against the measured points.",
        format!(
            "D − D0 = {} mm at 3 kV, {} mm at 6 kV, {} mm at 10 kV; the film breaks down at {:.2} kV ({:.3} mm). The displacement grows as Φ² at first.",
            at(0),
            at(1),
            at(2),
            d.failure.voltage * KV,
            d.failure.displacement * MM
        ),
    )
}

/// Whether every cell is a number that rises along the rows (at each column) and along the
/// columns (at each row).
fn monotone(grid: &Grid<Answer<f64>>) -> (bool, bool) {
    let v = |i: usize, j: usize| grid.get(i, j).and_then(|r| r.as_ref().ok()).copied();
    let (n, m) = (grid.rows().len(), grid.columns().len());
    let rising = |a: Option<f64>, b: Option<f64>| matches!((a, b), (Some(a), Some(b)) if b > a);
    let rows = (0..m).all(|j| (1..n).all(|i| rising(v(i - 1, j), v(i, j))));
    let cols = (0..n).all(|i| (1..m).all(|j| rising(v(i, j - 1), v(i, j))));
    (rows, cols)
}

pub fn fig4a(d: &DisplacementMaps) -> Prose {
    let g = &d.frame_support;
    let (mono_b, mono_l) = monotone(g);
    prose(
        format!(
            "Fig. 4a: displacement at {} kV against B and L0 (A = 15 mm, λ = 1.5)",
            d.voltage * KV
        ),
        "The displacement increases with B and with L0.",
        format!(
            "Increases with B at every L0: {mono_b}; increases with L0 at every B: {mono_l}. From {} mm (B = 20, L0 = 20 mm) to {} mm (B = 50, L0 = 40 mm); {} mm for the paper's design.",
            mm(g, 0, 0),
            mm(g, 30, 5),
            mm(g, 15, 2)
        ),
    )
}

/// The spread (largest minus smallest) of the numbers among `cells`.
fn spread<'a>(cells: impl Iterator<Item = &'a Answer<f64>>) -> f64 {
    let (lo, hi) = cells
        .filter_map(|r| r.as_ref().ok())
        .fold((f64::MAX, f64::MIN), |(lo, hi), &x| {
            (lo.min(x * MM), hi.max(x * MM))
        });
    hi - lo
}

pub fn fig4b(d: &DisplacementMaps) -> Prose {
    let g = &d.prestretch;
    // Spread over λp at λa = 1.5 against spread over λa at λp = 1.5.
    let spread_p = spread(g.row(5).iter());
    let spread_a = spread(g.column(1));
    prose(
        format!(
            "Fig. 4b: displacement at {} kV against the pre-stretches (B = 35 mm, L0 = 28 mm)",
            d.voltage * KV
        ),
        "The passive pre-stretch has a negligible influence; the active pre-stretch a more evident one (thinner film, higher field).",
        format!(
            "At λa(p) = 1.5, λp(p) from 1 to 3 moves the displacement by {spread_p:.4} mm; at λp(p) = 1.5, λa(p) from 1 to 3 moves it by {spread_a:.4} mm ({} → {} mm).",
            mm(g, 0, 1),
            mm(g, 20, 1)
        ),
    )
}

/// The (row, column) axis values, scaled by `unit`, of the cells that fail by loss of tension.
fn loss_of_tension_cells(
    grid: &Grid<Answer<dea_analysis::failure::Failure>>,
    unit: f64,
    show: impl Fn(f64, f64) -> String,
) -> String {
    grid.iter()
        .filter(|(_, f)| matches!(f, Ok(f) if f.mode == FailureMode::LossOfTension))
        .map(|((i, j), _)| show(grid.rows()[i] * unit, grid.columns()[j] * unit))
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn fig5a(d: &FailureMaps) -> Prose {
    prose(
        "Fig. 5a: failure mode over (B, L0), λ = 1.5",
        "Only B = 20 mm with L0 = 28–34 mm fails by electrical breakdown; all other combinations by loss of tension.",
        format!(
            "The opposite (docs/errata.md, E6): loss of tension only at (B, L0) in mm = {}; electrical breakdown everywhere else.",
            loss_of_tension_cells(&d.frame_support, MM, |b, l| format!("({b:.0}, {l:.0})"))
        ),
    )
}

pub fn fig5b(d: &FailureMaps) -> Prose {
    prose(
        "Fig. 5b: failure mode over (λa(p), λp(p)), B = 35 mm, L0 = 28 mm",
        "Only λa(p) = 1.0 can fail by electrical breakdown; all other combinations by loss of tension.",
        format!(
            "The opposite (docs/errata.md, E6): loss of tension only at (λa(p), λp(p)) = {}; breakdown elsewhere.",
            loss_of_tension_cells(&d.prestretch, 1.0, |a, p| format!("({a}, {p})"))
        ),
    )
}

pub fn fig5c(d: &FailureMaps) -> Prose {
    // The critical voltage against B, at every second L0, rising from the second B on.
    let g = &d.frame_support;
    let rising_b = (0..g.columns().len()).step_by(2).all(|j| {
        let v: Vec<f64> = g
            .column(j)
            .filter_map(|f| f.as_ref().ok().map(|f| f.voltage * KV))
            .collect();
        v.windows(2).skip(1).all(|w| w[1] > w[0])
    });
    prose(
        "Fig. 5c: critical voltage and largest displacement against B and L0",
        "At constant L0, a larger B gives a larger displacement and a larger critical voltage; at constant B, a smaller L0 gives a larger critical voltage and a smaller displacement.",
        format!(
            "Critical voltage rises with B (from B = 25 mm on) at every L0: {rising_b}. The companion chart fig5c_displacement.svg shows the largest displacement; data in fig5_frame_support.csv."
        ),
    )
}

pub fn fig5c_displacement() -> Prose {
    prose(
        "Fig. 5c (second chart): largest displacement against B and L0",
        "See Fig. 5c.",
        "The largest displacement grows with B and with L0 (data in fig5_frame_support.csv)."
            .into(),
    )
}

pub fn fig5d(d: &FailureMaps) -> Prose {
    let v = |i: usize| {
        let f = d.prestretch.get(i, 2).and_then(|r| r.as_ref().ok());
        Maybe(f.map(|f| f.voltage * KV), 2)
    };
    prose(
        "Fig. 5d: critical voltage against the pre-stretches",
        "A higher active pre-stretch lowers the critical voltage; the passive pre-stretch affects the largest displacement.",
        format!(
            "At λp(p) = 1.5 the critical voltage falls with λa(p): {} kV at 1.0, {} kV at 1.5, {} kV at 2.0, {} kV at 3.0 (data in fig5_prestretch.csv).",
            v(0),
            v(2),
            v(4),
            v(8)
        ),
    )
}

pub fn fig6a(d: &Transient) -> Prose {
    let (o, d0) = (&d.section.orbit, d.reference_position);
    prose(
        format!(
            "Fig. 6a: response to Φac = {} kV at f = {} Hz, ζ = 0.181 N s/m",
            d.forcing.amplitude() * KV,
            d.forcing.frequency()
        ),
        "With ζ = 0.181 N s/m the theory matches the measured displacement (no numbers given).",
        format!(
            "The steady response oscillates at 2f = {} Hz between {:.4} and {:.4} mm about D0 (amplitude {:.4} mm, mean {:.4} mm).",
            2.0 * d.forcing.frequency(),
            (o.min - d0) * MM,
            (o.max - d0) * MM,
            o.amplitude * MM,
            (o.mean - d0) * MM
        ),
    )
}

pub fn fig6b() -> Prose {
    prose(
        "Fig. 6b: phase portrait of the transient from rest",
        "The phase curve starts at the initial position and forms a ring-shaped band.",
        "The transient spirals out from rest onto the limit cycle (data in fig6a.csv).".into(),
    )
}

pub fn fig6c(d: &Transient) -> Prose {
    let (o, p) = (&d.section.orbit, &d.section);
    prose(
        "Fig. 6c: limit cycle and stroboscopic Poincaré section",
        "The limit cycle is a smooth closed curve and the Poincaré map converges to a point on it: the response is periodic.",
        format!(
            "Floquet multipliers {:.4} ± {:.4}i (|μ| = {:.4}): stable. After {} periods the section lies {} (relative) from the shooting fixed point.",
            o.multipliers[0].re,
            o.multipliers[0].im.abs(),
            o.multipliers[0].modulus(),
            p.section.len() - 1,
            Scientific(p.distances.last().copied())
        ),
    )
}

/// A number in scientific form with one decimal, or "n/a".
struct Scientific(Option<f64>);

impl std::fmt::Display for Scientific {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(x) => write!(f, "{x:.1e}"),
            None => f.write_str("n/a"),
        }
    }
}

pub fn fig7a(d: &Resonance) -> Prose {
    let c = &d.fit.coefficients;
    // The vertex of Eq. 12's parabola, from its printed coefficients.
    let vertex = 5.7839 / (2.0 * 0.1229);
    prose(
        "Fig. 7a: damping coefficient against drive frequency (Eq. 12)",
        "ζ = 0.1229 f² − 5.7839 f + 68.1729, fitted to amplitudes measured at five frequencies.",
        format!(
            "Identification round trip: amplitudes computed with Eq. 12 at 21–26 Hz give ζ back, and the quadratic fit of those gives c = [{:.4}, {:.4}, {:.4}] (condition number {:.1e}). Eq. 12 has its minimum, {:.3} N s/m, at {:.2} Hz.",
            c[0],
            c[1],
            c[2],
            d.fit.condition_number,
            d.law.at_frequency(vertex),
            vertex
        ),
    )
}

pub fn fig7b(d: &Resonance) -> Prose {
    let (r12, rc) = (&d.eq12.resonance, &d.constant.resonance);
    prose(
        "Fig. 7b: steady-state amplitude against drive frequency, Φac = 2 kV",
        "The amplitude peaks at a drive frequency of 23.59 Hz, consistent with the experiment.",
        format!(
            "With Eq. 12 the resonance, refined between grid points, is at {:.3} Hz ({:+.2} % from 23.59 Hz) with amplitude {:.4} mm; with constant ζ = 0.181 N s/m at {:.3} Hz ({:.4} mm).",
            r12.frequency,
            100.0 * (r12.frequency / 23.59 - 1.0),
            r12.amplitude * MM,
            rc.frequency,
            rc.amplitude * MM
        ),
    )
}

pub fn fig7c(d: &Resonance) -> Prose {
    prose(
        "Fig. 7c: response to the swept sine (0.1 Hz + 1 Hz/s, 2 kV, ζ(f) of Eq. 12)",
        "The measured response peaks at about t = 24.02 s, taken as a drive of about 24.02 Hz.",
        format!(
            "The simulated response peaks at t = {:.3} s, when the drive is at {:.3} Hz (f = 0.1 + t); see docs/errata.md, E7.",
            d.sweep.peak_time, d.sweep.peak_drive_frequency
        ),
    )
}

pub fn fig7d(d: &Resonance) -> Prose {
    prose(
        "Fig. 7d: amplitude spectrum of the swept response",
        "The measured spectrum peaks at 47.28 Hz, about twice the drive frequency at the peak.",
        format!(
            "The simulated spectrum peaks at {:.3} Hz ({:+.2} % from 47.28 Hz); the small-signal natural frequency at D0 is {:.3} Hz.",
            d.sweep.spectral_peak,
            100.0 * (d.sweep.spectral_peak / 47.28 - 1.0),
            d.natural_frequency
        ),
    )
}

/// What the paper states for each study of Fig. 8.
fn study_statement(id: &str) -> &'static str {
    match id {
        "8a" => {
            "With a larger bias Φdc the resonant frequency falls and the amplitude at resonance rises."
        }
        "8b" => "Both the resonant frequency and the amplitude rise with L0.",
        "8c" => {
            "The resonant frequency falls markedly as B grows; the amplitude first rises, then falls."
        }
        _ => "Both the resonant frequency and the amplitude rise with λa(p).",
    }
}

pub fn study(s: &Study) -> Prose {
    let lines: Vec<String> = s
        .values
        .iter()
        .zip(&s.responses)
        .map(|(v, r)| {
            format!(
                "{} = {v} {}: {:.3} Hz, {:.4} mm",
                s.name,
                s.unit,
                r.resonance.frequency,
                r.resonance.amplitude * MM
            )
        })
        .collect();
    prose(
        format!(
            "Fig. {}: resonance against {} (Φac = 2 kV, ζ(f) of Eq. 12)",
            s.id, s.name
        ),
        study_statement(s.id),
        format!(
            "Resonance (refined) and peak amplitude: {}.",
            lines.join("; ")
        ),
    )
}

pub fn envelope(d: &Envelopes) -> Prose {
    let lowest = |e: &[dea_analysis::envelope::EnvelopePoint]| {
        e.iter()
            .min_by(|a, b| a.amplitude_limit.total_cmp(&b.amplitude_limit))
            .map_or_else(String::new, |p| {
                format!(
                    "{:.2} kV at {} Hz ({}, stroke {:.2} mm)",
                    p.amplitude_limit * KV,
                    p.frequency,
                    p.limit.name(),
                    p.stroke * MM
                )
            })
    };
    // Frequencies whose orbit stays inside every limit past the static failure voltage.
    let beyond = |e: &[dea_analysis::envelope::EnvelopePoint]| {
        e.iter()
            .filter(|p| p.amplitude_limit > d.static_failure)
            .count()
    };
    let highest = |e: &[dea_analysis::envelope::EnvelopePoint]| {
        e.iter().map(|p| p.amplitude_limit).fold(0.0, f64::max) * 1e-3
    };
    prose(
        "Beyond the paper: the safe operating envelope without bias",
        "The paper's failure analysis is static (first failure at 12.51 kV in the model); it does not bound the dynamic drive.",
        format!(
            "The largest Φac whose orbit, continued from a small drive, stays stable, inside the frames and below the film's loss of tension and breakdown over its whole cycle: lowest {} with ζ = 0.181 N s/m, {} with Eq. 12. Near the 2f resonance the block reaches the upper frame well below the static failure voltage; at {} of {} frequencies (ζ = 0.181) and {} of {} (Eq. 12) the orbit stays inside every limit past the static failure voltage, up to {:.2} kV and {:.2} kV, where the film breaks down on the orbit. See docs/dynamics.md.",
            lowest(&d.constant),
            lowest(&d.eq12),
            beyond(&d.constant),
            d.constant.len(),
            beyond(&d.eq12),
            d.eq12.len(),
            highest(&d.constant),
            highest(&d.eq12)
        ),
    )
}
