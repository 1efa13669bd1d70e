//! Tabulating: the CSV data of each figure, in the units of its column names.

use dea_analysis::failure::Failure;
use dea_analysis::maps::Grid;
use dea_scene::engine::Answer;

use super::compute::{
    DisplacementMaps, Envelopes, FailureMaps, Resonance, StaticCurve, Study8 as Study, Transient,
};
use super::{Cell, FigureError, KV, MM, Table, cell, n};

type R<T> = Result<T, FigureError>;

pub fn fig3b(d: &StaticCurve) -> Table {
    let mut t = Table::new("fig3b", vec!["voltage_kV", "displacement_mm"]);
    for &(phi, x) in &d.points {
        t.push(vec![n(phi * KV), n(x * MM)]);
    }
    t
}

/// A map of displacements: one row per grid cell, the axes scaled by `unit`.
fn displacement_table(
    name: &str,
    header: [&'static str; 3],
    grid: &Grid<Answer<f64>>,
    unit: f64,
) -> R<Table> {
    let mut t = Table::new(name, header.to_vec());
    for (i, &x) in grid.rows().iter().enumerate() {
        for (j, &y) in grid.columns().iter().enumerate() {
            t.push(vec![n(x * unit), n(y * unit), n(cell(grid, i, j)? * MM)]);
        }
    }
    Ok(t)
}

pub fn fig4a(d: &DisplacementMaps) -> R<Table> {
    displacement_table(
        "fig4a",
        ["frame_radius_mm", "support_length_mm", "displacement_mm"],
        &d.frame_support,
        MM,
    )
}

pub fn fig4b(d: &DisplacementMaps) -> R<Table> {
    displacement_table(
        "fig4b",
        ["active_prestretch", "passive_prestretch", "displacement_mm"],
        &d.prestretch,
        1.0,
    )
}

/// A failure map: one row per grid cell with the mode, the critical voltage and the largest
/// displacement, the axes scaled by `unit`.
fn failure_table(
    name: &str,
    axes: [&'static str; 2],
    grid: &Grid<Answer<Failure>>,
    unit: f64,
) -> R<Table> {
    let mut t = Table::new(
        name,
        vec![
            axes[0],
            axes[1],
            "mode",
            "critical_voltage_kV",
            "displacement_mm",
        ],
    );
    for (i, &x) in grid.rows().iter().enumerate() {
        for (j, &y) in grid.columns().iter().enumerate() {
            let f = cell(grid, i, j)?;
            t.push(vec![
                n(x * unit),
                n(y * unit),
                Cell::Text(f.mode.name().into()),
                n(f.voltage * KV),
                n(f.displacement * MM),
            ]);
        }
    }
    Ok(t)
}

pub fn fig5_frame_support(d: &FailureMaps) -> R<Table> {
    failure_table(
        "fig5_frame_support",
        ["frame_radius_mm", "support_length_mm"],
        &d.frame_support,
        MM,
    )
}

pub fn fig5_prestretch(d: &FailureMaps) -> R<Table> {
    failure_table(
        "fig5_prestretch",
        ["active_prestretch", "passive_prestretch"],
        &d.prestretch,
        1.0,
    )
}

pub fn fig6a(d: &Transient) -> Table {
    let tr = &d.section.transient;
    let d0 = d.reference_position;
    let mut t = Table::new(
        "fig6a",
        vec!["time_s", "displacement_mm", "velocity_mm_per_s"],
    );
    for ((&time, &x), &v) in tr.time.iter().zip(&tr.position).zip(&tr.velocity) {
        t.push(vec![n(time), n((x - d0) * MM), n(v * MM)]);
    }
    t
}

pub fn fig6c(d: &Transient) -> Table {
    let d0 = d.reference_position;
    let mut t = Table::new(
        "fig6c",
        vec!["kind", "displacement_mm", "velocity_mm_per_s"],
    );
    for (&x, &v) in d.cycle.position.iter().zip(&d.cycle.velocity) {
        t.push(vec![
            Cell::Text("limit-cycle".into()),
            n((x - d0) * MM),
            n(v * MM),
        ]);
    }
    for x in &d.section.section {
        t.push(vec![
            Cell::Text("poincare".into()),
            n((x[0] - d0) * MM),
            n(x[1] * MM),
        ]);
    }
    t
}

/// The damping law of Eq. 12 from 15 to 35 Hz: (f, ζ).
pub fn damping_curve(d: &Resonance) -> Vec<(f64, f64)> {
    (0..=100)
        .map(|i| 15.0 + 0.2 * f64::from(i))
        .map(|f| (f, d.law.at_frequency(f)))
        .collect()
}

pub fn fig7a(d: &Resonance) -> Table {
    let mut t = Table::new("fig7a", vec!["frequency_Hz", "zeta_N_s_per_m"]);
    for (f, z) in damping_curve(d) {
        t.push(vec![n(f), n(z)]);
    }
    t
}

pub fn fig7b(d: &Resonance) -> Table {
    let mut t = Table::new(
        "fig7b",
        vec!["frequency_Hz", "amplitude_eq12_mm", "amplitude_const_mm"],
    );
    for (a, b) in d.eq12.points.iter().zip(&d.constant.points) {
        t.push(vec![
            n(a.frequency),
            n(a.amplitude * MM),
            n(b.amplitude * MM),
        ]);
    }
    t
}

/// The envelope of the swept response over 50-sample windows: (t, max, min) in s and mm.
pub fn sweep_envelope(d: &Resonance) -> Vec<(f64, f64, f64)> {
    let r = &d.sweep.response;
    let d0 = d.reference_position;
    (0..r.time.len())
        .collect::<Vec<_>>()
        .chunks(50)
        .map(|chunk| {
            let ds = chunk.iter().map(|&i| (r.position[i] - d0) * MM);
            let (mn, mx) = ds.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
            (r.time[chunk[0]], mx, mn)
        })
        .collect()
}

pub fn fig7c(d: &Resonance) -> Table {
    let mut t = Table::new(
        "fig7c",
        vec!["time_s", "max_displacement_mm", "min_displacement_mm"],
    );
    for (time, mx, mn) in sweep_envelope(d) {
        t.push(vec![n(time), n(mx), n(mn)]);
    }
    t
}

/// The spectrum up to 100 Hz: (f, |X|) in Hz and mm.
pub fn spectrum(d: &Resonance) -> Vec<(f64, f64)> {
    d.sweep
        .frequencies
        .iter()
        .zip(&d.sweep.magnitudes)
        .filter(|(f, _)| **f <= 100.0)
        .map(|(&f, &m)| (f, m * MM))
        .collect()
}

pub fn fig7d(d: &Resonance) -> Table {
    let mut t = Table::new("fig7d", vec!["frequency_Hz", "magnitude_mm"]);
    for (f, m) in spectrum(d) {
        t.push(vec![n(f), n(m)]);
    }
    t
}

/// A study's curves and its resonances.
pub fn study(s: &Study) -> [Table; 2] {
    let mut t = Table::new(
        &format!("fig{}", s.id),
        vec!["parameter", "frequency_Hz", "amplitude_mm"],
    );
    let mut summary = Table::new(
        &format!("fig{}_resonance", s.id),
        vec!["parameter", "resonance_Hz", "peak_amplitude_mm"],
    );
    for (v, r) in s.values.iter().zip(&s.responses) {
        for p in &r.points {
            t.push(vec![n(*v), n(p.frequency), n(p.amplitude * MM)]);
        }
        summary.push(vec![
            n(*v),
            n(r.resonance.frequency),
            n(r.resonance.amplitude * MM),
        ]);
    }
    [t, summary]
}

pub fn envelope(d: &Envelopes) -> Table {
    let mut t = Table::new(
        "envelope",
        vec![
            "frequency_Hz",
            "limit_const_kV",
            "limit_const",
            "stroke_const_mm",
            "limit_eq12_kV",
            "limit_eq12",
            "stroke_eq12_mm",
        ],
    );
    for (a, b) in d.constant.iter().zip(&d.eq12) {
        t.push(vec![
            n(a.frequency),
            n(a.amplitude_limit * KV),
            Cell::Text(a.limit.name().into()),
            n(a.stroke * MM),
            n(b.amplitude_limit * KV),
            Cell::Text(b.limit.name().into()),
            n(b.stroke * MM),
        ]);
    }
    t
}
