#!/usr/bin/env python3
"""Times the whole `locstudio-batch evaluate` process (start-up included).

Runs the candidate binary and a baseline binary alternately, RUNS times each,
on the same inputs, and prints the median wall and CPU (user + system) time
of each and the candidate / baseline ratio. Alternating in one invocation
keeps the ratio meaningful on a shared, noisy machine.

  bench/time_evaluate.py --baseline /tmp/locstudio-batch-before [--bin build/bin/locstudio-batch]
                         [--runs 9] [--gt GT] [--est EST]

Defaults: the TUM fr2/desk ground truth (20 957 poses) against itself (every
pose pairs), SE(3) alignment and RPE over 1 s (the evaluate defaults). The
baseline may be any locstudio-batch build, e.g. one of an older commit. With
--startup, each binary is also timed on `--version`, what start-up alone
costs.
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.realpath(os.environ.get("LOCSTUDIO_DATA_DIR", os.path.join(REPO, "..", "shared", "data")))
GT = os.path.join(DATA, "tum", "groundtruth", "rgbd_dataset_freiburg2_desk-groundtruth.txt")


def run_once(argv):
    """Wall and CPU seconds of one child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", default=os.path.join(REPO, "build", "bin", "locstudio-batch"))
    p.add_argument("--baseline", required=True, help="the locstudio-batch to compare against")
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--gt", default=GT)
    p.add_argument("--est", default=None, help="estimate (default: the ground truth itself)")
    p.add_argument("--startup", action="store_true", help="also time `--version` of each binary")
    a = p.parse_args()
    est = a.est or a.gt
    out = tempfile.mkdtemp(prefix="locstudio-time-evaluate-")
    cases = {"evaluate": lambda b: [b, "evaluate", "--gt", a.gt, "--est", est, "--out", out]}
    if a.startup:
        cases["--version"] = lambda b: [b, "--version"]
    print(f"{a.runs} alternating runs each; gt {a.gt}; est {est}")
    print("| case | binary | median wall s | median CPU s |")
    print("|---|---|---|---|")
    for name, make in cases.items():
        times = {"candidate": [], "baseline": []}
        for _ in range(a.runs):
            times["candidate"].append(run_once(make(a.bin)))
            times["baseline"].append(run_once(make(a.baseline)))
        med = {k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v)) for k, v in times.items()}
        for k in ("baseline", "candidate"):
            print(f"| {name} | {k} | {med[k][0]:.3f} | {med[k][1]:.3f} |")
        print(f"| {name} | candidate / baseline | {med['candidate'][0] / med['baseline'][0]:.2f} | "
              f"{med['candidate'][1] / med['baseline'][1]:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
