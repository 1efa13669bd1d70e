//! A study's key numbers as JSON, for `summary.json` and the report: the resonance, the
//! failure mode and voltage, the spectrum peak, the orbit and its multipliers, and how many
//! points had no answer.

use serde_json::{Value, json};

use crate::engine::{Answer, Outcome, ResponseCurve, StudyResult, TransientRun};

fn failed(points: usize, total: usize) -> Value {
    json!({ "points": total, "without_answer": points })
}

fn count_err<'a, T: 'a>(it: impl Iterator<Item = &'a Answer<T>>) -> (usize, usize) {
    it.fold((0, 0), |(bad, n), a| (bad + usize::from(a.is_err()), n + 1))
}

fn resonance_json(c: &ResponseCurve) -> Value {
    let (bad, n) = count_err(c.points.iter().map(|p| &p.1));
    json!({
        "bias": c.bias,
        "amplitude": c.amplitude,
        "resonance": c.resonance.map(|r| json!({
            "frequency": r.frequency, "amplitude": r.amplitude, "bracketed": r.bracketed })),
        "points": failed(bad, n),
    })
}

/// An optimum as `dea optimise` prints it: `parameters` (KEY: value), `objective`,
/// `critical_voltage`, `margin_active`, `evaluations`.
fn optimum_json(o: &crate::optimise::Optimum) -> Value {
    json!({
        "parameters": o.parameters.iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect::<serde_json::Map<_, _>>(),
        "objective": o.objective,
        "critical_voltage": o.critical_voltage,
        "margin_active": o.margin_active,
        "evaluations": o.evaluations,
    })
}

/// The key numbers of a study, for `summary.json`.
#[must_use]
pub fn summary(result: &StudyResult) -> Value {
    match &result.outcome {
        Outcome::Viscous(v) => viscous_summary(v),
        Outcome::Fit { fit, .. } => json!({
            "kind": "fit",
            "parameters": fit.parameters.iter()
                .map(|(k, v)| (k.clone(), json!({ "value": v.value, "std_error": v.std_error })))
                .collect::<serde_json::Map<_, _>>(),
            "residual_rms": fit.residual_rms,
            "condition_number": fit.condition_number,
            "correlation": fit.correlation,
            "evaluations": fit.evaluations,
        }),
        Outcome::Optimise {
            objective,
            margin,
            optimum,
        } => {
            let mut o = optimum_json(optimum);
            o["kind"] = json!("optimise");
            o["goal"] = json!(objective.name());
            o["margin"] = json!(margin);
            o["starts"] = json!(optimum.starts);
            o
        }
        Outcome::ParetoFront {
            objective, points, ..
        } => {
            let front: Vec<Value> = points
                .iter()
                .filter(|p| !p.dominated)
                .filter_map(|p| p.optimum.as_ref().ok())
                .map(optimum_json)
                .collect();
            let bad = points.iter().filter(|p| p.optimum.is_err()).count();
            json!({
                "kind": "pareto-front",
                "goal": objective.name(),
                "front": front,
                "points": failed(bad, points.len()),
            })
        }
        Outcome::StaticCurve {
            reference_position,
            points,
            failure,
        } => {
            let (bad, n) = count_err(points.iter().map(|p| &p.1));
            json!({
                "kind": "static-curve",
                "reference_position": reference_position,
                "failure": failure_json(failure),
                "points": failed(bad, n),
            })
        }
        Outcome::DesignMap { voltage, map } => {
            let (bad, n) = count_err(map.grid.iter().map(|c| c.1));
            let best = map
                .grid
                .iter()
                .filter_map(|((i, j), e)| e.as_ref().ok().map(|e| (i, j, e.displacement)))
                .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
            json!({
                "kind": "design-map",
                "voltage": voltage,
                "largest_displacement": best.map(|(i, j, d)| json!({
                    map.x_key.clone(): map.grid.rows()[i],
                    map.y_key.clone(): map.grid.columns()[j],
                    "displacement": d })),
                "cells": failed(bad, n),
            })
        }
        Outcome::FailureMap(map) => {
            let (bad, n) = count_err(map.grid.iter().map(|c| c.1));
            let mut modes = serde_json::Map::new();
            for (_, f) in map.grid.iter() {
                let k = match f {
                    Ok(f) => f.mode.name(),
                    Err(e) => e.label(),
                };
                let c = modes.entry(k).or_insert(json!(0));
                *c = json!(c.as_u64().unwrap_or(0) + 1);
            }
            let best = map
                .grid
                .iter()
                .filter_map(|((i, j), f)| f.as_ref().ok().map(|f| (i, j, f)))
                .max_by(|a, b| a.2.displacement.abs().total_cmp(&b.2.displacement.abs()));
            json!({
                "kind": "failure-map",
                "modes": modes,
                "largest_displacement": best.map(|(i, j, f)| json!({
                    map.x_key.clone(): map.grid.rows()[i],
                    map.y_key.clone(): map.grid.columns()[j],
                    "mode": f.mode.name(), "voltage": f.voltage, "displacement": f.displacement })),
                "cells": failed(bad, n),
            })
        }
        Outcome::ParameterStudy { key, points, .. } => {
            let (bad, n) = count_err(points.iter().map(|p| &p.1));
            json!({ "kind": "parameter-study", "parameter": key, "points": failed(bad, n) })
        }
        Outcome::Transient {
            bias,
            amplitude,
            frequency,
            run,
            reference_position,
        } => {
            let orbit = match run {
                TransientRun::Periodic { section, .. } => {
                    let o = &section.orbit;
                    json!({
                        "period": o.period, "amplitude": o.amplitude,
                        "mean": o.mean - reference_position,
                        "multipliers": o.multipliers.iter().map(|m| json!({"re": m.re, "im": m.im})).collect::<Vec<_>>(),
                        "stable": o.stable, "crosses_failure": o.crosses_failure,
                    })
                }
                TransientRun::Plain(t) => json!({
                    "final_displacement": t.position.last().map(|d| d - reference_position),
                }),
            };
            json!({ "kind": "transient", "bias": bias, "amplitude": amplitude,
                    "frequency": frequency, "orbit": orbit })
        }
        Outcome::FrequencyResponse(c) => {
            let mut v = resonance_json(c);
            v["kind"] = json!("frequency-response");
            v
        }
        Outcome::ResonanceStudy { key, curves } => json!({
            "kind": "resonance-study",
            "parameter": key,
            "values": curves.iter().map(|(v, c)| json!({
                "value": v,
                "response": c.as_ref().map(resonance_json).unwrap_or_else(|e| json!({"error": e.to_string()})),
            })).collect::<Vec<_>>(),
        }),
        Outcome::SweptSine { result, .. } => json!({
            "kind": "swept-sine",
            "peak_time": result.peak_time,
            "peak_drive_frequency": result.peak_drive_frequency,
            "spectral_peak": result.spectral_peak,
        }),
        Outcome::IdentifyDamping { damping, fit, .. } => {
            let (bad, n) = count_err(damping.iter());
            json!({
                "kind": "identify-damping",
                "fit": match fit {
                    Ok(f) => json!({ "coefficients": f.coefficients, "rms_residual": f.rms_residual,
                                     "condition_number": f.condition_number }),
                    Err(e) => json!({ "error": e.to_string() }),
                },
                "points": failed(bad, n),
            })
        }
        Outcome::Bifurcation {
            frequency,
            bias,
            slices,
            ..
        } => {
            let (bad, n) = count_err(slices.iter().map(|s| &s.1));
            let ok: Vec<_> = slices.iter().filter_map(|(_, s)| s.as_ref().ok()).collect();
            let mut periods = serde_json::Map::new();
            for s in &ok {
                let k = s
                    .period
                    .map_or_else(|| "none".to_string(), |p| p.to_string());
                let c = periods.entry(k).or_insert(json!(0));
                *c = json!(c.as_u64().unwrap_or(0) + 1);
            }
            json!({
                "kind": "bifurcation",
                "frequency": frequency,
                "bias": bias,
                "largest_lyapunov": ok.iter().map(|s| s.lyapunov).fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x)))),
                "periods": periods,
                "amplitudes": failed(bad, n),
            })
        }
        Outcome::Envelope {
            bias,
            static_failure,
            points,
        } => {
            let (bad, n) = count_err(points.iter().map(|p| &p.1));
            let lowest = points
                .iter()
                .filter_map(|(_, p)| p.as_ref().ok())
                .min_by(|a, b| a.amplitude_limit.total_cmp(&b.amplitude_limit));
            let mut limits = serde_json::Map::new();
            for (_, p) in points {
                let k = p.as_ref().map_or_else(|e| e.label(), |p| p.limit.name());
                let c = limits.entry(k).or_insert(json!(0));
                *c = json!(c.as_u64().unwrap_or(0) + 1);
            }
            json!({
                "kind": "envelope",
                "bias": bias,
                "static_failure_voltage": static_failure,
                "lowest": lowest.map(|p| json!({
                    "frequency": p.frequency, "amplitude_limit": p.amplitude_limit,
                    "limit": p.limit.name(), "stroke": p.stroke })),
                "limits": limits,
                "points": failed(bad, n),
            })
        }
        Outcome::Branch {
            bias,
            amplitude,
            frequency,
            branch,
            resonance,
        } => {
            let unstable = branch
                .points
                .iter()
                .filter(|(p, _)| !p.orbit.stable)
                .count();
            let crossing = branch.points.iter().filter(|(_, f)| f.is_some()).count();
            json!({
                "kind": "branch",
                "parameter": branch.parameter,
                "bias": bias,
                "amplitude": amplitude,
                "frequency": frequency,
                "points": branch.points.len(),
                "unstable_points": unstable,
                "points_crossing_a_limit": crossing,
                "special": branch.special.iter().map(|s| json!({
                    "kind": s.kind.name(), "parameter": s.parameter, "amplitude": s.amplitude })).collect::<Vec<_>>(),
                "resonance": resonance,
                "end": branch.end,
            })
        }
        Outcome::NaturalFrequency { points } => {
            let (bad, n) = count_err(points.iter().map(|p| &p.1));
            json!({
                "kind": "natural-frequency",
                "at": points.iter().filter_map(|(b, p)| p.as_ref().ok().map(|p| json!({"bias": b, "frequency": p.frequency}))).collect::<Vec<_>>(),
                "points": failed(bad, n),
            })
        }
    }
}

fn failure_json(f: &Answer<dea_analysis::failure::Failure>) -> Value {
    match f {
        Ok(f) => {
            json!({ "mode": f.mode.name(), "voltage": f.voltage, "displacement": f.displacement })
        }
        Err(e) => json!({ "error": e.to_string() }),
    }
}

/// The key numbers of a viscoelastic study.
fn viscous_summary(v: &crate::engine::ViscousOutcome) -> Value {
    use crate::engine::ViscousOutcome as V;
    match v {
        V::Creep {
            creep,
            instantaneous_failure,
            relaxed_failure,
            ..
        } => json!({
            "kind": "creep",
            "voltage": creep.voltage,
            "instantaneous_position": creep.instantaneous,
            "relaxed_position": creep.relaxed,
            "final_position": creep.run.trajectory.position.last(),
            "instantaneous_failure": failure_json(instantaneous_failure),
            "relaxed_failure": failure_json(relaxed_failure),
        }),
        V::Modes(points) => {
            let (bad, n) = count_err(points.iter().map(|p| &p.1));
            json!({
                "kind": "modes",
                "at_first_bias": points.first().and_then(|p| p.1.as_ref().ok()).map(|m| json!({
                    "bias": m.bias, "frequency": m.frequency, "damping_ratio": m.damping_ratio,
                    "overdamped": m.overdamped })),
                "points": failed(bad, n),
            })
        }
        V::Stiffness { bias, points } => {
            let peak = points
                .iter()
                .max_by(|a, b| a.equivalent_damping.total_cmp(&b.equivalent_damping));
            json!({
                "kind": "dynamic-stiffness",
                "bias": bias,
                "largest_equivalent_damping": peak.map(|p| json!({
                    "frequency": p.frequency, "equivalent_damping": p.equivalent_damping })),
            })
        }
        V::Response {
            method,
            bias,
            amplitude,
            points,
        } => {
            let (bad, n) = count_err(points.iter().map(|p| &p.1));
            let best = points
                .iter()
                .filter_map(|(f, o)| o.as_ref().ok().map(|o| (*f, o.amplitude)))
                .max_by(|a, b| a.1.total_cmp(&b.1));
            json!({
                "kind": "frequency-response",
                "method": method.label(),
                "bias": bias,
                "amplitude": amplitude,
                "largest_amplitude": best.map(|(f, a)| json!({ "frequency": f, "amplitude": a })),
                "points": failed(bad, n),
            })
        }
    }
}
