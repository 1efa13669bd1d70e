"""Scenes pickle as their TOML and the keys set since; long work releases the GIL."""

import pickle
import sys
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


def test_a_long_call_releases_the_gil(paper):
    """The main thread runs Python while another thread is inside a long call, which it can
    only do if the call released the GIL. No timing: the interpreter's switch interval is set
    far beyond the call, so a call that held the GIL would keep the main thread out until the
    worker's thread ended, and the main thread would never see the call under way."""
    started, inside, seen = threading.Event(), [False], [0]

    def work():
        started.set()
        inside[0] = True
        paper.response(2000.0, [20.0 + 0.05 * i for i in range(40)], method="shooting")
        inside[0] = False

    interval = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        worker = threading.Thread(target=work)
        worker.start()
        started.wait()
        while worker.is_alive():
            if inside[0]:
                seen[0] += 1
            # Sleeping releases the GIL, so that the worker takes it back when its call
            # returns (the long switch interval would otherwise keep it waiting).
            time.sleep(1e-4)
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert seen[0] > 0
