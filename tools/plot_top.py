#!/usr/bin/python3
"""Plot theta(t) and phi(t) of Lagrange's top: mesh walk, rigid body, quadrature, and
between them the error in theta against the quadrature (mesh minus quadrature, and
rigid body minus quadrature for scale), where the three theta curves hide each other.

Usage: plot_top.py THETA_PHI.csv OUT.png   (the CSV of `gyrogauss top -o`: source,t,theta,phi)
Needs Debian's python3-matplotlib.
"""
import csv
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_top.py THETA_PHI.csv OUT.png")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_top.py: matplotlib is missing (Debian: apt install python3-matplotlib)")
    series = {}
    with open(sys.argv[1], newline="") as f:
        for row in csv.DictReader(f):
            s = series.setdefault(row["source"], ([], [], []))
            s[0].append(float(row["t"]))
            s[1].append(float(row["theta"]))
            s[2].append(float(row["phi"]))
    style = {"quadrature": ("k", "-", 2.5), "rigid_body": ("tab:blue", "--", 1.5), "mesh": ("tab:red", ":", 1.5)}
    fig, (ax1, ax_err, ax2) = plt.subplots(3, 1, sharex=True, figsize=(9, 8.5),
                                           gridspec_kw={"height_ratios": [2, 1.3, 2]})
    for name in ("quadrature", "rigid_body", "mesh"):
        if name not in series:
            continue
        t, th, ph = series[name]
        c, ls, lw = style[name]
        ax1.plot(t, th, color=c, linestyle=ls, linewidth=lw, label=name.replace("_", " "))
        ax2.plot(t, ph, color=c, linestyle=ls, linewidth=lw, label=name.replace("_", " "))
    # The error panel: the quadrature's theta interpolated (linearly) to each track's times.
    if "quadrature" in series:
        tq, thq, _ = series["quadrature"]
        order = sorted(range(len(tq)), key=lambda i: tq[i])
        tq, thq = [tq[i] for i in order], [thq[i] for i in order]

        def interp(x):
            lo, hi = 0, len(tq) - 1
            if x <= tq[0]:
                return thq[0]
            if x >= tq[-1]:
                return thq[-1]
            while hi - lo > 1:
                m = (lo + hi) // 2
                lo, hi = (m, hi) if tq[m] <= x else (lo, m)
            w = (x - tq[lo]) / (tq[hi] - tq[lo]) if tq[hi] > tq[lo] else 0.0
            return thq[lo] + w * (thq[hi] - thq[lo])

        for name in ("mesh", "rigid_body"):
            if name not in series:
                continue
            t, th, _ = series[name]
            c, ls, lw = style[name]
            # Only where the quadrature has samples on both sides (no extrapolation at the ends).
            pts = [(x, a - interp(x)) for x, a in zip(t, th) if tq[0] <= x <= tq[-1]]
            ax_err.plot([p[0] for p in pts], [p[1] for p in pts], color=c, linestyle="-", linewidth=1.2, label=name.replace("_", " ") + " - quadrature")
        ax_err.axhline(0, color="k", linewidth=0.8)
        ax_err.set_ylabel("theta error [rad]")
        ax_err.legend(loc="best", fontsize=8)
        ax_err.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    ax1.set_ylabel("theta [rad]")
    ax2.set_ylabel("phi [rad] (unwrapped)")
    ax2.set_xlabel("t")
    ax1.legend(loc="best")
    ax1.set_title("Lagrange top: disk on a triangle mesh vs rigid body vs quadrature")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
