#!/usr/bin/env python3
"""A parameter sweep of the spinning disk over a Dask cluster (issue 14, docs/python.md).

The grid is every (mesh, L, speed, start): each mesh a file or a generated surface
("SPEC@RESOLUTION", e.g. sphere:R=1@3), L the spin momentum (the charge), speed the start
speed, start one of N seeded random starts on that mesh. One task per (mesh, L, speed)
walks its N disks with gyrogauss.simulate_many (one thread: Dask spreads the tasks); the
table has one row per disk, in grid order, whatever the cluster.

    # a LocalCluster of 2 worker processes on this machine
    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_dask.py --workers 2
    # a real cluster: the scheduler's address (dask-scheduler prints it; every worker
    # needs the gyrogauss module importable, e.g. installed into its venv)
    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_dask.py --scheduler tcp://10.0.0.5:8786
    # the same sweep serially, for comparison
    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_dask.py --serial

The table is a pandas DataFrame when pandas is present, else a dict of numpy arrays; -o
writes it as CSV. Every task is deterministic (fixed seeds, deterministic walks), so the
Dask table equals the serial one exactly (tests/python/test_dask.py checks it).
"""
import argparse
import os
import sys

import numpy as np

import gyrogauss as gg

COLUMNS = ["mesh", "L", "speed", "start", "x0", "y0", "z0", "x", "y", "z", "face", "t", "psi", "energy",
           "crossings", "stop_reason"]


def load_mesh(spec):
    """A mesh file, or SURFACE@RESOLUTION generated; cached per worker process. (The cache
    hangs on the gyrogauss module, not on a global of this file: the functions of a script
    are shipped to the workers by value, globals included.)"""
    cache = gg.__dict__.setdefault("_sweep_dask_meshes", {})
    if spec not in cache:
        if os.path.isfile(spec):
            cache[spec] = gg.load(spec)
        else:
            surface, _, resolution = spec.rpartition("@")
            if not surface:
                raise ValueError(f"{spec!r} is neither a mesh file nor SURFACE@RESOLUTION")
            cache[spec] = gg.generate(surface, int(resolution))
    return cache[spec]


def starts(mesh, n, seed):
    """n starts: random points on random faces (area-weighted), random unit tangent-ish
    directions (the walk projects them onto the start face). Deterministic in (mesh, n, seed)."""
    rng = np.random.default_rng(seed)
    V, F = mesh.vertices, mesh.faces.astype(np.int64)
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    f = rng.choice(len(F), size=n, p=area / area.sum())
    b = rng.dirichlet([1.0, 1.0, 1.0], n)
    p = np.einsum("ki,kij->kj", b, V[F[f]])
    d = rng.standard_normal((n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    return np.ascontiguousarray(p), np.ascontiguousarray(d)


def grid(meshes, Ls, speeds):
    return [(m, float(L), float(s)) for m in meshes for L in Ls for s in speeds]


def run_task(task, n_starts, time, seed, mass=1.0):
    """One (mesh, L, speed): its n_starts disks; a dict of columns."""
    spec, L, speed = task
    mesh = load_mesh(spec)
    p, d = starts(mesh, n_starts, seed)
    v = d * speed
    if hasattr(gg, "simulate_many"):
        r = gg.simulate_many(mesh, p, v, mass, L, time=time, threads=1)
        final, face, t, psi, energy = r["final_position"], r["final_face"], r["t"], r["psi"], r["energy"]
        crossings, stop = r["crossings"], r["stop_reason"].astype(str)
    else:  # a module built without simulate_many: one walk at a time
        rs = [gg.simulate(mesh, p[i], v[i], mass, L, time=time, path=False) for i in range(n_starts)]
        final = np.array([x["final"]["position"] for x in rs])
        face = np.array([x["final"]["face"] for x in rs])
        t = np.array([x["final"]["t"] for x in rs])
        psi = np.array([x["final"]["psi"] for x in rs])
        energy = np.array([x["energy_final"] for x in rs])
        crossings = np.array([x["crossings"] for x in rs])
        stop = np.array([x["stop_reason"] for x in rs])
    return {
        "mesh": np.array([spec] * n_starts), "L": np.full(n_starts, L), "speed": np.full(n_starts, speed),
        "start": np.arange(n_starts), "x0": p[:, 0], "y0": p[:, 1], "z0": p[:, 2],
        "x": final[:, 0], "y": final[:, 1], "z": final[:, 2], "face": np.asarray(face, dtype=np.int64),
        "t": t, "psi": psi, "energy": energy, "crossings": np.asarray(crossings, dtype=np.int64), "stop_reason": stop,
    }


def to_table(parts):
    """The tasks' columns joined in grid order: pandas if present, else a dict of arrays."""
    cols = {c: np.concatenate([p[c] for p in parts]) if parts else np.array([]) for c in COLUMNS}
    try:
        import pandas as pd
    except ImportError:
        return cols
    return pd.DataFrame(cols, columns=COLUMNS)


def sweep_serial(tasks, n_starts, time, seed):
    return to_table([run_task(t, n_starts, time, seed) for t in tasks])


def sweep_dask(tasks, n_starts, time, seed, client):
    """The same table, the tasks mapped over the cluster behind `client`."""
    if __name__ != "__main__":
        # Imported (a test, a notebook): ship this module's functions by value, so the
        # workers need gyrogauss but not this file on their path.
        import cloudpickle
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    futures = client.map(run_task, tasks, n_starts=n_starts, time=time, seed=seed, pure=True)
    return to_table(client.gather(futures))


def tables_equal(a, b):
    if hasattr(a, "equals"):
        return a.equals(b)
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://HOST:8786); "
                                        "default: a LocalCluster on this machine")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--serial", action="store_true", help="no Dask: run the grid in this process")
    ap.add_argument("--check", action="store_true", help="also run serially and check both tables are equal")
    ap.add_argument("--meshes", nargs="+", default=["sphere:R=1@3", "torus:a=2,b=1@24"],
                    help="mesh files or SURFACE@RESOLUTION (default: sphere:R=1@3 torus:a=2,b=1@24)")
    ap.add_argument("--L", nargs="+", type=float, default=[0.5, 1.0, 2.0], help="spin momenta")
    ap.add_argument("--speeds", nargs="+", type=float, default=[0.5, 1.0], help="start speeds")
    ap.add_argument("--starts", type=int, default=8, help="random starts per mesh (default 8)")
    ap.add_argument("--time", type=float, default=2.0, help="walk time T (default 2)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the starts (default 1)")
    ap.add_argument("-o", "--output", help="write the table as CSV")
    a = ap.parse_args(argv)

    tasks = grid(a.meshes, a.L, a.speeds)
    if a.serial:
        table = sweep_serial(tasks, a.starts, a.time, a.seed)
    else:
        from dask.distributed import Client, LocalCluster
        if a.scheduler:
            client, cluster = Client(a.scheduler), None
        else:
            cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        try:
            table = sweep_dask(tasks, a.starts, a.time, a.seed, client)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
        if a.check:
            same = tables_equal(table, sweep_serial(tasks, a.starts, a.time, a.seed))
            print(f"serial table equal: {same}", file=sys.stderr)
            if not same:
                return 1
    n = len(table["mesh"])
    print(f"{len(tasks)} tasks, {n} disks", file=sys.stderr)
    if a.output:
        if hasattr(table, "to_csv"):
            table.to_csv(a.output, index=False, float_format="%.17g")
        else:
            with open(a.output, "w") as f:
                f.write(",".join(COLUMNS) + "\n")
                for i in range(n):
                    f.write(",".join(repr(table[c][i].item()) if c not in ("mesh", "stop_reason")
                                     else str(table[c][i]) for c in COLUMNS) + "\n")
    else:
        print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
