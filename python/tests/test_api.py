"""Every method on the paper's scene returns what `dea ... ` prints, float for float, with the
curves also as numpy arrays."""

import numpy as np

from conftest import PAPER


def same(py, js):
    """Python's answer holds the JSON document's fields with equal values (arrays as lists)."""
    if isinstance(js, dict):
        assert isinstance(py, dict)
        for k, v in js.items():
            assert k in py, k
            same(py[k], v)
    elif isinstance(js, list):
        py = list(py) if isinstance(py, np.ndarray) else py
        assert len(py) == len(js)
        for a, b in zip(py, js):
            same(a, b)
    elif isinstance(js, float) or isinstance(py, float):
        assert float(py) == float(js), (py, js)
    else:
        assert py == js, (py, js)


def test_equilibrium_static_failure_and_natural_frequency(paper, cli):
    p = str(PAPER)
    same(paper.equilibrium(3000.0), cli("equilibrium", p, "--voltage", "3000"))
    v = [0.0, 2500.0, 5000.0, 7500.0, 10000.0]
    c = paper.static_curve(v)
    same(c, cli("static", p, "--voltages", "0:10000:5"))
    assert isinstance(c["displacement"], np.ndarray)
    assert c["displacement"].tolist() == [q["displacement"] for q in c["points"]]
    same(paper.failure(), cli("failure", p))
    same(paper.natural_frequency(1000.0), cli("natural-frequency", p, "--bias", "1000"))


def test_characterise(paper, cli):
    p = str(PAPER)
    c = paper.characterise([0.0, 3000.0, 6000.0], amplitude=2000.0, frequency=24.1)
    same(c, cli("characterise", p, "--voltages", "0:6000:3", "--amplitude", "2000", "--frequency", "24.1"))
    points = c["static"]["points"]
    assert [q["voltage"] for q in points] == [0.0, 3000.0, 6000.0]
    assert points[1]["charge"] == points[1]["capacitance"] * 3000.0
    # What the source delivers over a period, the damping dissipates.
    cycle = c["cycle"]
    assert abs(cycle["electrical_energy"] / cycle["damping_loss"] - 1.0) < 1e-6
    assert cycle["thd_fundamental"] == 2 * 24.1


def test_response_simulate_envelope_and_branch(paper, cli):
    p = str(PAPER)
    f = [20.0, 22.0, 24.0, 26.0, 28.0]
    r = paper.response(2000.0, f)
    js = cli("response", p, "--amplitude", "2000", "--frequencies", "20:28:5")
    js.pop("stats")
    same(r, js)
    assert r["amplitude"].tolist() == [q["amplitude"] for q in r["points"]]
    # To a tolerance: the same answers as `dea response --tolerance`, every estimate within it.
    r = paper.response(2000.0, f, tolerance=1e-6)
    js = cli("response", p, "--amplitude", "2000", "--frequencies", "20:28:5", "--tolerance", "1e-6")
    js.pop("stats")
    same(r, js)
    assert all(q["error_estimate"] <= 1e-6 and q["chosen"]["method"] for q in r["points"])
    s = paper.simulate(2000.0, 24.1, 0.2, 1000.0)
    js = cli("simulate", p, "--amplitude", "2000", "--frequency", "24.1", "--duration", "0.2", "--sample-rate", "1000")
    js.pop("stats")
    same(s, js)
    assert isinstance(s["displacement"], np.ndarray) and len(s["time"]) == 201
    t = paper.simulate(2000.0, 24.1, 0.2, 1000.0, tolerance=1e-9)
    js = cli("simulate", p, "--amplitude", "2000", "--frequency", "24.1", "--duration", "0.2", "--sample-rate", "1000", "--tolerance", "1e-9")
    js.pop("stats")
    same(t, js)
    assert t["accuracy"]["error_estimate"] <= 1e-9
    same(paper.envelope([20.0, 23.0]), cli("envelope", p, "--frequencies", "20:23:2"))
    same(paper.branch(22.0, 26.0, amplitude=2000.0), cli("branch", p, "--from", "22", "--to", "26", "--amplitude", "2000"))


def test_with_values_changes_the_design(paper, cli, tmp_path):
    wide = paper.with_values({"actuator.frame_radius": 0.04, "damping.polynomial": [68.1729, -5.7839, 0.1229]})
    assert wide.get("actuator.frame_radius") == 0.04
    assert paper.get("actuator.frame_radius") == 0.035
    text = PAPER.read_text().replace("frame_radius = 0.035", "frame_radius = 0.04")
    f = tmp_path / "wide.toml"
    f.write_text(text)
    same(wide.failure(), cli("failure", str(f)))


def test_run_writes_the_studies_as_dea_run(tmp_path, cli):
    import json
    from conftest import ROOT
    import dea_toolkit as dea

    scene = dea.Scene.load(ROOT / "scenes" / "silicone.toml")
    out = tmp_path / "py"
    r = scene.run(out)
    cli("run", str(ROOT / "scenes" / "silicone.toml"), "--out", str(tmp_path / "cli"))
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(r["files"]) == sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    for f in r["files"]:
        if f.endswith(".csv") or f == "summary.json":
            assert (out / f).read_text() == (tmp_path / "cli" / f).read_text(), f
    assert json.loads((out / "summary.json").read_text())


def test_fit_and_optimise_as_the_cli(paper, cli):
    p = str(PAPER)
    data = PAPER.parents[1] / "docs" / "examples" / "calibration" / "static.csv"
    r = paper.fit(str(data), ["material.shear_modulus"])
    same(r, cli("fit", p, "--data", str(data), "--parameters", "material.shear_modulus"))
    assert r["parameters"]["material.shear_modulus"]["std_error"] > 0.0
    o = paper.optimise(
        "static-stroke",
        {"actuator.frame_radius": (0.02, 0.05), "actuator.support_length": (0.02, 0.04)},
        voltage=3000.0,
        margin=4.5,
    )
    js = cli(
        "optimise", p, "--objective", "static-stroke", "--voltage", "3000",
        "--vary", "actuator.frame_radius=0.02:0.05",
        "--vary", "actuator.support_length=0.02:0.04", "--margin", "4.5",
    )
    same(o, js)
    assert o["margin_active"] is True


def test_a_viscoelastic_films_creep_and_modes_as_the_cli(cli):
    import dea_toolkit as dea
    from conftest import ROOT

    vhb = ROOT / "scenes" / "vhb-4910-viscoelastic.toml"
    scene = dea.Scene.load(vhb)
    v = str(vhb)
    same(
        scene.creep(3000.0, 20.0, 5.0),
        cli("creep", v, "--voltage", "3000", "--duration", "20", "--sample-rate", "5"),
    )
    same(scene.modes(1000.0), cli("modes", v, "--bias", "1000"))


def test_six_maxwell_branches_answer_from_python(cli, tmp_path):
    """Six branches (the most a scene takes) once overflowed the stack of the flow map."""
    import dea_toolkit as dea
    from conftest import ROOT

    design = (ROOT / "scenes" / "paper.toml").read_text().split("[[study]]")[0]
    branches = "".join(
        f"[[material.branch]]\nshear_modulus = 300e3\nrelaxation_time = {10.0 ** (i - 3)}\n"
        for i in range(6)
    )
    text = design.replace("[damping]", branches + "\n[damping]")
    path = tmp_path / "six.toml"
    path.write_text(text)
    scene = dea.Scene.from_toml(text)
    p = str(path)
    modes = scene.modes(0.0)
    assert len(modes["real_modes"]) == 24
    same(modes, cli("modes", p))
    same(
        scene.creep(3000.0, 2.0, 10.0),
        cli("creep", p, "--voltage", "3000", "--duration", "2", "--sample-rate", "10"),
    )
    for method in ("harmonic-balance", "shooting"):
        r = scene.response(2000.0, [20.0, 30.0], 0.0, method)
        assert all(len(q["multipliers"]) == 26 for q in r["points"]), r


def test_a_circuit_scene_simulates_and_characterises_as_the_cli(cli):
    """Through `[circuit]` (scenes/paper-circuit.toml): the run's film voltage, current and
    energy balance, and the characterisation's cycle, corner and roll-off, as `dea` gives
    them."""
    import dea_toolkit as dea
    from conftest import ROOT

    path = ROOT / "scenes" / "paper-circuit.toml"
    scene = dea.Scene.load(path)
    p = str(path)
    run = scene.simulate(2000.0, 24.1, duration=0.1, sample_rate=1000.0)
    js = cli("simulate", p, "--amplitude", "2000", "--frequency", "24.1", "--duration", "0.1",
             "--sample-rate", "1000")
    js.pop("stats")
    same(run, js)
    assert abs(run["circuit"]["energy"]["residual"]) < 1e-7 * run["circuit"]["energy"]["delivered"]
    c = scene.characterise([0.0, 2000.0], amplitude=2000.0, frequency=24.1)
    same(c, cli("characterise", p, "--voltages", "0:2000:2", "--amplitude", "2000", "--frequency", "24.1"))
    assert c["cycle"]["series_loss"] > 100 * c["cycle"]["damping_loss"]
    assert len(c["circuit"]["roll_off"]) == 5
