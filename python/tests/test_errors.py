"""Bad input raises the documented exception with the key or parameter named; nothing
crashes the interpreter."""

import pytest

import dea_toolkit as dea


def test_exceptions_are_value_errors():
    assert issubclass(dea.SceneError, ValueError)
    assert issubclass(dea.AnalysisError, ValueError)


def test_unknown_key_and_non_numeric_value(paper):
    with pytest.raises(dea.SceneError, match="actuator.nothing"):
        paper.with_values({"actuator.nothing": 1.0})
    with pytest.raises(dea.SceneError, match="actuator.mass"):
        paper.with_values({"actuator.mass": "heavy"})
    with pytest.raises(dea.SceneError, match="frame_radius"):
        paper.with_values({"actuator.frame_radius": 0.01})


def test_malformed_scene_text_and_missing_file():
    with pytest.raises(dea.SceneError):
        dea.Scene.from_toml("[actuator\nblock_radius = ")
    with pytest.raises(dea.SceneError, match="frame_radius"):
        dea.Scene.from_toml("[actuator]\nblock_radius = 0.015\n")
    with pytest.raises(dea.SceneError, match="nowhere.toml"):
        dea.Scene.load("/nowhere.toml")


def test_questions_without_an_answer_or_with_bad_arguments(paper):
    with pytest.raises(dea.AnalysisError, match="no equilibrium at 50000 V"):
        paper.equilibrium(50000.0)
    with pytest.raises(dea.AnalysisError, match="frequenc"):
        paper.response(2000.0, [24.0, 22.0])
    with pytest.raises(dea.AnalysisError, match="method"):
        paper.response(2000.0, [24.0], method="magic")
    with pytest.raises(dea.AnalysisError, match="harmonics"):
        paper.response(2000.0, [24.0], harmonics=0)
    # Python's argument names, not the command line's flags.
    with pytest.raises(dea.AnalysisError, match="invalid tolerance 0.000000000001") as e:
        paper.response(2000.0, [24.0], tolerance=1e-12)
    assert "--" not in str(e.value)
    with pytest.raises(dea.AnalysisError, match="invalid tolerance beside method/harmonics"):
        paper.response(2000.0, [24.0], tolerance=1e-6, method="shooting")
    with pytest.raises(dea.AnalysisError, match="missing frequency") as e:
        paper.branch(1000.0, 2000.0, parameter="amplitude")
    assert "--" not in str(e.value)
    static_only = paper.from_toml(
        "[actuator]\nblock_radius = 0.015\nframe_radius = 0.035\nsupport_length = 0.028\n"
        "thickness = 0.224e-3\nactive_prestretch = 1.5\npassive_prestretch = 1.5\n"
        "[material]\npreset = \"oppo-band-8003\"\n"
    )
    assert static_only.failure()["mode"] == "electrical-breakdown"
    with pytest.raises(dea.SceneError, match="mass"):
        static_only.natural_frequency()
    with pytest.raises(TypeError):
        paper.equilibrium("high")
