//! `failure-map`: the first failure (its mode, voltage and displacement) over two key paths
//! (Fig. 5).

use dea_analysis::failure::{Failure, FailureOptions, failure};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::map::MapPlan;
use super::{Axis, Kind, Tick};
use crate::SceneError;
use crate::answer::{Answer, Map};
use crate::charts::{ChartError, Charts, KV, MM, axis_of, failure_modes, lines};
use crate::scene::Scene;
use crate::summary::{count_err, failed, tally};
use crate::tables::{Table, number};

/// The keys of a `failure-map` study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureMap {
    /// The rows' key path and values.
    pub x: Axis,
    /// The columns' key path and values.
    pub y: Axis,
}

/// The first failure over two parameters.
pub type FailureMapOutcome = Map<Failure>;

impl Kind for FailureMap {
    type Plan = MapPlan;
    type Outcome = FailureMapOutcome;

    fn plan(&self, scene: &Scene) -> Result<MapPlan, SceneError> {
        MapPlan::new(scene, &self.x, &self.y)
    }

    fn size(plan: &MapPlan) -> usize {
        plan.size()
    }

    fn run(plan: &MapPlan, tick: Tick<'_>) -> Answer<FailureMapOutcome> {
        Ok(plan.run(|a| Ok(failure(a, &FailureOptions::default())?), tick))
    }

    fn tables(map: &FailureMapOutcome, name: &str) -> Vec<Table> {
        let mut t = Table::new(
            name,
            &[&map.x_key, &map.y_key, "mode", "voltage", "displacement"],
        );
        for ((i, j), f) in map.grid.iter() {
            let mut row = vec![number(map.grid.rows()[i]), number(map.grid.columns()[j])];
            match f {
                Ok(f) => row.extend([
                    f.mode.name().to_string(),
                    number(f.voltage),
                    number(f.displacement),
                ]),
                Err(e) => row.extend([e.label().to_string(), String::new(), String::new()]),
            }
            t.rows.push(row);
        }
        vec![t]
    }

    fn charts(map: &FailureMapOutcome, charts: &mut Charts<'_>) -> Result<(), ChartError> {
        let name = charts.name().to_string();
        let (x, xu) = axis_of(&map.x_key);
        let (y, yu) = axis_of(&map.y_key);
        let s = failure_modes(&map.grid, xu, yu);
        charts.add("", format!("{name}: first failure mode"), &x, &y, s)?;
        charts.add(
            "_voltage",
            format!("{name}: critical voltage"),
            &x,
            "critical voltage (kV)",
            lines(map, |f| Some(f.voltage * KV)),
        )?;
        charts.add(
            "_displacement",
            format!("{name}: largest displacement"),
            &x,
            "displacement at failure (mm)",
            lines(map, |f| Some(f.displacement * MM)),
        )
    }

    fn summary(map: &FailureMapOutcome) -> Value {
        let (bad, n) = count_err(map.grid.iter().map(|c| c.1));
        let modes = tally(map.grid.iter().map(|(_, f)| match f {
            Ok(f) => f.mode.name(),
            Err(e) => e.label(),
        }));
        let best = map
            .grid
            .iter()
            .filter_map(|((i, j), f)| f.as_ref().ok().map(|f| (i, j, f)))
            .max_by(|a, b| a.2.displacement.abs().total_cmp(&b.2.displacement.abs()));
        json!({
            "modes": modes,
            "largest_displacement": best.map(|(i, j, f)| json!({
                map.x_key.clone(): map.grid.rows()[i],
                map.y_key.clone(): map.grid.columns()[j],
                "mode": f.mode.name(), "voltage": f.voltage, "displacement": f.displacement })),
            "cells": failed(bad, n),
        })
    }
}
