//! Computing: every number of the paper's figures, from the shipped scene, as typed data. No
//! table, chart or prose here.

use dea_analysis::AnalysisError;
use dea_analysis::failure::{Failure, FailureOptions, failure};
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::identify::{IdentifyOptions, identify_damping};
use dea_analysis::linear::natural_frequency;
use dea_analysis::maps::{Grid, frame_support_grid, map_designs, prestretch_grid};
use dea_analysis::poincare::{PoincareOptions, PoincareSection, poincare_section};
use dea_analysis::response::{
    FrequencyResponse, ResponseOptions, frequency_response, frequency_responses,
};
use dea_analysis::shooting::{ShootingOptions, periodic_orbit};
use dea_analysis::spectrum::{Sweep, SweepOptions, SweptResponse, swept_sine};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::{
    Actuator, Damping, Model, PolynomialFit, Sampling, SimulationOptions, Trajectory,
    fit_polynomial, simulate,
};
use dea_geometry::{Geometry, GeometryParameters};
use dea_material::Material;
use rayon::prelude::*;

use super::FigureError;

type R<T> = Result<T, FigureError>;

/// The shipped scene of the paper's actuator; every figure starts from it.
fn paper_scene() -> R<dea_cli::Scene> {
    let path = crate::root().join("scenes").join("paper.toml");
    dea_cli::read_scene(&path).map_err(|e| FigureError::Scene {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

fn scene_error(e: impl std::fmt::Display) -> FigureError {
    FigureError::Scene {
        path: "scenes/paper.toml".into(),
        message: e.to_string(),
    }
}

pub fn paper_model() -> R<Model> {
    paper_scene()?.model().map_err(scene_error)
}

/// The scene's geometry and material.
fn paper_parts() -> R<(Geometry, Material)> {
    let s = paper_scene()?;
    Ok((
        s.geometry().map_err(scene_error)?,
        s.material().map_err(scene_error)?,
    ))
}

fn displacement_at(a: &Actuator, phi: f64) -> Result<f64, AnalysisError> {
    Ok(equilibrium(a, phi, &EquilibriumOptions::default())?.displacement)
}

/// Fig. 3b: the static curve (V, m), the displacement at 3, 6 and 10 kV, and the failure.
pub struct StaticCurve {
    pub points: Vec<(f64, f64)>,
    pub at: [(f64, Result<f64, AnalysisError>); 3],
    pub failure: Failure,
}

pub fn fig3b() -> R<StaticCurve> {
    let a = paper_model()?.actuator().to_owned();
    let points = (0..=100)
        .map(|i| {
            let phi = 100.0 * f64::from(i);
            Ok((phi, displacement_at(&a, phi)?))
        })
        .collect::<Result<_, AnalysisError>>()?;
    Ok(StaticCurve {
        points,
        at: [3e3, 6e3, 1e4].map(|v| (v, displacement_at(&a, v))),
        failure: failure(&a, &FailureOptions::default())?,
    })
}

/// Fig. 4: the displacement (m) at `voltage` over (B, L0) and over the pre-stretches.
pub struct DisplacementMaps {
    pub voltage: f64,
    pub frame_support: Grid<Result<f64, AnalysisError>>,
    pub prestretch: Grid<Result<f64, AnalysisError>>,
}

pub fn fig4() -> R<DisplacementMaps> {
    let phi = 3e3;
    let (base, m) = paper_parts()?;
    let b: Vec<f64> = (0..=30).map(|i| 0.020 + 0.001 * f64::from(i)).collect();
    let l: Vec<f64> = [20.0, 24.0, 28.0, 32.0, 36.0, 40.0]
        .iter()
        .map(|x| x * 1e-3)
        .collect();
    let la: Vec<f64> = (0..=20).map(|i| 1.0 + 0.1 * f64::from(i)).collect();
    let lp = [1.0, 1.5, 2.0, 2.5, 3.0];
    let at = |a: &Actuator| displacement_at(a, phi);
    Ok(DisplacementMaps {
        voltage: phi,
        frame_support: map_designs(&frame_support_grid(&base, &b, &l), &m, at),
        prestretch: map_designs(&prestretch_grid(&base, &la, &lp), &m, at),
    })
}

/// Fig. 5: the first failure over (B, L0) and over the pre-stretches.
pub struct FailureMaps {
    pub frame_support: Grid<Result<Failure, AnalysisError>>,
    pub prestretch: Grid<Result<Failure, AnalysisError>>,
}

pub fn fig5() -> R<FailureMaps> {
    let (base, m) = paper_parts()?;
    let opts = FailureOptions::default();
    let b: Vec<f64> = (0..=6).map(|i| 0.020 + 0.005 * f64::from(i)).collect();
    let l: Vec<f64> = (0..=10).map(|i| 0.020 + 0.002 * f64::from(i)).collect();
    let pre: Vec<f64> = (0..=8).map(|i| 1.0 + 0.25 * f64::from(i)).collect();
    let first = |a: &Actuator| failure(a, &opts);
    Ok(FailureMaps {
        frame_support: map_designs(&frame_support_grid(&base, &b, &l), &m, first),
        prestretch: map_designs(&prestretch_grid(&base, &pre, &pre), &m, first),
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

pub fn fig6() -> R<Transient> {
    let model = paper_model()?;
    let forcing = SineForcing::new(0.0, 2e3, 24.1)?;
    // 48 forcing periods of 1/(2f), about 1 s, at 1 kHz-like density (20 samples a period).
    let section = poincare_section(
        &model,
        &forcing,
        &PoincareOptions {
            periods: 48,
            samples_per_period: 20,
            ..PoincareOptions::default()
        },
    )?;
    let o = &section.orbit;
    let cycle = simulate(
        &model,
        &forcing.to_drive(),
        &Sampling::Times((0..=200).map(|i| o.period * f64::from(i) / 200.0).collect()),
        &SimulationOptions {
            initial: Some(o.start),
            solver: ShootingOptions::default().solver,
            ..SimulationOptions::default()
        },
    )?;
    Ok(Transient {
        reference_position: model.actuator().reference_position(),
        forcing,
        section,
        cycle,
    })
}

/// Fig. 7: the damping law and its identification round trip, the frequency responses with
/// Eq. 12 and with the constant ζ, and the swept sine with its spectrum.
pub struct Resonance {
    pub law: Damping,
    pub identified_at: [f64; 5],
    pub identified: Vec<f64>,
    pub fit: PolynomialFit,
    pub eq12: FrequencyResponse,
    pub constant: FrequencyResponse,
    pub sweep: SweptResponse,
    pub reference_position: f64,
    pub natural_frequency: f64,
}

pub fn fig7() -> R<Resonance> {
    let paper = paper_model()?;
    let law = Damping::paper_eq12();
    let model = paper.with_damping(law.clone())?;
    // The identification step run on the model's own amplitudes at five frequencies (a round
    // trip: the paper's measured amplitudes are not published).
    let identified_at = [21.0, 22.5, 23.5, 24.5, 26.0];
    let shooting = ShootingOptions::default();
    let identify = IdentifyOptions {
        shooting,
        ..IdentifyOptions::default()
    };
    let mut identified = Vec::new();
    for &f in &identified_at {
        let m = model.with_damping(Damping::Constant(law.at_frequency(f)))?;
        let forcing = SineForcing::new(0.0, 2e3, f)?;
        let amp = periodic_orbit(&m, &forcing, None, &shooting)?.amplitude;
        identified.push(identify_damping(&model, &forcing, amp, &identify)?);
    }
    let fit = fit_polynomial(&identified_at, &identified, 2)?;
    let freqs: Vec<f64> = (0..=80).map(|i| 15.0 + 0.25 * f64::from(i)).collect();
    let drive = SineDrive::new(0.0, 2e3)?;
    let models = [model.clone(), paper.clone()];
    let mut rs =
        frequency_responses(&models, &drive, &freqs, &ResponseOptions::default()).into_iter();
    let (Some(eq12), Some(constant)) = (rs.next(), rs.next()) else {
        return Err(FigureError::Missing("a frequency response of Fig. 7b"));
    };
    let sweep = swept_sine(
        &model,
        &Sweep::paper(0.0, 2e3)?,
        &SweepOptions {
            duration: 50.0,
            sample_rate: 1e3,
            simulation: SimulationOptions::default(),
        },
    )?;
    Ok(Resonance {
        law,
        identified_at,
        identified,
        fit,
        eq12: eq12?,
        constant: constant?,
        sweep,
        reference_position: model.actuator().reference_position(),
        natural_frequency: natural_frequency(&paper.oscillator(), 0.0)?.frequency,
    })
}

/// One parameter study of Fig. 8: the frequency response at each value of a parameter.
pub struct Study {
    pub id: &'static str,
    pub name: &'static str,
    pub unit: &'static str,
    pub values: Vec<f64>,
    pub responses: Vec<FrequencyResponse>,
}

/// Frequency responses of several models (each with its bias), in parallel; each grid is
/// centred on half the model's natural frequency (the 2f resonance), ± 20 %.
fn responses(models: &[Model], bias: &[f64]) -> R<Vec<FrequencyResponse>> {
    let opts = ResponseOptions::default();
    models
        .par_iter()
        .zip(bias.par_iter())
        .map(|(m, &b)| {
            let centre = 0.5 * natural_frequency(&m.oscillator(), b)?.frequency;
            let f: Vec<f64> = (0..=40)
                .map(|i| centre * (0.8 + 0.01 * f64::from(i)))
                .collect();
            Ok(frequency_response(m, &SineDrive::new(b, 2e3)?, &f, &opts)?)
        })
        .collect()
}

pub fn fig8() -> R<Vec<Study>> {
    let base = paper_model()?.with_damping(Damping::paper_eq12())?;
    let (g, material) = paper_parts()?;
    let model_of = |edit: &dyn Fn(&mut GeometryParameters)| -> R<Model> {
        let mut p: GeometryParameters = g.into();
        edit(&mut p);
        let a = Actuator::new(Geometry::new(p)?, material)?;
        Ok(Model::new(a, base.mass(), Damping::paper_eq12())?)
    };
    let study = |id, name, unit, values: &[f64], models: Vec<Model>, bias: &[f64]| -> R<Study> {
        Ok(Study {
            id,
            name,
            unit,
            values: values.to_vec(),
            responses: responses(&models, bias)?,
        })
    };
    let biases = [0.0, 500.0, 1000.0, 1500.0, 2000.0];
    let a = study("8a", "Φdc", "V", &biases, vec![base.clone(); 5], &biases)?;
    let l0 = [24.0, 26.0, 28.0, 30.0, 32.0];
    let models = l0
        .iter()
        .map(|&l| model_of(&|p| p.support_length = l * 1e-3))
        .collect::<R<_>>()?;
    let b = study("8b", "L0", "mm", &l0, models, &[0.0; 5])?;
    let bb = [30.0, 32.5, 35.0, 37.5, 40.0];
    let models = bb
        .iter()
        .map(|&x| model_of(&|p| p.frame_radius = x * 1e-3))
        .collect::<R<_>>()?;
    let c = study("8c", "B", "mm", &bb, models, &[0.0; 5])?;
    let la = [1.3, 1.4, 1.5, 1.6, 1.7];
    let models = la
        .iter()
        .map(|&x| model_of(&|p| p.active_prestretch = x))
        .collect::<R<_>>()?;
    let d = study("8d", "λa(p)", "", &la, models, &[0.0; 5])?;
    Ok(vec![a, b, c, d])
}
