//! Each study kind, run through the engine on the paper's scene, gives exactly the numbers of
//! the direct library call (one engine, no second implementation).

// Exact equality is the point: the engine and the direct call are one computation.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::expect_used,
    clippy::float_cmp,
    missing_docs
)]

use dea_analysis::failure::{FailureOptions, failure};
use dea_analysis::forcing::Sine;
use dea_analysis::forcing::{SineDrive, SineForcing};
use dea_analysis::identify::{IdentifyOptions, identify_damping};
use dea_analysis::linear::natural_frequency;
use dea_analysis::poincare::{PoincareOptions, poincare_section};
use dea_analysis::response::{ResponseOptions, frequency_response};
use dea_analysis::spectrum::SweepParameters;
use dea_analysis::spectrum::{Sweep, SweepOptions, swept_sine};
use dea_analysis::statics::{EquilibriumOptions, equilibrium};
use dea_dynamics::SineVoltages;
use dea_dynamics::{Actuator, Damping, Model, SimulationOptions, fit_polynomial};
use dea_geometry::{Geometry, GeometryParameters};
use dea_material::Material;
use dea_scene::engine::{Outcome, TransientRun, prepare};
use dea_scene::study::static_curve::ConeCurve;
use dea_scene::study::{
    BifurcationOutcome, DesignMapOutcome, EnvelopeOutcome, FrequencyResponseOutcome,
    IdentifyDampingOutcome, NaturalFrequencyOutcome, ParameterStudyOutcome, ResonanceStudyOutcome,
    StaticCurveOutcome, SweptSineOutcome, TransientOutcome,
};
use dea_scene::{Scene, SceneError};

pub(crate) const DESIGN: &str = r#"
[actuator]
block_radius = 0.015
frame_radius = 0.035
support_length = 0.028
thickness = 0.224e-3
active_prestretch = 1.5
passive_prestretch = 1.5
mass = 0.01516
[material]
preset = "oppo-band-8003"
[damping]
coefficient = 0.181
[drive]
amplitude = 2000.0
"#;

/// The outcome of the scene's one study, written after the design.
fn outcome(study: &str) -> Outcome {
    let scene = Scene::from_toml(&format!("{DESIGN}\n[[study]]\nname = \"s\"\n{study}")).unwrap();
    prepare(&scene, &scene.studies[0])
        .unwrap()
        .run(&|_| {})
        .unwrap()
        .outcome
}

fn paper() -> Actuator {
    Actuator::paper()
}

fn model() -> Model {
    Model::paper()
}

fn design(edit: impl Fn(&mut GeometryParameters)) -> Actuator {
    let mut p: GeometryParameters = Geometry::paper().into();
    edit(&mut p);
    Actuator::new(Geometry::new(p).unwrap(), Material::oppo_band_8003()).unwrap()
}

#[test]
fn static_curve_is_the_library_equilibrium_and_failure() {
    let Outcome::StaticCurve(StaticCurveOutcome::Cone(ConeCurve {
        points, failure: f, ..
    })) = outcome("kind = \"static-curve\"\nvoltages = [0.0, 2500.0, 7000.0, 20000.0]")
    else {
        panic!("kind")
    };
    let a = paper();
    assert_eq!(points.len(), 4);
    for (v, e) in &points {
        match equilibrium(&a, *v, &EquilibriumOptions::default()) {
            Ok(direct) => assert_eq!(e.as_ref().unwrap(), &direct),
            // Past failure: the point says so with the library's own error, and the study
            // completes.
            Err(direct) => assert_eq!(
                e.as_ref().unwrap_err().to_string(),
                direct.to_string(),
                "at {v} V"
            ),
        }
    }
    let f = f.unwrap();
    assert_eq!(f.first, failure(&a, &FailureOptions::default()).unwrap());
    assert_eq!(
        f,
        dea_analysis::failure::failure_report(
            &dea_analysis::failure::ActuatorPath(&a),
            &FailureOptions::default()
        )
        .unwrap()
    );
}

#[test]
fn maps_are_the_library_calls_cell_by_cell() {
    let Outcome::DesignMap(DesignMapOutcome { map, .. }) = outcome(
        "kind = \"design-map\"\nvoltage = 3000.0\n\
         x = { key = \"actuator.frame_radius\", values = [0.01, 0.03, 0.045] }\n\
         y = { key = \"actuator.support_length\", values = \"0.02:0.03:2\" }",
    ) else {
        panic!("kind")
    };
    for ((i, j), cell) in map.grid.iter() {
        let (b, l) = (map.grid.rows()[i], map.grid.columns()[j]);
        if b < 0.015 {
            // The frame inside the block is an invalid design in its cell.
            assert!(matches!(
                cell,
                Err(dea_scene::engine::PointError::Design(_))
            ));
            continue;
        }
        let a = design(|p| {
            p.frame_radius = b;
            p.support_length = l;
        });
        let direct = equilibrium(&a, 3000.0, &EquilibriumOptions::default()).unwrap();
        assert_eq!(cell.as_ref().unwrap(), &direct);
    }
    let Outcome::FailureMap(map) = outcome(
        "kind = \"failure-map\"\n\
         x = { key = \"actuator.active_prestretch\", values = \"1:3:3\" }\n\
         y = { key = \"material.shear_modulus\", values = [3e5, 6.2e5] }",
    ) else {
        panic!("kind")
    };
    for ((i, j), cell) in map.grid.iter() {
        let la = map.grid.rows()[i];
        let mu = map.grid.columns()[j];
        let g = Geometry::new(GeometryParameters {
            active_prestretch: la,
            ..Geometry::paper().into()
        })
        .unwrap();
        let m = Material::new(
            dea_material::ElasticModel::Gent(dea_material::Gent::new(mu, 538.0).unwrap()),
            2.7,
            dea_material::BreakdownLaw::new(97e6, 0.52).unwrap(),
        )
        .unwrap();
        let direct = failure(&Actuator::new(g, m).unwrap(), &FailureOptions::default()).unwrap();
        assert_eq!(cell.as_ref().unwrap(), &direct);
    }
}

#[test]
fn parameter_study_and_natural_frequency_are_the_library_calls() {
    let Outcome::ParameterStudy(ParameterStudyOutcome { points, .. }) = outcome(
        "kind = \"parameter-study\"\nparameter = \"actuator.thickness\"\nvalues = [1e-4, 3e-4]\n\
         voltage = 2000.0\nreport = [\"displacement\", \"failure\", \"natural-frequency\"]",
    ) else {
        panic!("kind")
    };
    for (h, p) in &points {
        let a = design(|p| p.thickness = *h);
        let p = p.as_ref().unwrap();
        assert_eq!(p.reference_position, a.reference_position());
        let e = equilibrium(&a, 2000.0, &EquilibriumOptions::default()).unwrap();
        assert_eq!(p.displacement, Some(e.displacement));
        assert_eq!(
            p.failure,
            Some(failure(&a, &FailureOptions::default()).unwrap())
        );
        let o = dea_dynamics::Oscillator::new(a, 0.01516).unwrap();
        assert_eq!(
            p.natural_frequency,
            Some(natural_frequency(&o, 0.0).unwrap().frequency)
        );
    }
    let Outcome::NaturalFrequency(NaturalFrequencyOutcome { points }) =
        outcome("kind = \"natural-frequency\"\nbiases = \"0:3000:3\"")
    else {
        panic!("kind")
    };
    for (b, n) in &points {
        assert_eq!(
            n.as_ref().unwrap(),
            &natural_frequency(&model().oscillator(), *b).unwrap()
        );
    }
}

#[test]
fn transient_is_the_library_poincare_section() {
    let Outcome::Transient(TransientOutcome { run, .. }) =
        outcome("kind = \"transient\"\nfrequency = 24.1\nperiods = 6\nsamples_per_period = 10")
    else {
        panic!("kind")
    };
    let TransientRun::Periodic { section, cycle } = run else {
        panic!("a sine transient has its section")
    };
    let direct = poincare_section(
        &model(),
        &SineForcing::new(Sine {
            bias: 0.0,
            amplitude: 2e3,
            frequency: 24.1,
        })
        .unwrap(),
        &PoincareOptions {
            periods: 6,
            samples_per_period: 10,
            ..PoincareOptions::default()
        },
    )
    .unwrap();
    assert_eq!(section.transient.position, direct.transient.position);
    assert_eq!(section.section, direct.section);
    assert_eq!(section.orbit.start, direct.orbit.start);
    assert_eq!(cycle.time.len(), 201);
    // The drawn cycle closes on the orbit: it ends where it starts.
    let n = cycle.position.len() - 1;
    assert!((cycle.position[n] - cycle.position[0]).abs() < 1e-9);
    // A duration and a sample rate round to the same whole periods.
    let Outcome::Transient(TransientOutcome { run, .. }) =
        outcome("kind = \"transient\"\nfrequency = 24.1\nduration = 0.125\nsample_rate = 482.0")
    else {
        panic!("kind")
    };
    let TransientRun::Periodic { section: again, .. } = run else {
        panic!("section")
    };
    assert_eq!(again.transient.position, direct.transient.position);
}

#[test]
fn responses_are_the_library_frequency_response() {
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Elastic(c)) =
        outcome("kind = \"frequency-response\"\nfrequencies = \"22:26:9\"")
    else {
        panic!("kind")
    };
    let f: Vec<f64> = (0..9).map(|i| 22.0 + 4.0 * f64::from(i) / 8.0).collect();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2e3,
    })
    .unwrap();
    let direct = frequency_response(&model(), &drive, &f, &ResponseOptions::default()).unwrap();
    let points: Vec<_> = c.points.iter().map(|p| *p.1.as_ref().unwrap()).collect();
    assert_eq!(points, direct.points);
    assert_eq!(c.resonance, Some(direct.resonance));

    let Outcome::ResonanceStudy(ResonanceStudyOutcome { curves, .. }) = outcome(
        "kind = \"resonance-study\"\nparameter = \"drive.bias\"\nvalues = [0.0, 1000.0]\n\
         frequencies = { natural = 0.5, factors = \"0.9:1.1:5\" }",
    ) else {
        panic!("kind")
    };
    for (b, c) in &curves {
        let centre = 0.5
            * natural_frequency(&model().oscillator(), *b)
                .unwrap()
                .frequency;
        let f: Vec<f64> = [0.9, 0.95, 1.0, 1.05, 1.1]
            .iter()
            .map(|k| centre * k)
            .collect();
        let c = c.as_ref().unwrap();
        let got: Vec<f64> = c.points.iter().map(|p| p.0).collect();
        assert_eq!(got.len(), f.len());
        for (a, b) in got.iter().zip(&f) {
            assert!((a / b - 1.0).abs() < 1e-15);
        }
        let direct = frequency_response(
            &model(),
            &SineDrive::new(SineVoltages {
                bias: *b,
                amplitude: 2e3,
            })
            .unwrap(),
            &got,
            &ResponseOptions::default(),
        )
        .unwrap();
        assert_eq!(c.resonance, Some(direct.resonance));
    }
}

#[test]
fn swept_sine_and_identification_are_the_library_calls() {
    let Outcome::SweptSine(SweptSineOutcome { result, .. }) = outcome(
        "kind = \"swept-sine\"\nstart = 20.0\nrate = 2.0\nduration = 3.0\nsample_rate = 500.0",
    ) else {
        panic!("kind")
    };
    let direct = swept_sine(
        &model(),
        &Sweep::new(SweepParameters {
            bias: 0.0,
            amplitude: 2e3,
            start_frequency: 20.0,
            rate: 2.0,
        })
        .unwrap(),
        &SweepOptions {
            duration: 3.0,
            sample_rate: 500.0,
            simulation: SimulationOptions::default(),
        },
    )
    .unwrap();
    assert_eq!(*result, direct);

    // The first amplitude is out of reach at 22 Hz whatever zeta: that point has no answer,
    // and the fit uses the other three.
    let data = [
        [22.0, 2.0e-4],
        [22.5, 2.2e-4],
        [23.5, 8.0e-4],
        [24.5, 2.5e-4],
    ];
    let Outcome::IdentifyDamping(IdentifyDampingOutcome { damping, fit, .. }) = outcome(&format!(
        "kind = \"identify-damping\"\ndegree = 1\ndata = {data:?}"
    )) else {
        panic!("kind")
    };
    let m = model().with_damping(Damping::Constant(0.0)).unwrap();
    let direct: Vec<_> = data
        .iter()
        .map(|&[f, a]| {
            identify_damping(
                &m,
                &SineForcing::new(Sine {
                    bias: 0.0,
                    amplitude: 2e3,
                    frequency: f,
                })
                .unwrap(),
                a,
                &IdentifyOptions::default(),
            )
        })
        .collect();
    assert!(direct[0].is_err() && damping[0].is_err());
    let z: Vec<f64> = direct[1..].iter().map(|z| *z.as_ref().unwrap()).collect();
    let got: Vec<f64> = damping[1..].iter().map(|z| *z.as_ref().unwrap()).collect();
    assert_eq!(got, z);
    let f: Vec<f64> = data[1..].iter().map(|p| p[0]).collect();
    assert_eq!(fit.unwrap(), fit_polynomial(&f, &z, 1).unwrap());
}

/// A scene error, from parsing or from preparing its one study.
fn refusal(study: &str) -> SceneError {
    let scene = match Scene::from_toml(&format!("{DESIGN}\n[[study]]\n{study}")) {
        Ok(s) => s,
        Err(e) => return e,
    };
    prepare(&scene, &scene.studies[0]).expect_err("the study is refused")
}

#[test]
fn bad_studies_name_their_key_path() {
    let cases = [
        ("name = \"a\"\nkind = \"rainbow\"", "study[0].kind"),
        (
            "kind = \"static-curve\"\nvoltages = \"0:1:2\"",
            "study[0].name",
        ),
        (
            "name = \"../x\"\nkind = \"static-curve\"\nvoltages = \"0:1:2\"",
            "study[0].name",
        ),
        (
            "name = \"a\"\nkind = \"static-curve\"\nvoltages = \"0:1\"",
            "study[0].voltages",
        ),
        (
            "name = \"a\"\nkind = \"static-curve\"\nvoltages = \"0:1:0\"",
            "study[0].voltages",
        ),
        (
            "name = \"a\"\nkind = \"static-curve\"\nvoltages = []",
            "study[0].voltages",
        ),
        (
            "name = \"a\"\nkind = \"static-curve\"\nvoltages = \"0:1:2\"\ncolour = 3",
            "colour",
        ),
        (
            "name = \"a\"\nkind = \"failure-map\"\nx = { key = \"actuator.colour\", values = [1.0] }\ny = { key = \"actuator.thickness\", values = [1e-4] }",
            "study[0].x.key",
        ),
        (
            "name = \"a\"\nkind = \"failure-map\"\nx = { key = \"material.preset\", values = [1.0] }\ny = { key = \"actuator.thickness\", values = [1e-4] }",
            "study[0].x.key",
        ),
        (
            "name = \"a\"\nkind = \"failure-map\"\nx = { key = \"actuator.frame_radius\", values = \"0.02:0.05:x\" }\ny = { key = \"actuator.thickness\", values = [1e-4] }",
            "study[0].x.values",
        ),
        (
            "name = \"a\"\nkind = \"failure-map\"\nx = { key = \"actuator.frame_radius\", values = \"0.02:0.05:1001\" }\ny = { key = \"actuator.thickness\", values = \"1e-4:3e-4:1000\" }",
            "study[0].y.values",
        ),
        (
            "name = \"a\"\nkind = \"parameter-study\"\nparameter = \"damping.polynomial[3]\"\nvalues = [1.0]",
            "study[0].parameter",
        ),
        (
            "name = \"a\"\nkind = \"frequency-response\"\nfrequencies = \"30:20:3\"",
            "study[0].frequencies",
        ),
        (
            "name = \"a\"\nkind = \"frequency-response\"\nfrequencies = \"20:30:3\"\nharmonics = 0",
            "study[0].harmonics",
        ),
        (
            "name = \"a\"\nkind = \"transient\"\nfrequency = 24.1\nperiods = 3",
            "study[0].sample_rate",
        ),
        (
            "name = \"a\"\nkind = \"transient\"\nfrequency = -1.0\nperiods = 3\nsamples_per_period = 3",
            "study[0].frequency",
        ),
        (
            "name = \"a\"\nkind = \"identify-damping\"\ndata = \"missing.csv\"",
            "study[0].data",
        ),
        (
            "name = \"a\"\nkind = \"identify-damping\"\ndata = [[2.0, 1e-4], [1.0, 1e-4], [3.0, 1e-4]]",
            "study[0].data[1].frequency",
        ),
        (
            "name = \"a\"\nkind = \"identify-damping\"\ndata = [[2.0, 1e-4]]",
            "study[0].degree",
        ),
        (
            "name = \"a\"\nkind = \"swept-sine\"\nstart = -1.0\nrate = 1.0\nduration = 1.0\nsample_rate = 100.0",
            "study[0].start",
        ),
        (
            "name = \"a\"\nkind = \"static-curve\"\nvoltages = [1.0]\nset = { \"actuator.frame_radius\" = 0.001 }",
            "study[0].set",
        ),
        (
            "name = \"a\"\nkind = \"static-curve\"\nvoltages = [1.0]\nset = { \"actuator.nothing\" = 1.0 }",
            "study[0].set.\"actuator.nothing\"",
        ),
    ];
    for (study, key) in cases {
        let e = refusal(study).to_string();
        assert!(e.contains(key), "{study:?}: {key:?} not in {e:?}");
    }
}

#[test]
fn a_study_that_needs_a_table_the_scene_lacks_names_it() {
    let static_only = DESIGN
        .replace("mass = 0.01516\n", "")
        .replace("[damping]\ncoefficient = 0.181\n", "");
    for (study, key) in [
        (
            "kind = \"transient\"\nfrequency = 24.1\nperiods = 3\nsamples_per_period = 3",
            "actuator.mass",
        ),
        (
            "kind = \"natural-frequency\"\nbiases = [0.0]",
            "actuator.mass",
        ),
        (
            "kind = \"frequency-response\"\nfrequencies = [20.0]",
            "actuator.mass",
        ),
    ] {
        let scene =
            Scene::from_toml(&format!("{static_only}\n[[study]]\nname = \"a\"\n{study}")).unwrap();
        let e = prepare(&scene, &scene.studies[0]).unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
    }
    // Identification needs the mass but no damping law: it is what is identified.
    let no_damping = DESIGN.replace("[damping]\ncoefficient = 0.181\n", "");
    let scene = Scene::from_toml(&format!(
        "{no_damping}\n[[study]]\nname = \"a\"\nkind = \"identify-damping\"\ndegree = 0\ndata = [[23.5, 6e-4]]"
    ))
    .unwrap();
    assert!(prepare(&scene, &scene.studies[0]).is_ok());
}

#[test]
fn a_response_with_frequencies_without_an_orbit_keeps_the_others() {
    // At 6 kV with little damping the block reaches the frame near 23.4 Hz (issue 12's case):
    // that point says so and the curve completes.
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Elastic(c)) = outcome(
        "kind = \"frequency-response\"\namplitude = 6000.0\nfrequencies = [15.0, 23.38, 40.0]\n\
         set = { \"damping.coefficient\" = 0.05 }",
    ) else {
        panic!("kind")
    };
    assert!(
        c.points[0].1.is_ok() && c.points[2].1.is_ok(),
        "{:?}",
        c.points
    );
    assert!(c.points[1].1.is_err());
    let r = c.resonance.unwrap();
    assert!(!r.bracketed);
    let model = model().with_damping(Damping::Constant(0.05)).unwrap();
    let alone = frequency_response(
        &model,
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 6e3,
        })
        .unwrap(),
        &[15.0],
        &ResponseOptions::default(),
    )
    .unwrap();
    assert_eq!(c.points[0].1.as_ref().unwrap(), &alone.points[0]);
}

#[test]
fn envelope_study_is_the_library_envelope() {
    use dea_analysis::envelope::{EnvelopeOptions, envelope};
    let Outcome::Envelope(EnvelopeOutcome {
        points,
        static_failure,
        ..
    }) = outcome("kind = \"envelope\"\nfrequencies = [15.0, 23.0]")
    else {
        panic!("kind")
    };
    let direct = envelope(&model(), 0.0, &[15.0, 23.0], &EnvelopeOptions::default()).unwrap();
    assert_eq!((points.len(), direct.len()), (2, 2));
    for ((_, p), d) in points.iter().zip(&direct) {
        assert_eq!(p.as_ref().unwrap(), d.as_ref().unwrap());
    }
    assert_eq!(
        static_failure,
        failure(&paper(), &FailureOptions::default())
            .unwrap()
            .voltage
    );
}

#[test]
fn bifurcation_study_is_the_library_diagram() {
    use dea_analysis::bifurcation::{BifurcationOptions, bifurcation_diagram};
    let Outcome::Bifurcation(BifurcationOutcome { slices, .. }) = outcome(
        "kind = \"bifurcation\"\nfrequency = 24.1\namplitudes = [1000.0, 3000.0]\npoints = 8",
    ) else {
        panic!("kind")
    };
    let options = BifurcationOptions {
        points: 8,
        ..BifurcationOptions::default()
    };
    let direct = bifurcation_diagram(&model(), 0.0, 24.1, &[1000.0, 3000.0], &options).unwrap();
    assert_eq!((slices.len(), direct.len()), (2, 2));
    for ((_, s), d) in slices.iter().zip(&direct) {
        assert_eq!(s.as_ref().unwrap(), d.as_ref().unwrap());
    }
}

/// `[solver] tolerance`: the frequency-response study is the library's response to that
/// tolerance (each point with its accuracy, the table with its columns), unless the study
/// names a method; a transient study sets rtol and atol from it.
#[test]
fn the_solver_tolerance_reaches_the_studies() {
    let run = |solver: &str, study: &str| {
        let text = format!("{DESIGN}\n[solver]\n{solver}\n[[study]]\nname = \"s\"\n{study}");
        let scene = Scene::from_toml(&text).unwrap();
        prepare(&scene, &scene.studies[0])
            .unwrap()
            .run(&|_| {})
            .unwrap()
    };
    let response = "kind = \"frequency-response\"\nfrequencies = \"22:26:5\"";
    let result = run("tolerance = 1e-7", response);
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Elastic(c)) = &result.outcome else {
        panic!("kind")
    };
    let f: Vec<f64> = (0..5).map(|i| 22.0 + f64::from(i)).collect();
    let options = ResponseOptions {
        method: dea_analysis::response::SteadyMethod::Tolerance(1e-7),
        ..ResponseOptions::default()
    };
    let direct = frequency_response(
        &model(),
        &SineDrive::new(SineVoltages {
            bias: 0.0,
            amplitude: 2e3,
        })
        .unwrap(),
        &f,
        &options,
    )
    .unwrap();
    let points: Vec<_> = c.points.iter().map(|p| *p.1.as_ref().unwrap()).collect();
    assert_eq!(points, direct.points);
    assert!(
        points
            .iter()
            .all(|p| p.accuracy.is_some_and(|a| a.error_estimate <= 1e-7))
    );
    let table = &result.tables()[0];
    assert!(
        table.header.contains(&"error_estimate".to_string()),
        "{:?}",
        table.header
    );
    // A study that names its method keeps it.
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Elastic(c)) =
        run("tolerance = 1e-7", &format!("{response}\nharmonics = 8")).outcome
    else {
        panic!("kind")
    };
    assert!(
        c.points
            .iter()
            .all(|p| p.1.as_ref().unwrap().accuracy.is_none())
    );
    // A transient study: the tolerance's rtol and atol, the same run as those set by hand.
    let transient = "kind = \"transient\"\nfrequency = 24.1\nduration = 0.125\nsample_rate = 482.0";
    let (
        Outcome::Transient(TransientOutcome { run: a, .. }),
        Outcome::Transient(TransientOutcome { run: b, .. }),
    ) = (
        run("tolerance = 1e-7", transient).outcome,
        run(
            &format!("rtol = 5e-8\natol = {}", 0.5 * 1e-7 * 0.028),
            transient,
        )
        .outcome,
    )
    else {
        panic!("kind")
    };
    let (TransientRun::Periodic { section: a, .. }, TransientRun::Periodic { section: b, .. }) =
        (a, b)
    else {
        panic!("section")
    };
    assert_eq!(a.transient.position, b.transient.position);
}

/// A membrane scene's frequency response is the library's response through folds on the
/// membrane's films (their surrogate on the drive's voltages, their static failure), point for
/// point, and its summary names the surrogate.
#[test]
fn a_membrane_frequency_response_is_the_librarys() {
    use dea_analysis::failure::FailureOptions;
    use dea_analysis::films::SteadyMembrane;
    use dea_analysis::forcing::{SineDrive, SineVoltages};
    use dea_analysis::response::ResponseOptions;
    use dea_analysis::traced::response_through_folds;
    use dea_dynamics::membrane::{MembraneActuator, MembraneFilms, MembraneOptions};
    use dea_scene::study::frequency_response::FrequencyResponseOutcome;
    let membrane = DESIGN.replace("[actuator]", "[actuator]\nshape = \"membrane\"");
    let s = Scene::from_toml(&format!(
        "{membrane}\n[[study]]\nname = \"s\"\nkind = \"frequency-response\"\nfrequencies = \"27:31:5\""
    ))
    .unwrap();
    let result = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let summary = result.summary();
    let Outcome::FrequencyResponse(FrequencyResponseOutcome::Elastic(c)) = result.outcome else {
        panic!("kind")
    };
    let direct = MembraneActuator::new(&Geometry::paper(), &Material::oppo_band_8003()).unwrap();
    let films = MembraneFilms::new(direct, 2000.0, 1e-8, MembraneOptions::default()).unwrap();
    let films = SteadyMembrane::new(films, &FailureOptions::default()).unwrap();
    let model = Model::new(films, 0.01516, Damping::Constant(0.181)).unwrap();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 2000.0,
    })
    .unwrap();
    let grid = [27.0, 28.0, 29.0, 30.0, 31.0];
    let r = response_through_folds(
        &model,
        &drive,
        &grid,
        &ResponseOptions::default(),
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(c.points.len(), r.points.len());
    for ((f, p), q) in c.points.iter().zip(&r.points) {
        assert_eq!(*f, q.frequency);
        assert_eq!(p.as_ref().unwrap(), q);
    }
    assert_eq!(c.resonance, Some(r.resonance));
    // 2f resonance of the membrane (59.3 Hz), not the cone's 47.3 Hz.
    assert!(r.resonance.bracketed && r.resonance.frequency > 28.0 && r.resonance.frequency < 31.0);
    assert_eq!(summary["shape"], "membrane");
    assert_eq!(summary["force"]["method"], "surrogate");
}

/// The `branch` study and `dea branch` on a membrane scene: the library's traced branch on the
/// membrane's films (their surrogate on the branch's largest voltage), naming the surrogate.
#[test]
fn a_membrane_branch_is_the_librarys() {
    use dea_analysis::continuation::shooting::DriveParameter;
    use dea_analysis::failure::FailureOptions;
    use dea_analysis::films::SteadyMembrane;
    use dea_analysis::forcing::{SineDrive, SineVoltages};
    use dea_analysis::traced::{TraceOptions, traced_branch};
    use dea_dynamics::membrane::{MembraneActuator, MembraneFilms, MembraneOptions};
    use dea_scene::study::branch::BranchOutcome;
    let membrane = DESIGN.replace("[actuator]", "[actuator]\nshape = \"membrane\"");
    let s = Scene::from_toml(&format!(
        "{membrane}\n[[study]]\nname = \"b\"\nkind = \"branch\"\nparameter = \"amplitude\"\nfrom = 500.0\nto = 2500.0\nfrequency = 29.0"
    ))
    .unwrap();
    let r = prepare(&s, &s.studies[0]).unwrap().run(&|_| {}).unwrap();
    let summary = r.summary();
    let Outcome::Branch(BranchOutcome {
        branch, surrogate, ..
    }) = r.outcome
    else {
        panic!("kind")
    };
    let direct = MembraneActuator::new(&Geometry::paper(), &Material::oppo_band_8003()).unwrap();
    let films = MembraneFilms::new(direct, 2500.0, 1e-8, MembraneOptions::default()).unwrap();
    assert_eq!(surrogate.unwrap().error, films.surrogate().error());
    let films = SteadyMembrane::new(films, &FailureOptions::default()).unwrap();
    let model = Model::new(films, 0.01516, Damping::Constant(0.181)).unwrap();
    let drive = SineDrive::new(SineVoltages {
        bias: 0.0,
        amplitude: 0.0,
    })
    .unwrap();
    let expected = traced_branch(
        &model,
        &drive,
        29.0,
        DriveParameter::Amplitude,
        (500.0, 2500.0),
        &TraceOptions {
            shooting: dea_analysis::shooting::ShootingOptions {
                solver: s.solver().unwrap(),
                ..dea_analysis::shooting::ShootingOptions::default()
            },
            ..TraceOptions::default()
        },
    )
    .unwrap();
    assert!(!branch.points.is_empty());
    assert_eq!(branch.points.len(), expected.points.len());
    for ((p, _), (q, _)) in branch.points.iter().zip(&expected.points) {
        assert_eq!(p.orbit.amplitude, q.orbit.amplitude);
    }
    assert_eq!(summary["shape"], "membrane");
}

/// `dea simulate` and `dea response` on a membrane scene: the library's run on the membrane's
/// films and its response through folds, number for number, each naming its force's surrogate.
#[test]
fn the_membrane_point_questions_are_the_librarys() {
    use dea_analysis::failure::FailureOptions;
    use dea_analysis::films::SteadyMembrane;
    use dea_analysis::forcing::{SineDrive, SineVoltages};
    use dea_analysis::response::ResponseOptions;
    use dea_analysis::shooting::ShootingOptions;
    use dea_analysis::traced::response_through_folds;
    use dea_dynamics::membrane::{MembraneActuator, MembraneFilms, MembraneOptions};
    use dea_scene::ask::questions::{response, simulate};
    let scene = Scene::from_toml(&DESIGN.replace("[actuator]", "[actuator]\nshape = \"membrane\""))
        .unwrap();
    let direct = MembraneActuator::new(&Geometry::paper(), &Material::oppo_band_8003()).unwrap();
    let films = MembraneFilms::new(direct, 2000.0, 1e-8, MembraneOptions::default()).unwrap();
    let sine = Sine {
        bias: 0.0,
        amplitude: 2000.0,
        frequency: 24.1,
    };
    let out = simulate(&scene, sine, 0.2, 200.0, None).unwrap();
    let model = Model::new(films.clone(), 0.01516, Damping::Constant(0.181)).unwrap();
    let run = dea_dynamics::simulate_films(
        &model,
        &SineForcing::new(sine).unwrap().to_drive(),
        &dea_dynamics::Sampling::Rate {
            rate: 200.0,
            duration: 0.2,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    let d0 = dea_dynamics::Films::reference_position(model.films());
    let expected: Vec<f64> = run.position.iter().map(|d| d - d0).collect();
    assert_eq!(out.json["displacement"], serde_json::json!(expected));
    assert_eq!(out.json["shape"], "membrane");
    assert_eq!(out.json["force"]["error"], films.surrogate().error());
    let grid = [28.0, 29.0, 30.0, 31.0];
    let voltages = SineVoltages {
        bias: 0.0,
        amplitude: 2000.0,
    };
    let options = ResponseOptions {
        shooting: ShootingOptions {
            solver: scene.solver().unwrap(),
            ..ShootingOptions::default()
        },
        ..ResponseOptions::default()
    };
    let out = response(&scene, voltages, &grid, options.method).unwrap();
    let films = SteadyMembrane::new(films, &FailureOptions::default()).unwrap();
    let model = Model::new(films, 0.01516, Damping::Constant(0.181)).unwrap();
    let r = response_through_folds(
        &model,
        &SineDrive::new(voltages).unwrap(),
        &grid,
        &options,
        &mut |_, _| {},
    )
    .unwrap();
    let points = out.json["points"].as_array().unwrap();
    assert_eq!(points.len(), grid.len());
    for (p, q) in points.iter().zip(&r.points) {
        assert_eq!(p["amplitude"], q.amplitude);
    }
    assert_eq!(out.json["resonance"]["frequency"], r.resonance.frequency);
    assert_eq!(out.json["force"]["method"], "surrogate");
}

/// `actuator.shape = "membrane"`: the static curve and the natural frequency are the membrane
/// actuator's own calls; other kinds, a viscoelastic film and an unknown shape are refused
/// naming `actuator.shape`; a cone scene writes no shape.
#[test]
fn a_membrane_scene_is_the_membrane_actuator() {
    use dea_dynamics::membrane::{MembraneActuator, MembraneOptions};
    use dea_scene::study::natural_frequency::NaturalFrequencyOutcome;
    use dea_scene::study::static_curve::MembraneCurve;
    let design = DESIGN;
    let membrane = design.replace("[actuator]", "[actuator]\nshape = \"membrane\"");
    let scene =
        |study: &str| Scene::from_toml(&format!("{membrane}\n[[study]]\nname = \"s\"\n{study}"));
    let run = |study: &str| {
        let s = scene(study).unwrap();
        prepare(&s, &s.studies[0])
            .unwrap()
            .run(&|_| {})
            .unwrap()
            .outcome
    };
    let direct = MembraneActuator::new(&Geometry::paper(), &Material::oppo_band_8003()).unwrap();
    let options = MembraneOptions::default();
    let Outcome::StaticCurve(StaticCurveOutcome::Membrane(MembraneCurve {
        points, failure, ..
    })) = run("kind = \"static-curve\"\nvoltages = [0.0, 3000.0]")
    else {
        panic!("kind")
    };
    assert_eq!(points.len(), 2);
    let at3 = direct.equilibrium(3000.0, &options).unwrap();
    let p = points[1].1.as_ref().unwrap();
    assert_eq!(p.position, at3.position);
    assert!((points[0].1.as_ref().unwrap().displacement).abs() < 1e-12);
    let path = dea_analysis::failure::MembranePath::new(&direct, options).unwrap();
    let report = dea_analysis::failure::failure_report(
        &path,
        &dea_analysis::failure::FailureOptions::default(),
    )
    .unwrap();
    assert_eq!(failure.unwrap(), report);
    let Outcome::NaturalFrequency(NaturalFrequencyOutcome { points }) =
        run("kind = \"natural-frequency\"\nbiases = [0.0]")
    else {
        panic!("kind")
    };
    let rest = direct.equilibrium(0.0, &options).unwrap();
    let expected = (rest.stiffness / 0.01516).sqrt() / std::f64::consts::TAU;
    assert_eq!(points[0].1.as_ref().unwrap().frequency, expected);
    // The transient is the library's run on the membrane's films, bit for bit, and says
    // which surrogate its force came from.
    let Outcome::Transient(t) =
        run("kind = \"transient\"\nfrequency = 24.1\nperiods = 2\nsamples_per_period = 10")
    else {
        panic!("kind")
    };
    let TransientRun::Plain(trajectory) = &t.run else {
        panic!("a membrane's transient is its run alone")
    };
    let films = dea_dynamics::membrane::MembraneFilms::new(direct, 2000.0, 1e-8, options).unwrap();
    let used = t.surrogate.unwrap();
    assert_eq!(used.error, films.surrogate().error());
    assert!(used.error <= used.tolerance);
    let model = Model::new(films, 0.01516, Damping::Constant(0.181)).unwrap();
    let forcing = SineForcing::new(Sine {
        bias: 0.0,
        amplitude: 2000.0,
        frequency: 24.1,
    })
    .unwrap();
    let period = forcing.period();
    let expected = dea_dynamics::simulate_films(
        &model,
        &forcing.to_drive(),
        &dea_dynamics::Sampling::Rate {
            rate: 10.0 / period,
            duration: period * 20.0 / 10.0,
        },
        &SimulationOptions::default(),
    )
    .unwrap();
    assert_eq!(trajectory.position.len(), 21);
    assert_eq!(trajectory.position, expected.position);
    assert_eq!(t.reference_position, rest.position);
    // solver.surrogate_tolerance chooses the surrogate's tolerance, and a bad one is refused
    // by its key.
    let transient = "[[study]]\nname = \"s\"\nkind = \"transient\"\nfrequency = 24.1\nperiods = 2\nsamples_per_period = 10";
    let with = |t: &str| {
        Scene::from_toml(&format!(
            "{membrane}\n[solver]\nsurrogate_tolerance = {t}\n{transient}"
        ))
    };
    let s = with("1e-6").unwrap();
    let Outcome::Transient(t) = prepare(&s, &s.studies[0])
        .unwrap()
        .run(&|_| {})
        .unwrap()
        .outcome
    else {
        panic!("kind")
    };
    let used = t.surrogate.unwrap();
    assert_eq!(used.tolerance, 1e-6);
    assert!(used.error <= 1e-6);
    let s = with("0.5").unwrap();
    let e = prepare(&s, &s.studies[0]).unwrap_err().to_string();
    assert!(e.contains("solver.surrogate_tolerance"), "{e}");
    // Refusals name actuator.shape.
    let s = scene("kind = \"envelope\"\nfrequencies = [15.0, 23.0]").unwrap();
    let e = prepare(&s, &s.studies[0]).unwrap_err().to_string();
    assert!(e.contains("actuator.shape"), "{e}");
    let e = Scene::from_toml(&design.replace("[actuator]", "[actuator]\nshape = \"sphere\""))
        .unwrap_err();
    assert!(e.to_string().contains("actuator.shape"), "{e}");
    let viscous = membrane.replace(
        "[damping]",
        "[[material.branch]]\nshear_modulus = 300e3\nrelaxation_time = 0.05\n[damping]",
    );
    let e = Scene::from_toml(&viscous).unwrap_err();
    assert!(e.to_string().contains("actuator.shape"), "{e}");
    // The shape round-trips; a cone scene writes none, as before.
    let s = Scene::from_toml(&membrane).unwrap();
    assert!(s.to_toml().unwrap().contains("shape = \"membrane\""));
    assert!(
        !Scene::from_toml(design)
            .unwrap()
            .to_toml()
            .unwrap()
            .contains("shape")
    );
}
