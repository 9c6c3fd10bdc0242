#!/usr/bin/python3
"""Plot theta(t) and phi(t) of Lagrange's top: mesh walk, rigid body, quadrature.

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
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    for name in ("quadrature", "rigid_body", "mesh"):
        if name not in series:
            continue
        t, th, ph = series[name]
        c, ls, lw = style[name]
        ax1.plot(t, th, color=c, linestyle=ls, linewidth=lw, label=name.replace("_", " "))
        ax2.plot(t, ph, color=c, linestyle=ls, linewidth=lw, label=name.replace("_", " "))
    ax1.set_ylabel("theta [rad]")
    ax2.set_ylabel("phi [rad] (unwrapped)")
    ax2.set_xlabel("t")
    ax1.legend(loc="best")
    ax1.set_title("Lagrange top: disk on a triangle mesh vs rigid body vs quadrature")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
