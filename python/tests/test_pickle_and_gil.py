"""Scenes pickle as their TOML and the keys set since; long work releases the GIL."""

import pickle
import threading
import time

import dea_toolkit as dea


def test_a_pickled_scene_answers_as_the_original(paper):
    s = paper.with_values({"actuator.support_length": 0.03, "damping.coefficient": 0.1})
    t = pickle.loads(pickle.dumps(s))
    assert isinstance(t, dea.Scene)
    assert t.get("actuator.support_length") == 0.03
    assert t.failure() == s.failure()
    assert t.response(2000.0, [23.0, 24.0])["amplitude"].tolist() == s.response(2000.0, [23.0, 24.0])["amplitude"].tolist()


def _response(scene):
    scene.response(2000.0, [20.0 + 0.05 * i for i in range(160)], method="shooting")


def _timed(target, scene, threads):
    ts = [threading.Thread(target=target, args=(scene,)) for _ in range(threads)]
    t0 = time.perf_counter()
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return time.perf_counter() - t0


def test_two_threads_take_about_the_time_of_one(paper):
    """A ratio, not a timed assertion: with the GIL held, two threads would take twice as long
    as one; released, about as long on two cores. The best of three runs of each, so that
    another process on the machine does not decide it."""
    _response(paper)  # warm up
    one = min(_timed(_response, paper, 1) for _ in range(3))
    two = min(_timed(_response, paper, 2) for _ in range(3))
    print(f"one thread {one:.3f} s, two threads {two:.3f} s, ratio {two / one:.2f}")
    assert two / one < 1.6
