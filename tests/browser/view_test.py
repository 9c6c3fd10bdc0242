#!/usr/bin/python3
"""The 3D view in a real browser: pages written by `gyrogauss view` for a sphere, a torus
and a real mesh, opened from file:// in headless Chromium (software WebGL, SwiftShader),
read back with --dump-dom. The page writes its errors, the canvas as a PNG and the screen
positions of probe points into its DOM (src/view/view_page.cpp, URL parameters t, snap,
probe, view, up). Checks per page:
  - no console error, no uncaught error, the page reached "ready";
  - the canvas drew the colour map (warm on the sphere, K > 0) and the path's colour at
    the path's visible samples;
  - K's sign on the torus: its outer ring warm, its inner ring cool;
  - the animation: the canvas at two times differs around the disk and nowhere else, and
    a playing page's clock advances (3 s of virtual time).
One --screenshot run checks the real screenshot path too. Exit 77 (ctest: skipped) when
there is no chromium. Usage: view_test.py --binary gyrogauss --out DIR [--meshes DIR]...
"""
import argparse
import base64
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg

W, H = 800, 600
PATH_RGB = (0, 166, 62)  # the first path's colour (#00a63e)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)
    return ok


def chromium():
    for c in ("/usr/bin/chromium", shutil.which("chromium") or "", shutil.which("chromium-browser") or ""):
        if c and os.access(c, os.X_OK):
            return c
    return None


def browser_args(exe, profile):
    return [exe, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
            "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--hide-scrollbars", "--enable-logging=stderr", "--v=0",
            f"--user-data-dir={profile}", f"--window-size={W},{H}"]


def open_page(exe, html, query):
    """Loads html?query, returns (dom text, chromium stderr, seconds)."""
    with tempfile.TemporaryDirectory() as profile:
        url = "file://" + os.path.abspath(html) + "?" + query
        t = time.time()
        p = subprocess.run(browser_args(exe, profile) + ["--dump-dom", url], capture_output=True, text=True,
                           timeout=120)
        return p.stdout, p.stderr, time.time() - t


def element(dom, eid):
    m = re.search(r'<pre id="%s"[^>]*>(.*?)</pre>' % re.escape(eid), dom, re.S)
    return m.group(1) if m else None


def console_errors(stderr):
    return [l for l in stderr.splitlines() if "CONSOLE" in l and ("rror" in l or "Uncaught" in l)]


def load(exe, html, name, times, extra=""):
    """The page frozen at each of times: [(canvas RGB image, probe dict)], seconds, first frame ms."""
    t = ",".join(str(x) for x in times)
    q = f"t={t}&snap=1&probe={extra}"
    dom, err, secs = open_page(exe, html, q)
    title = re.search(r"<title>(.*?)</title>", dom, re.S)
    title = title.group(1) if title else "(no title)"
    errors = (element(dom, "gg-errors") or "").strip()
    check(title == "gyrogauss view: ready" and not errors,
          f"{name} t={t}: page ready without errors (title '{title[:120]}', errors '{errors[:200]}')")
    cons = console_errors(err)
    check(not cons, f"{name} t={t}: no console error ({cons[:2]})")
    snaps = [s for s in (element(dom, "gg-snap") or "").split("\n") if s.startswith("data:image/png;base64,")]
    probes = json.loads(element(dom, "gg-probe") or "[]")
    out = []
    for snap, probe in zip(snaps, probes):
        img = mpimg.imread(io.BytesIO(base64.b64decode(snap.split(",", 1)[1])), format="png")[:, :, :3]
        out.append(((img * 255).round().astype(int), probe))
        with open(html[:-5] + f"-t{probe['t']:g}.png", "wb") as f:  # for a look when a check fails
            f.write(base64.b64decode(snap.split(",", 1)[1]))
    ok = len(out) == len(times) and all(i.shape[0] >= 0.95 * p["height"] and i.shape[1] >= 0.95 * p["width"] for i, p in out)
    check(ok, f"{name} t={t}: the canvas read back at {len(out)} of {len(times)} times")
    ms = re.search(r'data-first-frame-ms="(\d+)"', dom)
    return (out if ok else None), secs, int(ms.group(1)) if ms else None


def near(img, x, y, r, probe=None):
    if probe:  # CSS pixels to canvas pixels
        x, y = x * img.shape[1] / probe["width"], y * img.shape[0] / probe["height"]
    x, y = int(round(x)), int(round(y))
    return img[max(0, y - r):y + r + 1, max(0, x - r):x + r + 1].reshape(-1, 3)


def path_colour_found(img, probe, name):
    w, h = probe["width"], probe["height"]
    pts = [p for p in probe.get("path", []) if p[3] and 3 <= p[0] < w - 3 and 3 <= p[1] < h - 3]
    hits = 0
    for x, y, _, _ in pts:
        px = near(img, x, y, 2, probe)
        if (np.abs(px - np.array(PATH_RGB)).max(axis=1) < 45).any():
            hits += 1
    check(len(pts) >= 5 and hits >= 0.7 * len(pts),
          f"{name}: the path's colour at {hits} of {len(pts)} visible path samples (>= 70%)")


def disk_moves(img_a, probe_a, img_b, probe_b, name):
    diff = np.abs(img_a - img_b).max(axis=2) > 24
    mask = np.zeros_like(diff)
    r = int(max(probe_a.get("disk_radius_px") or 0, probe_b.get("disk_radius_px") or 0)) + 6
    for p in (probe_a, probe_b):
        x, y = int(p["disk"][0] * img_a.shape[1] / p["width"]), int(p["disk"][1] * img_a.shape[0] / p["height"])
        mask[max(0, y - r):y + r + 1, max(0, x - r):x + r + 1] = True
    inside, outside = diff[mask].sum(), diff[~mask].sum()
    check(inside > 0.05 * mask.sum() and outside <= 0.001 * diff.size,
          f"{name}: two times differ where the disk is ({inside} px inside its boxes of r={r}, {outside} outside)")


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
    check(p.returncode == 0, " ".join(os.path.basename(c) if i == 0 else c for i, c in enumerate(cmd))[:160])
    return p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--meshes", action="append", default=[], help="folders to look for bunny.ply / spot.obj in")
    a = ap.parse_args()
    exe = chromium()
    if not exe:
        print("SKIP: no chromium (Debian package chromium; tools/setup.sh installs it): the browser test is skipped")
        return 77
    os.makedirs(a.out, exist_ok=True)
    gg = a.binary
    t_all = time.time()

    # Sphere: K > 0 everywhere (warm), a path with gravity.
    sphere = os.path.join(a.out, "sphere.obj")
    run([gg, "generate", "sphere:R=1", "--resolution", "3", "-o", sphere])
    html = os.path.join(a.out, "sphere.html")
    run([gg, "view", sphere, "--simulate", "--position 1,0,0.2 --velocity 0,1,0.3 --mass 1 --spin-momentum 4 "
         "--time 3 --sample-dt 0.01", "-o", html])
    shots, secs, ms = load(exe, html, "sphere", [0.5, 2.0])
    print(f"     sphere page: first frame {ms} ms after navigation, chromium {secs:.1f} s")
    if shots:
        (img, probe), (img2, probe2) = shots
        bg = (np.abs(img - np.array([238, 240, 243])).max(axis=2) <= 3)
        obj = ~bg
        warm = (img[:, :, 0] > img[:, :, 2] + 30) & obj
        cool = (img[:, :, 2] > img[:, :, 0] + 30) & obj
        check(obj.mean() > 0.2 and warm.sum() > 0.7 * obj.sum() and cool.sum() < 0.01 * obj.sum(),
              f"sphere: the colour map's warm colour on the mesh (object {obj.mean():.2f} of the canvas, "
              f"warm {warm.sum()}, cool {cool.sum()})")
        path_colour_found(img, probe, "sphere")
        disk_moves(img, probe, img2, probe2, "sphere")

    # Torus from above: outer ring warm (K > 0), inner ring cool (K < 0).
    torus = os.path.join(a.out, "torus.obj")
    run([gg, "generate", "torus:a=2,b=1", "--resolution", "48", "-o", torus])
    html = os.path.join(a.out, "torus.html")
    run([gg, "view", torus, "--simulate", "--position 2,0,1.0 --velocity 0,1,0 --mass 1 --spin-momentum 1.5 "
         "--time 6 --sample-dt 0.01", "-o", html])
    import math
    probes = []
    for k in range(8):
        u = 2 * math.pi * (k + 0.5) / 8
        for v in (math.pi / 4, 3 * math.pi / 4):
            rr = 2 + math.cos(v)
            probes.append(f"{rr * math.cos(u):.6f},{rr * math.sin(u):.6f},{math.sin(v):.6f}")
    shots, _, _ = load(exe, html, "torus", [1.0, 3.0], ";".join(probes) + "&view=0,0.02,1&up=0,1,0")
    if shots:
        (img, probe), (img2, probe2) = shots
        outer_ok = inner_ok = 0
        for i, p in enumerate(probe["points"]):
            px = near(img, p[0], p[1], 2, probe).mean(axis=0)
            if i % 2 == 0:
                outer_ok += px[0] > px[2] + 30
            else:
                inner_ok += px[2] > px[0] + 30
        check(outer_ok >= 7 and inner_ok >= 7,
              f"torus: outer ring warm at {outer_ok} of 8 probes, inner ring cool at {inner_ok} of 8")
        path_colour_found(img, probe, "torus")
        disk_moves(img, probe, img2, probe2, "torus")

    # A real mesh: bunny.ply or spot.obj from the shared meshes, else a bundled one.
    real = None
    for d in a.meshes:
        for n in ("spot.obj", "bunny.ply"):
            if os.path.exists(os.path.join(d, n)):
                real = real or os.path.join(d, n)
    if real is None:
        for d in a.meshes:
            if os.path.exists(os.path.join(d, "ellipsoid.obj")):
                real = os.path.join(d, "ellipsoid.obj")
        print(f"note: no shared spot.obj or bunny.ply (no ../shared/meshes); the bundled {real} stands in")
    if real is None:
        print("SKIP (part): no mesh file for the real-mesh page")
    else:
        html = os.path.join(a.out, "real.html")
        # A start in the middle of the bounding box: simulate takes its closest point on the mesh.
        # The start in front of the mesh as the page sees it (y up): simulate takes its closest point.
        info = json.loads(run([gg, "info", real, "--json"]).stdout or "{}")
        lo, hi = np.array(info["bbox_min"]), np.array(info["bbox_max"])
        c, d = (lo + hi) / 2, np.linalg.norm(hi - lo)
        vd = np.array([1.0, 0.3, 0.45]) / np.linalg.norm([1.0, 0.3, 0.45])  # the page's view direction below
        start = c + 0.8 * d * vd
        opts = (f"--position {start[0]:.6g},{start[1]:.6g},{start[2]:.6g} --velocity {0.5 * d:.6g},0,0 --mass 1 "
                f"--spin-momentum {0.5 / d:.6g} --time 2 --sample-dt 0.004")
        run([gg, "view", real, "--simulate", opts, "-o", html])
        name = os.path.basename(real)
        shots, secs, ms = load(exe, html, name, [0.5, 1.5], "&view=1,0.3,0.45&up=0,1,0")
        print(f"     {name} page: first frame {ms} ms, chromium {secs:.1f} s")
        if shots:
            (img, probe), (img2, probe2) = shots
            path_colour_found(img, probe, name)
            disk_moves(img, probe, img2, probe2, name)

    # Playing (no t=): the animation loop runs; after 3 s of the browser's virtual time the
    # page's clock has moved on from the start, with no error on the way.
    def play(html):
        """The page after 3 s of virtual time: (its clock as text or None, its title, console errors)."""
        with tempfile.TemporaryDirectory() as profile:
            p = subprocess.run(browser_args(exe, profile) + ["--virtual-time-budget=3000", "--dump-dom", "file://" +
                               os.path.abspath(html)], capture_output=True, text=True, timeout=120)
        m = re.search(r'<span id="time">t = ([0-9.e+-]+) of', p.stdout)
        title = re.search(r"<title>(.*?)</title>", p.stdout, re.S)
        return (m.group(1) if m else None), (title.group(1) if title else None), console_errors(p.stderr)

    t, title, errors = play(os.path.join(a.out, "torus.html"))
    check(t is not None and float(t) > 0 and title == "gyrogauss view: ready" and not errors,
          f"torus playing: the clock advanced to t = {t or '?'} without errors")

    # Frame timestamps behind the clock the page read at load (a frame's timestamp is when
    # it began, which can precede the page's own performance.now()): the clock must not step
    # back. The same page with every frame's timestamp put 1 s early; it showed
    # t = -0.039 once when the first frame came early by chance, and t < 0 every time here
    # before the page clamped the step.
    with open(os.path.join(a.out, "torus.html")) as f:
        page = f.read()
    early = "<script>{const raf = window.requestAnimationFrame.bind(window); " \
            "window.requestAnimationFrame = cb => raf(ts => cb(ts - 1000));}</script>"
    check("<head>" in page, "torus page: has a <head> to put the early-frame script in")
    behind = os.path.join(a.out, "torus_early_frames.html")
    with open(behind, "w") as f:
        f.write(page.replace("<head>", "<head>" + early, 1))
    t, title, errors = play(behind)
    check(t is not None and float(t) > 0 and not errors,
          f"torus playing, frames timed 1 s early: the clock advanced to t = {t or '?'}")

    # The real screenshot path (what tools/make-pictures.sh uses) on the sphere page.
    shot = os.path.join(a.out, "sphere.png")
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run(browser_args(exe, profile) + [f"--screenshot={shot}", "file://" +
                       os.path.abspath(os.path.join(a.out, "sphere.html")) + "?t=0.5"],
                       capture_output=True, timeout=120)
    ok = os.path.exists(shot)
    if ok:
        s = (mpimg.imread(shot)[:, :, :3] * 255).round().astype(int)
        ok = s.shape[1] == W and ((s[:, :, 0] > s[:, :, 2] + 30).mean() > 0.1)
    check(ok, "sphere: chromium --screenshot shows the warm mesh")
    print(f"browser test: {time.time() - t_all:.1f} s")
    if failures:
        print("FAIL: " + "; ".join(failures))
        return 1
    print("all browser checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
