"""The type stubs name exactly what the extension has."""

import ast
import pathlib

import dea_toolkit as dea
from dea_toolkit import _core

STUB = pathlib.Path(dea.__file__).with_name("_core.pyi")


def test_the_stubs_match_the_module():
    tree = ast.parse(STUB.read_text())
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    assert set(classes) == {"Scene", "SceneError", "AnalysisError"}
    stub_methods = {f.name for f in classes["Scene"].body if isinstance(f, ast.FunctionDef)}
    runtime = {m for m in dir(_core.Scene) if not m.startswith("_")} | {"__reduce__"}
    assert stub_methods == runtime, (stub_methods ^ runtime)
    for name in stub_methods - {"__reduce__"}:
        assert getattr(_core.Scene, name).__doc__, name
