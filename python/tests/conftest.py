"""Shared fixtures: the repository's scenes and the `dea` binary the answers are compared with."""

import json
import os
import pathlib
import subprocess

import pytest

import dea_toolkit as dea

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenes" / "paper.toml"


def dea_binary() -> pathlib.Path:
    """The `dea` command: $DEA_BIN, or the workspace's debug or release build."""
    if "DEA_BIN" in os.environ:
        return pathlib.Path(os.environ["DEA_BIN"])
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "dea"
        if p.exists():
            return p
    raise RuntimeError("no dea binary: build it with `cargo build -p dea-cli` or set DEA_BIN")


@pytest.fixture(scope="session")
def paper() -> dea.Scene:
    return dea.Scene.load(PAPER)


@pytest.fixture(scope="session")
def cli():
    """Runs `dea ARGS --output FILE` and returns its JSON."""

    def run(*args: str):
        out = subprocess.run(
            [str(dea_binary()), *args], capture_output=True, text=True, check=True
        )
        return json.loads(out.stdout)

    return run
