#!/usr/bin/env python3
"""The curvature of a scanned mesh: load it, compute the angle-defect curvature K at
every vertex, check Gauss-Bonnet, and show the histogram of K (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/curvature_of_a_scan.py ../shared/meshes/bunny.ply -o bunny-K.png

Without a path it uses the bunny of the shared meshes beside the clone, else a bundled
mesh. -o writes the figure (PNG); without it the figure is shown (needs a display).
"""
import argparse
import math
import pathlib
import sys

import numpy as np

import gyrogauss as gg

HERE = pathlib.Path(__file__).resolve().parent
DEFAULTS = [HERE.parents[1].parent / "shared" / "meshes" / "bunny.ply", HERE.parents[1] / "meshes" / "torus-irregular.obj"]


def main(argv=None):
    ap = argparse.ArgumentParser(description="Histogram of the angle-defect curvature of a mesh")
    ap.add_argument("mesh", nargs="?", help="mesh file (default: the shared bunny, else a bundled torus)")
    ap.add_argument("--repair", action="store_true", help="repair a broken mesh instead of refusing it")
    ap.add_argument("--bins", type=int, default=120)
    ap.add_argument("-o", "--output", help="PNG to write (default: show the figure)")
    a = ap.parse_args(argv)
    path = a.mesh or next((str(p) for p in DEFAULTS if p.exists()), None)
    if path is None:
        ap.error("no mesh given and no default mesh found")

    mesh = gg.load(path, repair=a.repair)
    info = gg.info(mesh)
    c = gg.curvature(mesh)
    K, A, inner = c["K"], c["area"], ~c["boundary"]
    gb = c["gauss_bonnet"]
    print(f"{path}: {mesh.num_vertices} vertices, {mesh.num_faces} faces, genus {info['genus']}, "
          f"{info['boundary_loops']} boundary loop(s)")
    print(f"Gauss-Bonnet: sum Theta + sum kappa - 2 pi chi = {gb['residual']:.3g} (chi = {gb['euler_characteristic']})")
    # The 1st..99th percentile of K over interior vertices: scans have a few spikes.
    lo, hi = np.percentile(K[inner], [1, 99])
    print(f"K: min {c['K_min']:.4g}, max {c['K_max']:.4g}, 1%..99% [{lo:.4g}, {hi:.4g}]; "
          f"sum of the angle defects {gb['sum_angle_defect']:.6g}, boundary turning "
          f"{gb['sum_boundary_turning']:.6g}, 2 pi chi {2 * math.pi * gb['euler_characteristic']:.6g}")

    import matplotlib
    if a.output:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.hist(np.clip(K[inner], lo, hi), bins=a.bins, weights=A[inner], color="#4477aa")
    ax.axvline(0, color="k", lw=0.6)
    ax.set_xlabel("K = angle defect / vertex area (clipped to the 1st..99th percentile)")
    ax.set_ylabel("vertex area")
    ax.set_title(f"{pathlib.Path(path).name}: discrete Gaussian curvature")
    fig.tight_layout()
    if a.output:
        fig.savefig(a.output, dpi=120)
        print(f"wrote {a.output}")
    else:
        plt.show()
    return 0


if __name__ == "__main__":
    sys.exit(main())
