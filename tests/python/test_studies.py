"""compare, converge and top: the same data as their --json (src/report builds both)."""
import numpy as np
import pytest

import gyrogauss as gg
from conftest import bundled


def test_compare_equals_the_cli(cli_json):
    r = gg.compare("sphere:R=1", resolution=2, irregular=True, field="face,linear,exact", time=1.0)
    j = cli_json("compare", "sphere:R=1", "--resolution", 2, "--irregular", "--field", "face,linear,exact",
                 "--time", 1)
    assert r == j
    assert [f["field"] for f in r["fields"]] == ["face", "linear", "exact"]


def test_compare_explicit_start_and_trajectories(cli_json):
    kw = dict(position=[0.0, 0.6, 0.8], velocity=[1.0, 0.0, 0.0], time=0.8, mass=2.0, spin_momentum=0.5)
    r = gg.compare("torus:a=2,b=1", resolution=16, trajectories=True, **kw)
    j = cli_json("compare", "torus:a=2,b=1", "--resolution", 16, "--position", "0,0.6,0.8", "--velocity", "1,0,0",
                 "--time", 0.8, "--mass", 2, "--spin-momentum", 0.5)
    paths = [(f.pop("mesh_path"), f.pop("smooth_path")) for f in r["fields"]]
    assert r == j
    mesh_path, smooth_path = paths[0]
    assert mesh_path["positions"].shape[1] == 3 and len(smooth_path["t"]) > 10
    # Both sides end at T, close together on this resolution.
    assert abs(mesh_path["t"][-1] - 0.8) < 1e-12 and abs(smooth_path["t"][-1] - 0.8) < 1e-12
    d = np.linalg.norm(mesh_path["positions"][-1] - smooth_path["positions"][-1])
    assert d == pytest.approx(r["fields"][0]["trajectory"]["distance_at_end"], rel=1e-12, abs=1e-15)


def test_compare_on_a_mesh_file_equals_the_cli(cli_json):
    p = bundled("sphere-irregular.obj")
    assert gg.compare(str(p), time=0.5) == cli_json("compare", p, "--time", 0.5)


def test_compare_errors():
    with pytest.raises(gg.UsageError, match="--resolution"):
        gg.compare("sphere:R=1")
    with pytest.raises(gg.UsageError, match="go together"):
        gg.compare("sphere:R=1", resolution=2, position=[1, 0, 0])
    with pytest.raises(gg.UsageError, match="--speed cannot"):
        gg.compare("sphere:R=1", resolution=2, position=[1, 0, 0], velocity=[0, 1, 0], speed=2)
    with pytest.raises(gg.InputError, match="--time"):
        gg.compare("sphere:R=1", resolution=2, time=0)
    with pytest.raises(gg.UsageError, match="exact"):
        gg.compare(str(bundled("sphere.obj")), field="exact")


def test_converge_equals_the_cli(cli_json):
    r = gg.converge("sphere:R=1", 2, time=0.5, field="face,vertex")
    j = cli_json("converge", "sphere:R=1", "--levels", 2, "--time", 0.5, "--field", "face,vertex")
    assert r == j
    r = gg.converge("torus:a=2,b=1", 3, quantity="pointwise", irregular=True, seed=4)
    j = cli_json("converge", "torus:a=2,b=1", "--levels", 3, "--quantity", "pointwise", "--irregular", "--seed", 4)
    assert r == j
    assert len(r["levels"]) == 3 and r["levels"][0]["faces"] < r["levels"][2]["faces"]


def test_converge_errors():
    with pytest.raises(gg.InputError):
        gg.converge("sphere:R=1", 1)
    with pytest.raises(gg.UsageError):
        gg.converge("sphere:R=1", 2, quantity="speed")
    with pytest.raises(gg.InputError, match="--start-level"):
        gg.converge("sphere:R=1", 2, start_level=-2)


TOP = dict(I1=1.0, I3=0.5, mass=1.0, length=1.0, gravity=1.0, omega3=5.0, theta0=0.8, time=7.0, resolution=3)


def test_top_equals_the_cli(cli_json):
    r = gg.top(**TOP, tracks=True)
    args = []
    for k, v in TOP.items():
        args += ["--" + k, v]
    j = cli_json("top", *args)
    tracks = r.pop("tracks")
    assert r == j
    for name in ("mesh", "rigid_body", "quadrature"):
        t = tracks[name]
        assert len(t["t"]) == len(t["theta"]) == len(t["phi"]) > 10
        assert t["theta"].min() == pytest.approx(r[name]["theta_min"], abs=0.02)


def test_top_errors():
    with pytest.raises(gg.UsageError, match="--resolution"):
        gg.top(**{**TOP, "resolution": 11})
    with pytest.raises(gg.InputError, match="two nutation periods"):
        gg.top(**{**TOP, "time": 3.0})
