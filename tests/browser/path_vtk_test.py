#!/usr/bin/python3
"""simulate -o PATH.vtk / PATH.ply read back by VTK (Debian's python3-vtk9: the reader
ParaView uses): the point count, the one polyline's connectivity 0..n-1 (the PLY's edges
i, i+1), and the point data t, psi, energy, face against the CSV of the same run, for
several runs (mesh walks with and without --sample-dt, vertex passes, a smooth walk).
Exit 77 (ctest: skipped) without python3-vtk9.
Usage: path_vtk_test.py --binary gyrogauss --out DIR"""
import argparse
import os
import subprocess
import sys

import numpy as np

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:
    print("SKIP: no python3-vtk9 (Debian package python3-vtk9): the VTK read-back test is skipped")
    sys.exit(77)

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    gg = a.binary
    sphere = os.path.join(a.out, "sphere.obj")
    torus = os.path.join(a.out, "torus.obj")
    subprocess.run([gg, "generate", "sphere:R=1", "--resolution", "3", "-o", sphere], check=True)
    subprocess.run([gg, "generate", "torus:a=2,b=1", "--resolution", "24", "--irregular", "--seed", "3", "-o", torus],
                   check=True)
    runs = [
        (sphere, "--position 1,0,0 --velocity 0,1,0.2 --mass 1 --spin-momentum 2 --time 4"),
        (sphere, "--position 0,1,0 --velocity 1,0,0.5 --mass 2 --spin-momentum -1 --time 3 --sample-dt 0.05 --gravity 0,0,-1"),
        (torus, "--position 3,0,0 --velocity 0,1,0.5 --mass 1 --spin-momentum 1 --crossings 500"),
        (torus, "--position 3,0,0 --velocity 0,1,0.5 --mass 1 --spin-momentum 1 --time 2 --geometry smooth"),
    ]
    for k, (mesh, opts) in enumerate(runs):
        base = os.path.join(a.out, f"run{k}")
        for ext in ("csv", "vtk", "ply"):
            p = subprocess.run([gg, "simulate", mesh] + opts.split() + ["-o", f"{base}.{ext}"], capture_output=True,
                               text=True)
            check(p.returncode == 0, f"run {k}: simulate -o .{ext} ({p.stderr.strip()[:200]})")
        csv = np.genfromtxt(f"{base}.csv", delimiter=",", names=True)
        n = len(csv)
        # VTK legacy polydata
        r = vtk.vtkPolyDataReader()
        r.SetFileName(f"{base}.vtk")
        r.ReadAllScalarsOn()  # as ParaView does (the reader otherwise keeps the first SCALARS only)
        r.ReadAllVectorsOn()
        r.Update()
        pd = r.GetOutput()
        check(pd.GetNumberOfPoints() == n, f"run {k}: VTK has {pd.GetNumberOfPoints()} points, CSV {n} rows")
        lines = pd.GetLines()
        ids = vtk_to_numpy(lines.GetConnectivityArray()) if lines.GetNumberOfCells() else np.array([])
        check(lines.GetNumberOfCells() == 1 and np.array_equal(ids, np.arange(n)),
              f"run {k}: VTK has one polyline 0..{n - 1} ({lines.GetNumberOfCells()} lines)")
        pts = vtk_to_numpy(pd.GetPoints().GetData())
        check(np.array_equal(pts, np.stack([csv["x"], csv["y"], csv["z"]], axis=1)), f"run {k}: VTK points = CSV x,y,z")
        for name in ("t", "psi", "energy", "face"):
            arr = pd.GetPointData().GetArray(name)
            ok = arr is not None and np.array_equal(vtk_to_numpy(arr).astype(float), csv[name])
            check(ok, f"run {k}: VTK point data '{name}' = CSV column")
        vel = pd.GetPointData().GetArray("velocity")
        check(vel is not None and np.array_equal(vtk_to_numpy(vel), np.stack([csv["vx"], csv["vy"], csv["vz"]], axis=1)),
              f"run {k}: VTK point vectors 'velocity' = CSV vx,vy,vz")
        # PLY: VTK's reader takes the vertices and their properties; the edges by hand.
        r = vtk.vtkPLYReader()
        r.SetFileName(f"{base}.ply")
        r.Update()
        ply = r.GetOutput()
        check(ply.GetNumberOfPoints() == n, f"run {k}: PLY has {ply.GetNumberOfPoints()} vertices, CSV {n} rows")
        pts = vtk_to_numpy(ply.GetPoints().GetData()).astype(float)
        check(np.allclose(pts, np.stack([csv["x"], csv["y"], csv["z"]], axis=1), rtol=1e-6, atol=1e-6),
              f"run {k}: PLY vertices = CSV x,y,z (VTK reads them as float)")
        with open(f"{base}.ply") as f:
            text = f.read()
        header, body = text.split("end_header\n", 1)
        rows = body.splitlines()
        check(f"element vertex {n}\n" in header and f"element edge {n - 1}\n" in header and len(rows) == 2 * n - 1,
              f"run {k}: PLY header: {n} vertices, {n - 1} edges")
        props = [l.split()[2] for l in header.splitlines() if l.startswith("property") and "vertex" not in l.split()[2]]
        vals = np.array([[float(x) for x in l.split()] for l in rows[:n]])
        for name in ("t", "psi", "energy", "face"):
            check(np.array_equal(vals[:, props.index(name)], csv[name]), f"run {k}: PLY property '{name}' = CSV column")
        edges = np.array([[int(x) for x in l.split()] for l in rows[n:]]).reshape(-1, 2)
        check(np.array_equal(edges, np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)),
              f"run {k}: PLY edges (i, i+1)")
    if failures:
        print("FAIL: " + "; ".join(failures))
        return 1
    print("all VTK / PLY checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
