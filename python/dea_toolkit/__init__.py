"""Dielectric elastomer actuator design from Python.

The push-pull conical actuator of Sun, Zhao & Zhang (Polymers 2023, 15, 1037): statics,
failure, natural frequency, steady responses, transients, the safe operating envelope and
branches traced by continuation, computed by the Rust toolkit.

Load a scene (the TOML file the ``dea`` command reads), change keys with ``with_values``, and
ask the questions the ``dea`` subcommands ask; each answer has the field names of the
command's JSON, in SI units (m, V, Hz, s, N s/m), with curves as numpy arrays::

    import dea_toolkit as dea
    scene = dea.Scene.load("scenes/paper.toml")
    scene.failure()["voltage"]                      # V
    r = scene.response(2000.0, [22.0, 23.0, 24.0])  # Phi_ac in V, f in Hz
    r["amplitude"]                                  # m, a numpy array

Scenes pickle (as their TOML text and the keys set since), so they travel to Dask workers.
"""

from ._core import AnalysisError, Scene, SceneError

__all__ = ["AnalysisError", "Scene", "SceneError"]
