//! The events that stop a run: the block at a frame, the active film at loss of tension or
//! breakdown. Each is a root function, positive while the run may go on, that diffsol
//! locates between steps; one table (`ROOTS`) ties each root function's index to its kind.

use serde::{Deserialize, Serialize};

use crate::Events;
use crate::films::Films;

/// What stopped a run early.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// The hoop stress of the active film reached zero (Eq. 9).
    LossOfTension,
    /// The field in the active film reached the breakdown law (Eq. 10).
    ElectricalBreakdown,
    /// The block reached the active film's frame plane, D = 0.
    LowerFrame,
    /// The block reached the passive film's frame plane, D = L0.
    UpperFrame,
}

/// An event that stopped a run, with the state there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// When, in s.
    pub time: f64,
    /// D then, in m.
    pub position: f64,
    /// Ḋ then, in m/s.
    pub velocity: f64,
    /// Φ then, in V.
    pub voltage: f64,
}

/// The root functions diffsol watches, by index: the kind of event each one signals.
pub(crate) const ROOTS: [EventKind; 4] = [
    EventKind::LowerFrame,
    EventKind::UpperFrame,
    EventKind::LossOfTension,
    EventKind::ElectricalBreakdown,
];

/// The value of each root function of [`ROOTS`] with the block at D (`position`, m, which must
/// lie in the admissible travel for the failure margins) under Φ (`voltage`, V). Events that
/// `events` does not ask for, and failure margins that cannot be evaluated, stay at 1. With
/// `screen`, the films may give the two failure margins as [`dea_ode::UNSEEN`] where they hold by far
/// ([`Films::failure_margins`]; the cone's `Actuator::holds`): their square root and power
/// (a seventh of a swept sine's time) are then not needed.
pub(crate) fn root_values<F: Films + ?Sized>(
    films: &F,
    events: Events,
    (position, evaluable): (f64, f64),
    voltage: f64,
    screen: bool,
    g: &mut [f64],
) {
    let margins = if events.failure {
        films.failure_margins(evaluable, voltage, screen)
    } else {
        None
    };
    let l0 = films.support_length();
    for (gi, kind) in g.iter_mut().zip(ROOTS) {
        *gi = match kind {
            EventKind::LowerFrame if events.frames => position / l0,
            EventKind::UpperFrame if events.frames => 1.0 - position / l0,
            EventKind::LossOfTension => margins.map_or(1.0, |m| m[0]),
            EventKind::ElectricalBreakdown => margins.map_or(1.0, |m| m[1]),
            _ => 1.0,
        };
    }
}
