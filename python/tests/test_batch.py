"""`Scene.batch` answers as each design's own method does, in the designs' order, with a
design's error in its place and the question's arguments checked by name."""

import numpy as np
import pytest

import dea_toolkit as dea

DESIGNS = [
    {"actuator.frame_radius": b, "actuator.support_length": l0}
    for b in (0.030, 0.035, 0.040)
    for l0 in (0.024, 0.032)
]
FREQUENCIES = [20.0, 23.0, 26.0]


def test_a_batch_equals_each_designs_own_answer(paper):
    failures = paper.batch(DESIGNS, "failure")
    responses = paper.batch(DESIGNS, "response", amplitude=2000.0, frequencies=FREQUENCIES)
    assert len(failures) == len(responses) == len(DESIGNS)
    for design, f, r in zip(DESIGNS, failures, responses):
        alone = paper.with_values(design)
        assert f == alone.failure()
        expected = alone.response(2000.0, FREQUENCIES)
        assert r["resonance"] == expected["resonance"]
        np.testing.assert_array_equal(r["amplitude"], expected["amplitude"])
    # The designs differ, so the answers do: not one design's answer repeated.
    assert len({f["voltage"] for f in failures}) == len(DESIGNS)


def test_a_design_without_an_answer_keeps_its_place(paper):
    designs = [DESIGNS[0], {"actuator.frame_radius": -1.0}, DESIGNS[1]]
    out = paper.batch(designs, "natural_frequency", bias=500.0)
    assert len(out) == 3
    assert isinstance(out[1], dea.SceneError) and "actuator.frame_radius" in str(out[1])
    assert out[0] == paper.with_values(DESIGNS[0]).natural_frequency(bias=500.0)
    assert out[2] == paper.with_values(DESIGNS[1]).natural_frequency(bias=500.0)


def test_the_questions_arguments_are_checked_by_name(paper):
    with pytest.raises(dea.AnalysisError, match="invalid question"):
        paper.batch(DESIGNS, "resonance")
    with pytest.raises(dea.AnalysisError, match="missing argument frequencies of response"):
        paper.batch(DESIGNS, "response", amplitude=2000.0)
    with pytest.raises(dea.AnalysisError, match=r'invalid arguments \["voltage"\] of failure'):
        paper.batch(DESIGNS, "failure", voltage=1.0)
    with pytest.raises(dea.AnalysisError, match="invalid argument amplitude"):
        paper.batch(DESIGNS, "response", amplitude="high", frequencies=FREQUENCIES)
    with pytest.raises(dea.SceneError, match="must be a number"):
        paper.batch([{"actuator.frame_radius": "wide"}], "failure")
