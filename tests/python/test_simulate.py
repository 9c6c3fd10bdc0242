"""simulate and simulate_many against the command line, determinism, errors."""
import math

import numpy as np
import pytest

import gyrogauss as gg
from conftest import bundled, read_csv, shared, vec

HAVE_MANY = hasattr(gg, "simulate_many")


def random_starts(m, k, seed, speed=(0.5, 2.0)):
    """k starts near the mesh: a random point of a random face lifted off it a little, a
    random direction (projected by the walk), a random speed. Fixed seed."""
    rng = np.random.default_rng(seed)
    V, F = m.vertices, m.faces.astype(np.int64)
    f = rng.integers(0, len(F), k)
    b = rng.dirichlet([1, 1, 1], k)
    p = np.einsum("ki,kij->kj", b, V[F[f]])
    p += 1e-3 * rng.standard_normal((k, 3))
    d = rng.standard_normal((k, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    v = d * rng.uniform(*speed, k)[:, None]
    return np.ascontiguousarray(p), np.ascontiguousarray(v)


CASES = [
    ("sphere-irregular.obj", {"time": 3.0}),
    ("torus-irregular.obj", {"time": 4.0, "field": "linear"}),
    ("saddle.obj", {"time": 2.0, "boundary": "reflect"}),
    ("plane-irregular.obj", {"crossings": 40, "gravity": [0.1, -0.2, 0.0]}),
    ("cone.obj", {"time": 2.0, "field": "galerkin", "sample_dt": 0.25}),
    ("catenoid.obj", {"time": 1.5, "field": "jet"}),
    ("ellipsoid.obj", {"time": 2.0, "field": "exact", "reference": "ellipsoid"}),
]


def cli_args(kw):
    out = []
    for k, v in kw.items():
        out += ["--" + k.replace("_", "-"), vec(v) if isinstance(v, list) else v]
    return out


@pytest.mark.parametrize("name, kw", CASES, ids=[c[0] + "-" + "-".join(c[1]) for c in CASES])
def test_simulate_equals_the_cli_json_and_csv(name, kw, cli_json, tmp_path):
    path = bundled(name)
    m = gg.load(str(path))
    P, V = random_starts(m, 3, seed=hash(name) % 1000)
    for p, v in zip(P, V):
        mass, L = 1.3, 2.1
        r = gg.simulate(m, p, v, mass, L, **kw)
        csv = tmp_path / "walk.csv"
        j = cli_json("simulate", path, "--position", vec(p), "--velocity", vec(v), "--mass", mass,
                     "--spin-momentum", L, "-o", csv, *cli_args(kw))
        path_arrays = r.pop("path")
        assert r == j
        rows = read_csv(csv)
        assert np.array_equal(path_arrays["t"], rows["t"])
        assert np.array_equal(path_arrays["positions"], np.column_stack([rows["x"], rows["y"], rows["z"]]))
        assert np.array_equal(path_arrays["velocities"], np.column_stack([rows["vx"], rows["vy"], rows["vz"]]))
        assert np.array_equal(path_arrays["faces"], rows["face"].astype(np.uint32))
        assert np.array_equal(path_arrays["psi"], rows["psi"])
        assert np.array_equal(path_arrays["energy"], rows["energy"])
        assert path_arrays["t"][-1] == r["final"]["t"]


def test_simulate_smooth_equals_the_cli(cli_json, tmp_path):
    path = bundled("sphere-irregular.obj")
    m = gg.load(str(path))
    r = gg.simulate(m, [0.3, 0.4, 0.8], [0, 1, 0], 1.0, 1.0, time=0.5, geometry="smooth", path=False)
    j = cli_json("simulate", path, "--position", "0.3,0.4,0.8", "--velocity", "0,1,0", "--mass", 1,
                 "--spin-momentum", 1, "--time", 0.5, "--geometry", "smooth")
    assert r == j


def test_simulate_physics_on_the_sphere():
    # Without gravity the speed is kept exactly by the walk; energy error at rounding.
    m = gg.generate("sphere:R=1", 4)
    r = gg.simulate(m, [1, 0, 0], [0, 1, 0.2], 1.0, 0.7, time=5.0)
    assert abs(r["speed_final"] - r["speed_initial"]) < 1e-12
    assert r["max_relative_energy_error"] < 1e-12
    p = r["path"]
    assert np.all(np.diff(p["t"]) >= 0)
    assert np.allclose(np.linalg.norm(p["velocities"], axis=1), r["speed_initial"], rtol=1e-12)
    assert p["positions"].shape == (len(p["t"]), 3) and p["positions"].flags.c_contiguous


def test_simulate_errors_carry_the_cli_messages(cli):
    path = bundled("sphere.obj")
    m = gg.load(str(path))
    cases = [
        (dict(time=1.0, crossings=3), gg.UsageError, "exactly one of --time"),
        (dict(), gg.UsageError, "exactly one of --time"),
        (dict(time=1.0, field="magnetic"), gg.UsageError, "magnetic"),
        (dict(time=1.0, field="exact"), gg.UsageError, "--reference"),
        (dict(time=-1.0), gg.InputError, "--time must be non-negative"),
        (dict(time=1.0, geometry="smooth", boundary="reflect"), gg.UsageError, "reflect"),
        (dict(time=1.0, sample_dt=0.0), gg.InputError, "--sample-dt"),
    ]
    for kw, exc, text in cases:
        with pytest.raises(exc, match=text):
            gg.simulate(m, [1, 0, 0], [0, 1, 0], 1.0, 1.0, **kw)
    with pytest.raises(gg.InputError, match="--mass must be positive"):
        gg.simulate(m, [1, 0, 0], [0, 1, 0], 0.0, 1.0, time=1)
    with pytest.raises(gg.InputError, match="--velocity is zero"):
        gg.simulate(m, [1, 0, 0], [0, 0, 0], 1.0, 1.0, time=1)
    with pytest.raises(gg.InputError, match="bounding-box diagonals") as e:
        gg.simulate(m, [100, 0, 0], [0, 1, 0], 1.0, 1.0, time=1)
    r = cli("simulate", path, "--position", "100,0,0", "--velocity", "0,1,0", "--mass", 1, "--spin-momentum", 1,
            "--time", 1, check=False)
    assert r.returncode == 1
    assert r.stderr.strip().replace("--position 100,0,0", "") == "error: " + str(e.value).replace(
        "--position 100,0,0", "")
    for bad in ([1, 0], [1, 0, np.nan], "x"):
        with pytest.raises(ValueError):
            gg.simulate(m, bad, [0, 1, 0], 1.0, 1.0, time=1)


# --- simulate_many ---------------------------------------------------------------------

needs_many = pytest.mark.skipif(not HAVE_MANY, reason="simulate_many not built (src/dynamics/simulate_many.h absent)")


@needs_many
@pytest.mark.parametrize("name, kw", [("torus-irregular.obj", {"time": 2.0}),
                                      ("saddle.obj", {"time": 2.0, "boundary": "reflect", "field": "vertex"}),
                                      ("sphere-irregular.obj", {"crossings": 30, "gravity": [0, 0, -0.5]})])
def test_simulate_many_is_simulate_per_disk(name, kw):
    m = gg.load(str(bundled(name)))
    P, V = random_starts(m, 40, seed=11)
    many = gg.simulate_many(m, P, V, 1.3, 2.1, threads=2, **kw)
    assert many["final_position"].shape == (40, 3)
    for i in range(0, 40, 7):
        one = gg.simulate(m, P[i], V[i], 1.3, 2.1, path=False, **kw)
        assert np.array_equal(many["final_position"][i], one["final"]["position"])
        assert np.array_equal(many["final_velocity"][i], one["final"]["velocity"])
        assert many["final_face"][i] == one["final"]["face"]
        assert many["psi"][i] == one["final"]["psi"] and many["t"][i] == one["final"]["t"]
        assert many["crossings"][i] == one["crossings"]
        assert many["stop_reason"][i] == one["stop_reason"]
        assert many["start_face"][i] == one["start"]["face"]
        assert many["energy"][i] == one["energy_final"]


@needs_many
def test_simulate_many_does_not_depend_on_the_thread_count():
    m = gg.generate("torus:a=2,b=1", 48, irregular=True)
    P, V = random_starts(m, 400, seed=5)
    runs = [gg.simulate_many(m, P, V, 1.0, 3.0, time=3.0, threads=t) for t in (1, 2, 3, None)]
    for r in runs[1:]:
        for key in ("final_position", "final_velocity", "final_face", "psi", "crossings", "stop_reason", "t"):
            assert np.array_equal(r[key], runs[0][key]), key
    # Nor on the number of walks interleaved per thread (a speed setting).
    for k in (1, 3, 16):
        r = gg.simulate_many(m, P, V, 1.0, 3.0, time=3.0, threads=2, interleave=k)
        for key in ("final_position", "final_velocity", "final_face", "psi", "crossings", "stop_reason", "t"):
            assert np.array_equal(r[key], runs[0][key]), (k, key)
    with pytest.raises(gg.UsageError, match="interleave must be >= 1"):
        gg.simulate_many(m, P, V, 1.0, 3.0, time=3.0, interleave=0)
    # Input layouts: a Fortran-ordered copy of the same starts gives the same result.
    f = gg.simulate_many(m, np.asfortranarray(P), np.asfortranarray(V), 1.0, 3.0, time=3.0)
    assert np.array_equal(f["final_position"], runs[0]["final_position"])


@needs_many
def test_simulate_many_errors():
    m = gg.load(str(bundled("sphere.obj")))
    P, V = random_starts(m, 5, seed=1)
    with pytest.raises(ValueError, match="same length"):
        gg.simulate_many(m, P, V[:4], 1.0, 1.0, time=1)
    with pytest.raises(ValueError, match="float64"):
        gg.simulate_many(m, P.astype(np.float32), V, 1.0, 1.0, time=1)
    with pytest.raises(ValueError, match="shape"):
        gg.simulate_many(m, P[:, :2], V, 1.0, 1.0, time=1)
    with pytest.raises(gg.UsageError, match="exactly one of --time"):
        gg.simulate_many(m, P, V, 1.0, 1.0)
    with pytest.raises(gg.InputError, match="--mass"):
        gg.simulate_many(m, P, V, -1.0, 1.0, time=1)
    V2 = V.copy()
    V2[3] = 0
    with pytest.raises(gg.InputError, match="start 3"):
        gg.simulate_many(m, P, V2, 1.0, 1.0, time=1)
    r = gg.simulate_many(m, P, V2, 1.0, 1.0, time=1, bad_starts="report")
    assert list(r["ok"]) == [True, True, True, False, True]
    assert "start 3" in r["error"][3] or "zero" in r["error"][3]
    assert r["stop_reason"][3] == "" and r["stop_reason"][0] == "time_limit"
    empty = gg.simulate_many(m, np.zeros((0, 3)), np.zeros((0, 3)), 1.0, 1.0, time=1)
    assert empty["final_position"].shape == (0, 3)


@needs_many
def test_bunny_ten_thousand_disks():
    """The acceptance line: load the shared bunny, K, 1e4 disks, numpy arrays back."""
    m = gg.load(str(shared("bunny.ply")))
    K = gg.curvature(m)["K"]
    assert isinstance(K, np.ndarray) and K.shape == (m.num_vertices,)
    P, V = random_starts(m, 10000, seed=2, speed=(0.01, 0.02))
    r = gg.simulate_many(m, P, V, 1.0, 1.0, time=0.5)
    assert r["final_position"].shape == (10000, 3) and r["crossings"].shape == (10000,)
    assert np.isfinite(r["final_position"]).all()


def test_the_gil_is_released_during_a_walk():
    """Python code runs while a walk is inside the library. Not a timing bound: it counts the
    main thread's turns (1 ms sleeps) while a worker thread is in the call, per second of
    the call. With the GIL released the main thread runs all along (hundreds of turns per
    second); a C call that keeps the GIL lets it in only at the call's edges (a few turns,
    however long the call), so its rate is far lower. Measured: ~900/s for the walk, under
    60/s for the control, in a loaded 2-core chroot too."""
    import threading
    import time

    import re

    def turns_per_second(call):
        started, done = threading.Event(), threading.Event()
        span = []

        def work():
            started.set()
            t0 = time.perf_counter()
            call()
            span.append(time.perf_counter() - t0)
            done.set()

        t = threading.Thread(target=work)
        t.start()
        started.wait()
        turns = 0
        while not done.is_set():
            turns += 1
            time.sleep(0.001)
        t.join()
        return turns, turns / span[0]

    m = gg.generate("sphere:R=1", 5)
    walk_turns, walk_rate = turns_per_second(
        lambda: gg.simulate(m, [1, 0, 0], [0, 1, 0], 1.0, 1.0, crossings=3000000, path=False))
    # The method's control: the re engine backtracking (~0.4 s) keeps the GIL.
    _, control_rate = turns_per_second(lambda: re.fullmatch(r"(a+)+b", "a" * 23))
    assert walk_turns >= 20
    assert walk_rate > 5 * control_rate, (walk_rate, control_rate)
