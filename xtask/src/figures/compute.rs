//! Computing: every number of the paper's figures, by running the studies of the shipped
//! scene (`scenes/paper.toml`) through the scene engine that `dea run` uses, and taking out the
//! typed results each figure draws. No table, chart or prose here.

use dea_analysis::envelope::EnvelopePoint;
use dea_analysis::failure::Failure;
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::SineForcing;
use dea_analysis::maps::Grid;
use dea_analysis::poincare::PoincareSection;
use dea_analysis::response::FrequencyResponse;
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::spectrum::SweptResponse;
use dea_dynamics::{Damping, PolynomialFit, Trajectory};
use dea_scene::engine::{self, Answer, Outcome, ResponseCurve, TransientRun};
use dea_scene::study::static_curve::ConeCurve;
use dea_scene::study::{Data, StudyKind};
use dea_scene::study::{
    DesignMapOutcome, EnvelopeOutcome, FrequencyResponseOutcome, IdentifyDampingOutcome,
    NaturalFrequencyOutcome, ResonanceStudyOutcome, StaticCurveOutcome, SweptSineOutcome,
    TransientOutcome,
};
use dea_scene::{Scene, Study};

use super::FigureError;

type R<T> = Result<T, FigureError>;

/// The shipped scene of the paper's actuator, whose studies make every figure.
pub fn paper_scene() -> R<Scene> {
    let path = crate::root().join("scenes").join("paper.toml");
    Scene::read(&path).map_err(|e| FigureError::Scene {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Runs the study `name` of the scene.
fn run(scene: &Scene, name: &str) -> R<Outcome> {
    run_study(scene, scene.study(name).map_err(scene_error)?)
}

fn run_study(scene: &Scene, study: &Study) -> R<Outcome> {
    let plan = engine::prepare(scene, study).map_err(scene_error)?;
    Ok(plan
        .run(&|_| {})
        .map_err(|e| FigureError::Study(e.to_string()))?
        .outcome)
}

fn scene_error(e: impl std::fmt::Display) -> FigureError {
    FigureError::Scene {
        path: "scenes/paper.toml".into(),
        message: e.to_string(),
    }
}

fn wrong(name: &'static str) -> FigureError {
    FigureError::Missing(name)
}

/// Fig. 3b: the static curve (V, m), the displacement at 3, 6 and 10 kV, and the failure.
pub struct StaticCurve {
    pub points: Vec<(f64, f64)>,
    pub at: [(f64, Answer<f64>); 3],
    pub failure: Failure,
}

pub fn fig3b(scene: &Scene) -> R<StaticCurve> {
    let Outcome::StaticCurve(StaticCurveOutcome::Cone(ConeCurve {
        points, failure, ..
    })) = run(scene, "fig3b")?
    else {
        return Err(wrong("the static curve of study fig3b"));
    };
    let at = |v: f64| -> (f64, Answer<f64>) {
        let d = points
            .iter()
            .find(|p| p.0.total_cmp(&v).is_eq())
            .map_or_else(
                || Err(off_grid()),
                |p| p.1.as_ref().map(|e| e.displacement).map_err(Clone::clone),
            );
        (v, d)
    };
    Ok(StaticCurve {
        at: [at(3e3), at(6e3), at(1e4)],
        points: points
            .iter()
            .map(|(v, e)| {
                Ok((
                    *v,
                    e.as_ref()
                        .map_err(|e| FigureError::Point(e.clone()))?
                        .displacement,
                ))
            })
            .collect::<R<_>>()?,
        failure: failure.map_err(FigureError::Point)?.first,
    })
}

fn off_grid() -> dea_scene::engine::PointError {
    dea_scene::engine::PointError::Design(dea_scene::SceneError::Parse(
        "the voltage is not on the study's grid".into(),
    ))
}

/// Fig. 4: the displacement (m) at `voltage` over (B, L0) and over the pre-stretches.
pub struct DisplacementMaps {
    pub voltage: f64,
    pub frame_support: Grid<Answer<f64>>,
    pub prestretch: Grid<Answer<f64>>,
}

fn displacement_map(scene: &Scene, name: &'static str) -> R<(f64, Grid<Answer<f64>>)> {
    let Outcome::DesignMap(DesignMapOutcome { voltage, map }) = run(scene, name)? else {
        return Err(wrong("a design map of Fig. 4"));
    };
    Ok((
        voltage,
        map.grid
            .map(|c| c.as_ref().map(|e| e.displacement).map_err(Clone::clone)),
    ))
}

pub fn fig4(scene: &Scene) -> R<DisplacementMaps> {
    let (voltage, frame_support) = displacement_map(scene, "fig4a")?;
    let (_, prestretch) = displacement_map(scene, "fig4b")?;
    Ok(DisplacementMaps {
        voltage,
        frame_support,
        prestretch,
    })
}

/// Fig. 5: the first failure over (B, L0) and over the pre-stretches.
pub struct FailureMaps {
    pub frame_support: Grid<Answer<Failure>>,
    pub prestretch: Grid<Answer<Failure>>,
}

fn failure_map(scene: &Scene, name: &'static str) -> R<Grid<Answer<Failure>>> {
    let Outcome::FailureMap(map) = run(scene, name)? else {
        return Err(wrong("a failure map of Fig. 5"));
    };
    Ok(map.grid)
}

pub fn fig5(scene: &Scene) -> R<FailureMaps> {
    Ok(FailureMaps {
        frame_support: failure_map(scene, "fig5-frame-support")?,
        prestretch: failure_map(scene, "fig5-prestretch")?,
    })
}

/// Fig. 6: the transient from rest with its Poincaré section and fixed point, and one period
/// of the limit cycle sampled 200 times.
pub struct Transient {
    pub reference_position: f64,
    pub forcing: SineForcing,
    pub section: PoincareSection,
    pub cycle: Trajectory,
}

pub fn fig6(scene: &Scene) -> R<Transient> {
    let Outcome::Transient(TransientOutcome {
        reference_position,
        bias,
        amplitude,
        frequency: Some(frequency),
        run: TransientRun::Periodic { section, cycle },
        ..
    }) = run(scene, "fig6")?
    else {
        return Err(wrong("the sine transient of study fig6"));
    };
    Ok(Transient {
        reference_position,
        forcing: SineForcing::new(Sine {
            bias,
            amplitude,
            frequency,
        })?,
        section: *section,
        cycle,
    })
}

/// Fig. 7: the damping law and its identification round trip, the frequency responses with
/// Eq. 12 and with the constant ζ, and the swept sine with its spectrum.
pub struct Resonance {
    pub law: Damping,
    pub identified_at: Vec<f64>,
    pub identified: Vec<f64>,
    pub fit: PolynomialFit,
    pub eq12: FrequencyResponse,
    pub constant: FrequencyResponse,
    pub sweep: SweptResponse,
    pub reference_position: f64,
    pub natural_frequency: f64,
}

/// The frequencies of the identification round trip of Fig. 7a.
const IDENTIFIED_AT: [f64; 5] = [21.0, 22.5, 23.5, 24.5, 26.0];

/// The model's own steady amplitudes (m) at [`IDENTIFIED_AT`] under Eq. 12, each computed
/// with ζ held at Eq. 12's value there: the "measurements" of the round trip (the paper's are
/// not published). `cargo xtask reproduce-figures` writes them as
/// `scenes/paper-amplitudes.csv`, the data file of the scene's `fig7a` study.
pub fn synthetic_amplitudes(scene: &Scene) -> R<Vec<[f64; 2]>> {
    let model = scene.model().map_err(scene_error)?;
    let law = Damping::paper_eq12();
    let shooting = ShootingOptions::default();
    IDENTIFIED_AT
        .iter()
        .map(|&f| {
            let m = model.with_damping(Damping::Constant(law.at_frequency(f)))?;
            let forcing = SineForcing::new(Sine {
                bias: 0.0,
                amplitude: 2e3,
                frequency: f,
            })?;
            Ok([f, periodic_orbit(&m, &forcing, None, &shooting)?.amplitude])
        })
        .collect()
}

/// A whole frequency response (every point with an answer).
fn whole(c: ResponseCurve) -> R<FrequencyResponse> {
    Ok(FrequencyResponse {
        points: c
            .points
            .into_iter()
            .map(|(_, p)| p.map_err(FigureError::Point))
            .collect::<R<_>>()?,
        failures: Vec::new(),
        resonance: c.resonance.ok_or(FigureError::Missing("a resonance"))?,
        stats: c.stats,
    })
}

fn response(scene: &Scene, name: &str) -> R<FrequencyResponse> {
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Elastic(c)) = run(scene, name)? else {
        return Err(wrong("a frequency response of Fig. 7b"));
    };
    whole(c)
}

pub fn fig7(scene: &Scene) -> R<Resonance> {
    // The round trip runs the scene's fig7a study on amplitudes computed here and now, so the
    // figure never depends on a file this command writes.
    let mut study = scene.study("fig7a").map_err(scene_error)?.clone();
    let data = synthetic_amplitudes(scene)?;
    if let StudyKind::IdentifyDamping(dea_scene::study::identify_damping::IdentifyDamping {
        data: d,
        ..
    }) = &mut study.kind
    {
        *d = Data::Points(data.clone());
    }
    let Outcome::IdentifyDamping(IdentifyDampingOutcome { damping, fit, .. }) =
        run_study(scene, &study)?
    else {
        return Err(wrong("the identification of study fig7a"));
    };
    let Outcome::SweptSine(SweptSineOutcome {
        result,
        reference_position,
        ..
    }) = run(scene, "fig7cd")?
    else {
        return Err(wrong("the swept sine of study fig7cd"));
    };
    let Outcome::NaturalFrequency(NaturalFrequencyOutcome { points }) =
        run(scene, "natural-frequency")?
    else {
        return Err(wrong("the natural frequency"));
    };
    let natural = points
        .first()
        .ok_or(FigureError::Missing("the natural frequency at 0 V"))?
        .1
        .as_ref()
        .map_err(|e| FigureError::Point(e.clone()))?
        .frequency;
    Ok(Resonance {
        law: Damping::paper_eq12(),
        identified_at: data.iter().map(|p| p[0]).collect(),
        identified: damping
            .into_iter()
            .map(|z| z.map_err(FigureError::Point))
            .collect::<R<_>>()?,
        fit: fit.map_err(FigureError::Point)?,
        eq12: response(scene, "fig7b-eq12")?,
        constant: response(scene, "fig7b-constant")?,
        sweep: *result,
        reference_position,
        natural_frequency: natural,
    })
}

/// One parameter study of Fig. 8: the frequency response at each value of a parameter, the
/// values in the figure's unit.
pub struct Study8 {
    pub id: &'static str,
    pub name: &'static str,
    pub unit: &'static str,
    pub values: Vec<f64>,
    pub responses: Vec<FrequencyResponse>,
}

pub fn fig8(scene: &Scene) -> R<Vec<Study8>> {
    let one = |id: &'static str, name, unit, factor: f64| -> R<Study8> {
        let Outcome::ResonanceStudy(ResonanceStudyOutcome { curves, .. }) =
            run(scene, &format!("fig{id}"))?
        else {
            return Err(wrong("a resonance study of Fig. 8"));
        };
        let mut values = Vec::new();
        let mut responses = Vec::new();
        for (v, c) in curves {
            // A label in the figure's unit (mm), free of the conversion's last-digit noise.
            values.push((v * factor * 1e9).round() / 1e9);
            responses.push(whole(c.map_err(FigureError::Point)?)?);
        }
        Ok(Study8 {
            id,
            name,
            unit,
            values,
            responses,
        })
    };
    Ok(vec![
        one("8a", "Φdc", "V", 1.0)?,
        one("8b", "L0", "mm", 1e3)?,
        one("8c", "B", "mm", 1e3)?,
        one("8d", "λa(p)", "", 1.0)?,
    ])
}

/// Beyond the paper: the safe operating envelope under the constant ζ of Fig. 6 and under
/// Eq. 12, with the static failure voltage that bounds it.
pub struct Envelopes {
    pub static_failure: f64,
    pub constant: Vec<EnvelopePoint>,
    pub eq12: Vec<EnvelopePoint>,
}

fn envelope_of(scene: &Scene, name: &str) -> R<(f64, Vec<EnvelopePoint>)> {
    let Outcome::Envelope(EnvelopeOutcome {
        static_failure,
        points,
        ..
    }) = run(scene, name)?
    else {
        return Err(wrong("an envelope study"));
    };
    let points = points
        .into_iter()
        .map(|(_, p)| p.map_err(FigureError::Point))
        .collect::<R<_>>()?;
    Ok((static_failure, points))
}

pub fn envelopes(scene: &Scene) -> R<Envelopes> {
    let (static_failure, constant) = envelope_of(scene, "envelope")?;
    let (_, eq12) = envelope_of(scene, "envelope-eq12")?;
    Ok(Envelopes {
        static_failure,
        constant,
        eq12,
    })
}
