#!/usr/bin/python3
"""Log-log plot of a convergence study (gyrogauss converge --plot).

usage: plot_converge.py TABLE.csv OUT.png TITLE
TABLE.csv has the header series,level,resolution,faces,h,error,observed_order.
One line per series (field model), with reference slopes 1 and 2.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    table, out, title = sys.argv[1:]
    series = {}
    with open(table) as f:
        for row in csv.DictReader(f):
            h, e = float(row["h"]), float(row["error"])
            series.setdefault(row["series"], []).append((h, e))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    hs = [h for pts in series.values() for h, _ in pts]
    es = [e for pts in series.values() for _, e in pts if e > 0]
    for name, pts in series.items():
        pts = [(h, e) for h, e in pts if e > 0]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
    if hs and es:
        h0, h1, e0 = max(hs), min(hs), max(es)
        for slope, style in ((1, ":"), (2, "--")):
            ax.loglog([h0, h1], [e0, e0 * (h1 / h0) ** slope], "k" + style, lw=0.8, label=f"slope {slope}")
    ax.set_xlabel("mean edge length h")
    ax.set_ylabel("error")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
