#!/usr/bin/env python3
"""Runs the fixed set of runs whose outputs a refactor must leave byte for byte the same.

Usage: scripts/output_identity.py BUILD_DIR OUT_DIR [--compare REF_DIR]

Writes OUT_DIR/<run>/ for each run (6 s scheme 1 and scheme 2, steady_cut on both rigs, the
fault study, modal) and, with --compare, compares every file the runs are checked on with
REF_DIR's copy byte for byte (as cmp does) and prints one line per file. A JSON file that
differs is compared again without its wall-clock fields (TIMING_KEYS: how long a step took,
which no two runs share) and with the checkout's folder cut from the paths into models/
(CHECKOUT_PATH), and reported as "identical but for timing" when that is all. Exit 0
when every compared file is identical (but for timing), 1 otherwise, 2 when a run fails.
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODEL = os.path.join(ROOT, "models", "shearer.urdf")
RIG = os.path.join(ROOT, "models", "test_rig.urdf")

# (run name, executable, arguments, files compared)
RUNS = [
    ("scheme1", "scheme1", ["--duration", "6", "--no-figures", "--no-progress"],
     ["timeseries.csv", "*.stft", "model_resolved.urdf"]),
    ("scheme2", "scheme2", ["--duration", "6", "--no-figures", "--no-progress"],
     ["timeseries.csv", "*.stft"]),
    ("steady_cut_shearer", "steady_cut", ["--model", MODEL, "--no-progress"],
     ["timeseries.csv", "model_resolved.urdf"]),
    ("steady_cut_rig", "steady_cut", ["--model", RIG, "--no-progress"],
     ["timeseries.csv", "model_resolved.urdf"]),
    ("fault_study", "fault_study", ["--duration", "6", "--no-figures", "--no-progress"],
     ["comparison.csv"]),
    ("modal", "modal", ["--no-figures"], ["modes.json", "model_resolved.urdf"]),
]


TIMING_KEYS = {"wall_s"}
# A path into the checkout's models/ folder, which a JSON file echoes (modes.json: the model
# file): the part before models/ is the folder of the checkout the run was made in, so a
# reference made in another checkout differs there alone.
CHECKOUT_PATH = re.compile(r"^/.*/(models/[^/]+)$")


def without_timing(x):
    if isinstance(x, dict):
        return {k: without_timing(v) for k, v in x.items() if k not in TIMING_KEYS}
    if isinstance(x, list):
        return [without_timing(v) for v in x]
    if isinstance(x, str):
        return CHECKOUT_PATH.sub(r"<checkout>/\1", x)
    return x


def compare(mine, ref):
    """'identical', 'identical but for timing' (and the checkout's folder) or 'DIFFERS'."""
    with open(mine, "rb") as x, open(ref, "rb") as y:
        a, b = x.read(), y.read()
    if a == b:
        return "identical"
    if mine.endswith(".json") and without_timing(json.loads(a)) == without_timing(json.loads(b)):
        return "identical but for timing"
    return "DIFFERS"


def files_of(folder, patterns):
    names = []
    for p in patterns:
        if p.startswith("*"):
            names += sorted(n for n in os.listdir(folder) if n.endswith(p[1:]))
        elif os.path.exists(os.path.join(folder, p)):
            names.append(p)
    return names


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--compare", metavar="REF_DIR")
    a = ap.parse_args()
    same = True
    for name, exe, args, patterns in RUNS:
        folder = os.path.join(a.out, name)
        os.makedirs(folder, exist_ok=True)
        cmd = [os.path.join(a.build, exe), "--out", folder] + args
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            print(f"{name}: exit {r.returncode}: {r.stderr.strip()[-400:]}", file=sys.stderr)
            sys.exit(2)
        if not a.compare:
            continue
        for f in files_of(os.path.join(a.compare, name), patterns):
            mine, ref = os.path.join(folder, f), os.path.join(a.compare, name, f)
            if not os.path.exists(mine):
                print(f"{name}/{f}: missing")
                same = False
                continue
            verdict = compare(mine, ref)
            print(f"{name}/{f}: {verdict}")
            same = same and verdict != "DIFFERS"
    sys.exit(0 if same else 1)


if __name__ == "__main__":
    main()
