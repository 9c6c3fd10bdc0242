#!/usr/bin/python3
"""Plot of `gyrogauss compare --plot`: the mesh and smooth trajectories of each field
model over the mesh, its faces coloured by the exact Gaussian curvature K of the
analytic surface (docs/model.md section 8).

usage: plot_compare.py TRAJECTORIES.csv MESH.csv OUT.png [TITLE]
  TRAJECTORIES.csv: field,side,t,x,y,z  (side: mesh | smooth)
  MESH.csv:         kind,a,b,c,K  rows "v,x,y,z,K" (K at the vertex's closest point)
                    and "f,i,j,k," (a triangle)
Run with Debian's /usr/bin/python3 and python3-matplotlib.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import cm, colors  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def main(argv):
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    traj_path, mesh_path, out_path = argv[1:4]
    title = argv[4] if len(argv) > 4 else ""
    verts, ks, tris = [], [], []
    with open(mesh_path, newline="") as f:
        for row in csv.DictReader(f):
            if row["kind"] == "v":
                verts.append((float(row["a"]), float(row["b"]), float(row["c"])))
                ks.append(float(row["K"]))
            elif row["kind"] == "f":
                tris.append((int(row["a"]), int(row["b"]), int(row["c"])))
    paths = {}
    with open(traj_path, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["field"], row["side"])
            paths.setdefault(key, []).append((float(row["x"]), float(row["y"]), float(row["z"])))

    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    kmin, kmax = min(ks), max(ks)
    if kmax - kmin < 1e-12:
        kmin, kmax = kmin - 0.5, kmax + 0.5
    norm = colors.Normalize(vmin=kmin, vmax=kmax)
    cmap = matplotlib.colormaps["coolwarm"] if hasattr(matplotlib, "colormaps") else cm.get_cmap("coolwarm")
    polys = [[verts[i] for i in t] for t in tris]
    face_k = [(ks[t[0]] + ks[t[1]] + ks[t[2]]) / 3 for t in tris]
    coll = Poly3DCollection(polys, facecolors=cmap(norm(face_k)), edgecolors=(0, 0, 0, 0.08),
                            linewidths=0.2, alpha=0.35)
    ax.add_collection3d(coll)
    styles = {"mesh": "-", "smooth": "--"}
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fields = sorted({k[0] for k in paths})
    # The smooth path does not depend on the field model: drawn once (the longest copy,
    # since a walk stopped at a boundary cuts its copy short).
    smooth = max((paths[k] for k in paths if k[1] == "smooth"), key=len, default=None)
    if smooth:
        xs, ys, zs = zip(*smooth)
        ax.plot(xs, ys, zs, styles["smooth"], color="k", linewidth=1.4, label="smooth")
    for i, field in enumerate(fields):
        pts = paths.get((field, "mesh"))
        if not pts:
            continue
        xs, ys, zs = zip(*pts)
        ax.plot(xs, ys, zs, styles["mesh"], color=palette[i % len(palette)], linewidth=1.4,
                label=f"{field} (mesh)")
    xs, ys, zs = zip(*verts)
    lo = min(min(xs), min(ys), min(zs))
    hi = max(max(xs), max(ys), max(zs))
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_zlim(lo, hi)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.6, label="K (exact)")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(title)
    fig.savefig(out_path, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
