#!/usr/bin/env python3
"""The Python module's overhead against the same work in C++ (issue 14: at most 5%).

    cmake --build BUILD --target gyrogauss gyrogauss_python bench_python_overhead
    PYTHONPATH=BUILD/python /usr/bin/python3 tools/bench/python_overhead.py --build BUILD

Makes (once) the 1.31M-face mesh `gyrogauss generate sphere:R=1 --resolution 8`, draws
--disks seeded random starts near it, then times, as minimum over --reps runs each:
  curvature      gyrogauss.curvature(mesh) against compute_curvature (bench_python_overhead);
  simulate_many  gyrogauss.simulate_many(mesh, P, V, 1, 1, time=T, threads=N) against the same
                 field model + walk surface + simulate_many in C++ (the start index built
                 once on both sides: the Python Mesh keeps it between calls).
Times are CPU time of the calling thread on both sides (time.thread_time, and
CLOCK_THREAD_CPUTIME_ID in C++), so that other jobs on a shared machine do not count; hence
--threads 1 (the default) for the measurement. The overhead is Python / C++ of the minima,
C++ being the same library calls without the binding run in the same process
(gyrogauss._cpp_baseline: same allocator and page state, same data); the separate C++
program's figure is printed beside it (on this project's VM it came out slower than both,
by 15-25%: first-touch page faults depend on the process's allocator state). The runs
alternate (--rounds). Prints a table and one JSON line.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import gyrogauss as gg


def best_of(reps, fn):
    best = float("inf")
    for _ in range(reps):
        t0 = time.thread_time()
        fn()
        best = min(best, time.thread_time() - t0)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default="build", help="build directory (has src/gyrogauss, tools/bench/...)")
    ap.add_argument("--mesh", help="mesh file (default: BUILD/sphere8.ply, generated if absent)")
    ap.add_argument("--disks", type=int, default=10000)
    ap.add_argument("--time", type=float, default=0.2, help="walk time of each disk (default 0.2)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--reps", type=int, default=3, help="runs per round and side (default 3)")
    ap.add_argument("--rounds", type=int, default=2, help="alternations C++ / Python (default 2)")
    a = ap.parse_args()
    build = pathlib.Path(a.build)
    bench = build / "tools" / "bench" / "bench_python_overhead"
    mesh_path = pathlib.Path(a.mesh) if a.mesh else build / "sphere8.ply"
    if not mesh_path.exists():
        subprocess.run([str(build / "src" / "gyrogauss"), "generate", "sphere:R=1", "--resolution", "8",
                        "-o", str(mesh_path)], check=True)
    mesh = gg.load(str(mesh_path))
    rng = np.random.default_rng(1)
    F = mesh.faces.astype(np.int64)
    f = rng.integers(0, len(F), a.disks)
    b = rng.dirichlet([1, 1, 1], a.disks)
    P = np.einsum("ki,kij->kj", b, mesh.vertices[F[f]])
    d = rng.standard_normal((a.disks, 3))
    V = d / np.linalg.norm(d, axis=1)[:, None]
    with tempfile.NamedTemporaryFile(suffix=".bin", delete=False) as tmp:
        tmp.write(np.ascontiguousarray(np.hstack([P, V])).tobytes())
        starts = tmp.name
    P, V = np.ascontiguousarray(P), np.ascontiguousarray(V)
    have_many = hasattr(gg, "simulate_many")
    if have_many:
        gg.simulate_many(mesh, P[:10], V[:10], 1.0, 1.0, time=a.time, threads=a.threads)  # builds the index

    cpp = {"curvature_s": float("inf"), "simulate_many_s": float("inf")}
    py = {"curvature_s": float("inf"), "simulate_many_s": float("inf")}
    inproc = {"curvature_s": float("inf"), "simulate_many_s": float("inf")}
    crossings_py = None
    for _ in range(a.rounds):
        # The same library calls without the binding, in this process (gyrogauss._cpp_baseline).
        if hasattr(gg, "_cpp_baseline"):
            for _ in range(a.reps):
                inproc["curvature_s"] = min(inproc["curvature_s"], gg._cpp_baseline(mesh, "curvature"))
                inproc["simulate_many_s"] = min(inproc["simulate_many_s"], gg._cpp_baseline(
                    mesh, "simulate_many", P, V, a.time, a.threads))
        out = subprocess.run([str(bench), str(mesh_path), starts, str(a.time), str(a.reps), str(a.threads)],
                             check=True, capture_output=True, text=True).stdout
        r = json.loads(out)
        cpp["curvature_s"] = min(cpp["curvature_s"], r["curvature_s"])
        cpp["simulate_many_s"] = min(cpp["simulate_many_s"], r["simulate_many_s"])
        crossings_cpp = r["crossings"]
        py["curvature_s"] = min(py["curvature_s"], best_of(a.reps, lambda: gg.curvature(mesh)))
        if have_many:
            res = {}

            def many():
                res["r"] = gg.simulate_many(mesh, P, V, 1.0, 1.0, time=a.time, threads=a.threads)

            py["simulate_many_s"] = min(py["simulate_many_s"], best_of(a.reps, many))
            crossings_py = int(res["r"]["crossings"].sum())
    os.unlink(starts)
    if have_many and crossings_py != crossings_cpp:
        print(f"the two sides did different work: {crossings_py} vs {crossings_cpp} crossings", file=sys.stderr)
        return 1
    print(f"mesh {mesh_path} ({mesh.num_faces} faces), {a.disks} disks for T = {a.time} on {a.threads} thread(s), "
          f"best of {a.reps} x {a.rounds}")
    result = {"faces": mesh.num_faces, "disks": a.disks, "time": a.time, "threads": a.threads,
              "crossings": crossings_cpp}
    for key in ("curvature_s", "simulate_many_s"):
        ratio = py[key] / cpp[key] if cpp[key] == cpp[key] else float("nan")
        ratio_in = py[key] / inproc[key]
        print(f"  {key[:-2]:14s} Python {py[key]:.4f} s | same calls in C++ in this process {inproc[key]:.4f} s: "
              f"overhead {100 * (ratio_in - 1):+.1f}% | C++ program {cpp[key]:.4f} s: {100 * (ratio - 1):+.1f}%")
        result[key[:-2]] = {"python_s": py[key], "cpp_in_process_s": inproc[key], "overhead": ratio_in - 1,
                            "cpp_program_s": cpp[key], "overhead_vs_program": ratio - 1}
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
