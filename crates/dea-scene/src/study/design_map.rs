//! `design-map`: the static displacement over two key paths at one voltage (Fig. 4).

use dea_analysis::statics::Equilibrium;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::map::MapPlan;
use super::static_curve::displacement;
use super::{Axis, Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, Map};
use crate::charts::{ChartError, Charts, KV, MM, axis_of, lines};
use crate::scene::Scene;
use crate::summary::{count_err, failed};
use crate::tables::{Table, cells, number, status};

/// The keys of a `design-map` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignMap {
    /// The rows' key path and values.
    pub x: Axis,
    /// The columns' key path and values.
    pub y: Axis,
    /// Φ, in V.
    pub voltage: f64,
}

/// The equilibrium at `voltage` over two parameters.
#[derive(Debug, Clone)]
pub struct DesignMapOutcome {
    /// Φ, in V.
    pub voltage: f64,
    /// The equilibria.
    pub map: Map<Equilibrium>,
}

/// A design map, checked.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    map: MapPlan,
    voltage: f64,
}

impl Kind for DesignMap {
    type Plan = Plan;
    type Outcome = DesignMapOutcome;

    fn plan(&self, scene: &Scene) -> Result<Plan, SceneError> {
        let map = MapPlan::new(scene, &self.x, &self.y)?;
        let voltage = dea_numerics::check::finite("voltage", self.voltage)
            .map_err(|e| SceneError::invalid("voltage", e.value, e.requirement))?;
        Ok(Plan { map, voltage })
    }

    fn size(plan: &Plan) -> usize {
        plan.map.size()
    }

    fn run(plan: &Plan, tick: Tick<'_>) -> Answer<DesignMapOutcome> {
        Ok(DesignMapOutcome {
            voltage: plan.voltage,
            map: plan.map.run(|a| displacement(a, plan.voltage), tick),
        })
    }

    fn tables(outcome: &DesignMapOutcome, name: &str) -> Vec<Table> {
        let map = &outcome.map;
        let mut t = Table::new(
            name,
            &[
                &map.x_key,
                &map.y_key,
                "position",
                "displacement",
                "stable",
                "status",
            ],
        );
        for ((i, j), e) in map.grid.iter() {
            let mut row = vec![number(map.grid.rows()[i]), number(map.grid.columns()[j])];
            row.extend(cells(e, 3, |e| {
                vec![
                    number(e.position),
                    number(e.displacement),
                    e.stable.to_string(),
                ]
            }));
            row.push(status(e));
            t.rows.push(row);
        }
        vec![t]
    }

    fn charts(outcome: &DesignMapOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let map = &outcome.map;
        let s = lines(map, |e| Some(e.displacement * MM));
        let (x, _) = axis_of(&map.x_key);
        let title = format!(
            "{}: displacement at {:.3} kV",
            charts.name(),
            outcome.voltage * KV
        );
        charts.add("", title, &x, "displacement (mm)", s)
    }

    fn summary(outcome: &DesignMapOutcome) -> Value {
        let map = &outcome.map;
        let (bad, n) = count_err(map.grid.iter().map(|c| c.1));
        let best = map
            .grid
            .iter()
            .filter_map(|((i, j), e)| e.as_ref().ok().map(|e| (i, j, e.displacement)))
            .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
        json!({
            "voltage": outcome.voltage,
            "largest_displacement": best.map(|(i, j, d)| json!({
                map.x_key.clone(): map.grid.rows()[i],
                map.y_key.clone(): map.grid.columns()[j],
                "displacement": d })),
            "cells": failed(bad, n),
        })
    }
}
