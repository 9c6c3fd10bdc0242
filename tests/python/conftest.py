"""Fixtures of the Python module's tests (docs/python.md).

Run from the source tree with the module's build directory on PYTHONPATH:
    PYTHONPATH=build/python /usr/bin/python3 -m pytest -q tests/python
ctest runs the same (python/CMakeLists.txt registers it). The command-line program the
results are checked against is GG_CLI, else <module dir>/../src/gyrogauss; the shared
third-party meshes are GG_SHARED_MESHES, else ../shared/meshes beside the source tree
(tests needing them skip, saying so, when absent).
"""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import gyrogauss as gg

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
BUNDLED = SOURCE_DIR / "meshes"
SHARED = pathlib.Path(os.environ.get("GG_SHARED_MESHES", SOURCE_DIR.parent / "shared" / "meshes"))

# The small generated meshes of the repository (every kind of surface: closed genus 0 and
# 1, with boundary, regular and jittered).
BUNDLED_MESHES = sorted(p.name for p in BUNDLED.glob("*.obj"))


def cli_path():
    env = os.environ.get("GG_CLI")
    if env:
        return pathlib.Path(env)
    return pathlib.Path(gg.__file__).resolve().parent.parent / "src" / "gyrogauss"


@pytest.fixture(scope="session")
def cli():
    """Runs the gyrogauss program: cli(*args) -> CompletedProcess (text)."""
    path = cli_path()
    if not path.exists():
        pytest.skip(f"the gyrogauss program is not at {path} (set GG_CLI)")

    def run(*args, check=True):
        r = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"gyrogauss {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
        return r

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """cli_json(*args) -> the parsed --json object."""

    def run(*args):
        return json.loads(cli(*args, "--json").stdout)

    return run


def bundled(name):
    return BUNDLED / name


def shared(name):
    p = SHARED / name
    if not p.exists():
        pytest.skip(f"shared mesh {name} not found in {SHARED} (the third-party meshes are not part of the clone)")
    return p


def read_csv(path):
    """A CSV with a header line as a dict of float arrays (exact: the CLI writes %.17g)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def vec(v):
    return ",".join(repr(float(x)) for x in v)
