#!/usr/bin/python3
"""Runs gyrogauss on the bad-input corpus of make_corpus.py.

    run_corpus.py --binary PATH --out DIR [--timeout SECONDS] [--filter SUBSTRING] [--jobs N]

Generates the corpus into DIR (DIR/files, DIR/manifest.json; DIR/out/CASE/out is the
scratch directory of each case, emptied first), runs every case (N at a time, default the number
of CPUs; the lines keep the manifest's order) and prints one line per case:

    PASS           name
    FAIL           name: why (signal, hang, exit code, message, sanitizer report)
    SKIPPED-known  name: reason (the manifest marks the case "known_bad"; it is run, and
                   counts neither as a pass nor as a failure)
    FIXED-known    name: a known_bad case that passes now (its mark should be dropped)

A case fails when the program is killed by a signal, runs longer than the timeout
(default 60 s: 'hang'), exits with a code other than the expected one, writes a stderr
that does not match the case's regex (re.search, multi-line), writes a sanitizer report
(AddressSanitizer, LeakSanitizer, UndefinedBehaviorSanitizer "runtime error:"), says
"internal error" (a std::exception that no check turned into a message), or, refusing,
writes anything to stdout (CLI.md: messages go to stderr). Exit status 1
if any case failed (they are listed again at the end), else 0. Works unchanged on a
sanitizer build: the sanitizers' own options are left as the environment sets them.

Standard library only (run by /usr/bin/python3 from ctest).
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_corpus  # noqa: E402

SANITIZER = re.compile(r"ERROR: (Address|Leak|Memory|Thread|UndefinedBehavior)Sanitizer|runtime error:|"
                       r"SUMMARY: \w+Sanitizer")


def expand(arg, binary, files, out):
    return arg.replace("{bin}", binary).replace("{files}", files).replace("{out}", out)


def tail(text, n=300):
    text = text.strip().replace("\n", " | ")
    return text if len(text) <= n else text[:n] + "..."


def run_case(case, binary, files, out, timeout):
    argv = [expand(a, binary, files, out) for a in case["argv"]]
    start = time.monotonic()
    try:
        p = subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=timeout, cwd=out)
    except subprocess.TimeoutExpired:
        return "hang: no exit after %g s" % timeout, time.monotonic() - start
    elapsed = time.monotonic() - start
    stderr = p.stderr.decode("utf-8", "replace")
    if p.returncode < 0:
        return "signal %d; stderr: %s" % (-p.returncode, tail(stderr)), elapsed
    if SANITIZER.search(stderr):
        return "sanitizer report: %s" % tail(stderr[SANITIZER.search(stderr).start():], 600), elapsed
    if "internal error" in stderr:
        return "internal error (an unchecked exception): %s" % tail(stderr), elapsed
    if p.returncode != case["exit"]:
        return "exit %d, expected %d; stderr: %s" % (p.returncode, case["exit"], tail(stderr)), elapsed
    if not re.search(case["stderr"], stderr, re.MULTILINE):
        return "stderr does not match /%s/: %s" % (case["stderr"], tail(stderr) or "(empty)"), elapsed
    if case["exit"] != 0 and p.stdout.strip():
        return "a refusal wrote to stdout (messages go to stderr): %s" % tail(p.stdout.decode("utf-8", "replace")), \
            elapsed
    return None, elapsed


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", required=True, help="the gyrogauss program")
    ap.add_argument("--out", required=True, help="directory for the corpus and the cases' scratch files")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per case (default 60)")
    ap.add_argument("--filter", default="", help="run only the cases whose name contains this")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="cases run at a time (default: CPUs)")
    args = ap.parse_args()

    binary = os.path.abspath(args.binary)
    if not os.access(binary, os.X_OK):
        print("FAIL: %s is not an executable" % binary)
        return 1
    outdir = os.path.abspath(args.out)
    shutil.rmtree(os.path.join(outdir, "files"), ignore_errors=True)
    if make_corpus.main(["make_corpus.py", outdir]) != 0:
        print("FAIL: make_corpus.py failed")
        return 1
    with open(os.path.join(outdir, "manifest.json")) as f:
        cases = json.load(f)["cases"]
    files = os.path.join(outdir, "files")
    scratch = os.path.join(outdir, "out")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)

    failed, skipped, passed = [], [], 0
    width = max(len(c["name"]) for c in cases)
    total_start = time.monotonic()
    chosen = [c for c in cases if not args.filter or args.filter in c["name"]]

    def run(case):  # each case in its own scratch directory: cases run side by side
        own = os.path.join(scratch, case["name"], "out")  # named out: some messages are matched on it
        os.makedirs(own)
        return run_case(case, binary, files, own, args.timeout)

    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for case, (why, elapsed) in zip(chosen, pool.map(run, chosen)):
            if "known_bad" in case:
                # Run anyway: say so when the program has been fixed, so the mark can go.
                skipped.append(case["name"])
                if why is None:
                    print("FIXED-known    %s: passes now; drop its known_bad mark (%s)" % (case["name"],
                                                                                         case["known_bad"]), flush=True)
                else:
                    print("SKIPPED-known  %s: %s [today: %s]" % (case["name"], case["known_bad"], why), flush=True)
                continue
            if why is None:
                passed += 1
                print("PASS           %-*s %6.2f s" % (width, case["name"], elapsed), flush=True)
            else:
                failed.append(case["name"])
                print("FAIL           %s: %s" % (case["name"], why), flush=True)
    print("%d passed, %d failed, %d skipped (known bad) in %.1f s" %
          (passed, len(failed), len(skipped), time.monotonic() - total_start))
    if failed:
        print("failed cases:\n  " + "\n  ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
