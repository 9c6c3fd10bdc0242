#!/usr/bin/env python3
"""The refinement study of docs/validation.md: trajectory error of the disk against the smooth
path, per geometry (mesh: the exact polyhedral walk with each field model; smooth: the disk on
each level's reconstructed surface), on regular and irregular meshes of a sphere, a torus and an
ellipsoid. Writes one JSON per run (gyrogauss converge --json) and a Markdown table of errors and
fitted orders to OUT/tables.md.

usage: tools/study/run_study.py [--binary build/src/gyrogauss] [--out out/study] [--levels 4]
"""
import argparse
import json
import os
import subprocess
import sys

SURFACES = [
    ("sphere:R=1", "sphere"),
    ("torus:a=2,b=1", "torus"),
    ("ellipsoid:a=1,b=1.5,c=2", "ellipsoid"),
]
FIELDS = "face,linear,galerkin,jet,exact"


def run(binary, args, path):
    if os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    print("running:", " ".join(args), file=sys.stderr, flush=True)
    out = subprocess.run([binary] + args + ["--json"], check=True, capture_output=True, text=True).stdout
    with open(path, "w") as f:
        f.write(out)
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", default="build/src/gyrogauss")
    ap.add_argument("--out", default="out/study")
    ap.add_argument("--levels", type=int, default=4)
    ap.add_argument("--time", default="5")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for spec, name in SURFACES:
        for irregular in (False, True):
            tag = name + ("-irregular" if irregular else "-regular")
            base = ["converge", spec, "--levels", str(a.levels), "--quantity", "trajectory", "--time", a.time]
            if irregular:
                base.append("--irregular")
            mesh = run(a.binary, base + ["--field", FIELDS], os.path.join(a.out, tag + "-mesh.json"))
            smooth = run(a.binary, base + ["--geometry", "smooth"], os.path.join(a.out, tag + "-smooth.json"))
            for j, geometry in ((mesh, "mesh"), (smooth, "smooth")):
                for m in j["models"]:
                    errs = [L["errors"][m["field"]] for L in j["levels"]]
                    rows.append((tag, geometry, m["field"], errs, m["observed_order"], [L["faces"] for L in j["levels"]]))
    with open(os.path.join(a.out, "tables.md"), "w") as f:
        f.write("| mesh | geometry | field | faces | error at T per level | fitted order |\n")
        f.write("|---|---|---|---|---|---|\n")
        for tag, geometry, field, errs, order, faces in rows:
            f.write("| %s | %s | %s | %s | %s | %s |\n" % (
                tag, geometry, field, "-".join(str(x) for x in (faces[0], faces[-1])),
                ", ".join("%.2e" % e for e in errs), "%.2f" % order if order is not None else "n/a"))
    print(open(os.path.join(a.out, "tables.md")).read())


if __name__ == "__main__":
    main()
