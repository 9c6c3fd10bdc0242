#!/usr/bin/env python3
"""Spinning disks on a torus: one path in detail with simulate() and a spray of disks from
one point with simulate_many(), drawn over the torus coloured by its curvature
(docs/python.md). On the outer equator K > 0, on the inner one K < 0: the disk, a charge
L in the field K, curls one way outside and the other way inside.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/disk_on_a_torus.py -o torus-paths.png
"""
import argparse
import sys

import numpy as np

import gyrogauss as gg


def main(argv=None):
    ap = argparse.ArgumentParser(description="Paths of the spinning disk on a torus")
    ap.add_argument("--resolution", type=int, default=64, help="segments of the generated torus (default 64)")
    ap.add_argument("--L", type=float, default=3.0, help="spin momentum (the charge; default 3)")
    ap.add_argument("--time", type=float, default=6.0, help="walk time (default 6)")
    ap.add_argument("--disks", type=int, default=24, help="disks of the spray (default 24)")
    ap.add_argument("-o", "--output", help="PNG to write (default: show the figure)")
    a = ap.parse_args(argv)

    mesh = gg.generate("torus:a=2,b=1", a.resolution, irregular=True)
    K = gg.curvature(mesh)["K"]
    one = gg.simulate(mesh, [3.0, 0.0, 0.0], [0.0, 1.0, 0.6], 1.0, a.L, time=a.time, sample_dt=a.time / 600)
    p = one["path"]
    print(f"one disk: {one['crossings']} crossings, stopped by {one['stop_reason']}, "
          f"energy error {one['max_relative_energy_error']:.2g}, final face {one['final']['face']}")

    angles = np.linspace(0, 2 * np.pi, a.disks, endpoint=False)
    starts = np.tile([[2.0 + np.cos(0.5), 0.0, np.sin(0.5)]], (a.disks, 1))
    velocities = np.column_stack([np.cos(angles) * -np.sin(0.5), np.sin(angles), np.cos(angles) * np.cos(0.5)])
    if hasattr(gg, "simulate_many"):
        many = gg.simulate_many(mesh, starts, velocities, 1.0, a.L, time=a.time / 3)
        ends = many["final_position"]
        print(f"spray: {a.disks} disks, {int(many['crossings'].sum())} crossings in all")
    else:
        ends = np.array([gg.simulate(mesh, s, v, 1.0, a.L, time=a.time / 3, path=False)["final"]["position"]
                         for s, v in zip(starts, velocities)])

    import matplotlib
    if a.output:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import cm, colors
    V, F = mesh.vertices, mesh.faces
    fig = plt.figure(figsize=(12, 5.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    norm = colors.TwoSlopeNorm(vcenter=0.0, vmin=K.min(), vmax=K.max())
    face_K = K[F].mean(axis=1)
    surf = ax.plot_trisurf(V[:, 0], V[:, 1], V[:, 2], triangles=F, linewidth=0, alpha=0.35, shade=False)
    surf.set_facecolor(cm.coolwarm(norm(face_K)))
    ax.plot(*p["positions"].T, color="k", lw=1.0, label=f"one disk, L = {a.L}")
    ax.scatter(*starts[0], color="g", s=30, label="spray start")
    ax.scatter(*ends.T, color="m", s=8, label="spray ends")
    ax.set_box_aspect((1, 1, 0.35))
    ax.set_axis_off()
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("torus a=2, b=1 coloured by K (red > 0, blue < 0)")
    ax2 = fig.add_subplot(1, 2, 2)
    ax2.plot(p["t"], (p["energy"] - p["energy"][0]) / p["energy"][0], lw=0.8, label="relative energy change")
    ax2.plot(p["t"], np.unwrap(p["psi"]) / (10 * a.L), lw=0.8, label="spin angle psi / (10 L) (in the face frame: steps at crossings)")
    ax2.set_xlabel("t")
    ax2.legend(fontsize=8)
    ax2.set_title("along the path")
    fig.tight_layout()
    if a.output:
        fig.savefig(a.output, dpi=110)
        print(f"wrote {a.output}")
    else:
        plt.show()
    return 0


if __name__ == "__main__":
    sys.exit(main())
