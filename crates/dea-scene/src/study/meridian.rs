//! The films' meridians at chosen voltages, in both shapes (issue 33, items 5 and 6): the
//! membrane's computed profile of each film at its equilibrium, against the paper's straight
//! cone at the cone's own equilibrium, in the actuator's coordinates (r from the axis, z from
//! the active film's frame; the block's rim at (A, D), the frames at (B, 0) and (B, L0)). The
//! `shape-comparison` study draws them where it is given `meridians`.

use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::Actuator;
use dea_dynamics::membrane::{MembraneOptions, MeridianPoint};
use serde_json::{Value, json};

use crate::answer::Answer;
use crate::charts::MM;
use crate::plot::{Mark, Series};
use crate::scene::Scene;
use crate::tables::{Table, number};

/// Points of each film's meridian.
const POINTS: usize = 41;

/// Both shapes' films at one voltage.
#[derive(Debug, Clone)]
pub struct Meridians {
    /// Φ, in V.
    pub voltage: f64,
    /// The membrane's equilibrium D, in m.
    pub membrane_position: f64,
    /// The cone's equilibrium D, in m.
    pub cone_position: f64,
    /// The active film's meridian, from the block's rim to the frame (heights above the
    /// active frame).
    pub active: Vec<MeridianPoint>,
    /// The passive film's, from the block's rim to its frame (heights above the active frame).
    pub passive: Vec<MeridianPoint>,
    /// The block's radius A and the frame's B, in m.
    pub radii: (f64, f64),
}

impl Meridians {
    /// The straight cone's height at radius r (m) for a film whose rim is at height `rim` and
    /// frame at `frame`.
    fn cone_height(&self, r: f64, rim: f64, frame: f64) -> f64 {
        let (a, b) = self.radii;
        frame + (rim - frame) * (b - r) / (b - a)
    }

    /// The largest gap between the membrane's active meridian and the straight line through
    /// its own ends (the sag), in m.
    #[must_use]
    pub fn sag(&self) -> f64 {
        let d = self.membrane_position;
        self.active
            .iter()
            .map(|p| (self.cone_height(p.radius, d, 0.0) - p.height).abs())
            .fold(0.0, f64::max)
    }
}

/// Both shapes' meridians of scene `s` under Φ (`voltage`, V).
pub(crate) fn meridians(s: &Scene, voltage: f64) -> Answer<Meridians> {
    let cone = Actuator::new(s.geometry()?, s.material()?)?;
    let at = equilibrium(&cone, voltage, &EquilibriumOptions::default())?;
    let a = s.membrane_actuator()?;
    let o = MembraneOptions::default();
    let b = a.equilibrium(voltage, &o)?;
    let l0 = a.support_length();
    let active = a.active().profile(&b.active, POINTS, o.tolerance)?;
    let mut passive = a.passive().profile(&b.passive, POINTS, o.tolerance)?;
    // The passive film's heights are above its own frame at L0, downwards.
    for p in &mut passive {
        p.height = l0 - p.height;
    }
    let g = s.geometry()?;
    Ok(Meridians {
        voltage,
        membrane_position: b.position,
        cone_position: at.position,
        active,
        passive,
        radii: (g.block_radius(), g.frame_radius()),
    })
}

/// The table of meridians: each point of each film in both shapes.
pub(crate) fn table(name: &str, all: &[(f64, Answer<Meridians>)]) -> Table {
    let mut t = Table::new(
        format!("{name}_meridians"),
        &[
            "voltage",
            "film",
            "radius",
            "membrane_height",
            "cone_height",
            "stretch_1",
            "stretch_2",
        ],
    );
    for (v, m) in all {
        let Ok(m) = m else { continue };
        let frame_top = m.passive.last().map_or(0.0, |p| p.height);
        for (film, points, frame) in [
            ("active", &m.active, 0.0),
            ("passive", &m.passive, frame_top),
        ] {
            for p in points {
                t.rows.push(vec![
                    number(*v),
                    film.to_string(),
                    number(p.radius),
                    number(p.height),
                    number(m.cone_height(p.radius, m.cone_position, frame)),
                    number(p.stretch_1),
                    number(p.stretch_2),
                ]);
            }
        }
    }
    t
}

/// The chart's series: each voltage's membrane films, solid, and cones, dashed, in mm.
pub(crate) fn series(all: &[(f64, Answer<Meridians>)]) -> Vec<Series> {
    let mut out = Vec::new();
    for (v, m) in all {
        let Ok(m) = m else { continue };
        let kv = v / 1e3;
        let frame_top = m.passive.last().map_or(0.0, |p| p.height);
        let mm = |p: &MeridianPoint| (p.radius * MM, p.height * MM);
        let membrane: Vec<(f64, f64)> = m
            .active
            .iter()
            .rev()
            .map(mm)
            .chain(m.passive.iter().map(mm))
            .collect();
        let (a, b) = m.radii;
        let cone = vec![
            (b * MM, 0.0),
            (a * MM, m.cone_position * MM),
            (b * MM, frame_top * MM),
        ];
        out.push(Series::line(format!("membrane, {kv} kV"), membrane));
        out.push(Series::marks(format!("cone, {kv} kV"), cone, Mark::Dashed));
    }
    out
}

/// The summary's fields: each voltage's equilibria and the active film's sag.
pub(crate) fn summary(all: &[(f64, Answer<Meridians>)]) -> Value {
    json!(
        all.iter()
            .map(|(v, m)| match m {
                Ok(m) => json!({
                    "voltage": v, "membrane_position": m.membrane_position,
                    "cone_position": m.cone_position, "active_sag": m.sag(),
                }),
                Err(e) => json!({ "voltage": v, "error": e.to_string() }),
            })
            .collect::<Vec<_>>()
    )
}
