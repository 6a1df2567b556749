#!/usr/bin/env python3
"""The sweep executable on a 2 x 2 grid of steady_cut runs (drum speed x haul speed, short):

- the results table has one row per run, in run order, with the grid values as given;
- the mean drum load rises with the haul speed and falls with the drum speed (the Goktan
  load grows with the chip depth, which is haul speed over drum speed);
- run again on the same folder, nothing runs and the table is unchanged (resume); with one
  record lost, only that run runs again and the table is the same; a record cut in half is
  reported with its file and line, and its run runs again;
- the same grid as 2 shards run by GNU parallel and joined by `sweep merge` gives the same
  table, byte for byte.

usage: test_sweep.py BIN_DIR WORK_DIR
"""
import csv
import os
import shutil
import subprocess
import sys

bin_dir, work = sys.argv[1], sys.argv[2]
sweep = os.path.join(bin_dir, "sweep")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

GRID = ["--grid", "drum-speed=28,32", "--grid", "haul-speed=2,3"]
# Short runs: 20 ms from the steady state, rows at 2 kHz, statistics after 5 ms.
RUN_ARGS = ["--", "--duration", "0.02", "--output-rate", "2000", "--settle", "0.005"]


def run(args):
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(args)} exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p.stdout


def sweep_cmd(out, *extra):
    return [sweep, "--scenario", "steady_cut", *GRID, "--out", out, *extra, *RUN_ARGS]


def read(path):
    with open(path, newline="") as f:
        return f.read()


failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


full = os.path.join(work, "full")
run(sweep_cmd(full, "--jobs", "2"))
table = read(os.path.join(full, "results.csv"))
rows = list(csv.DictReader(table.splitlines()))
check(len(rows) == 4, f"one row per run: {len(rows)} rows for the 2 x 2 grid")
check([r["run"] for r in rows] == ["0", "1", "2", "3"], "rows in run order")
check([(r["drum-speed"], r["haul-speed"]) for r in rows] ==
      [("28", "2"), ("28", "3"), ("32", "2"), ("32", "3")], "grid values, the last axis fastest")
check(all(r["exit_code"] == "0" and r["ended_by"] == "completed" for r in rows),
      "every run completed")
M = {(r["drum-speed"], r["haul-speed"]): float(r["M_d_Nm.mean"]) for r in rows}
n = {(r["drum-speed"], r["haul-speed"]): float(r["n_d_rpm.mean"]) for r in rows}
check(all(abs(n[(d, h)] - float(d)) < 0.01 * float(d) for (d, h) in n),
      "each run cut at its drum speed (mean within 1 %)")
check(M[("28", "3")] > M[("28", "2")] and M[("32", "3")] > M[("32", "2")],
      "drum load rises with the haul speed")
check(M[("32", "2")] < M[("28", "2")] and M[("32", "3")] < M[("28", "3")],
      "drum load falls with the drum speed")

out = run(sweep_cmd(full, "--jobs", "2"))
check("0 to run" in out, "a second start on the same folder runs nothing")
check(read(os.path.join(full, "results.csv")) == table, "and leaves the table as it was")

jsonl = os.path.join(full, "runs.jsonl")
lines = read(jsonl).splitlines(keepends=True)
with open(jsonl, "w") as f:
    f.writelines([l for l in lines if '"run":2' not in l])
out = run(sweep_cmd(full, "--jobs", "2"))
check("1 to run" in out, "a lost record runs again, alone")
check(read(os.path.join(full, "results.csv")) == table, "and the table is the same")

# A record cut in half (a crash while writing it) is reported with its file and line, and
# its run runs again: nothing is dropped without a word.
lines = read(jsonl).splitlines(keepends=True)
cut = next(k for k, l in enumerate(lines) if '"run":1' in l)
lines[cut] = lines[cut][: len(lines[cut]) // 2] + "\n"
with open(jsonl, "w") as f:
    f.writelines(lines)
p = subprocess.run(sweep_cmd(full, "--jobs", "2"), capture_output=True, text=True)
check(p.returncode == 0 and f"runs.jsonl:{cut + 1}: unreadable record" in p.stderr,
      f"a cut record is reported with its line ({cut + 1}) and runs again")
check("1 to run" in p.stdout, "only the run of the cut record runs again")

if shutil.which("parallel") is None:
    sys.exit("FAIL: GNU parallel not found (Debian package parallel)")
shards = [os.path.join(work, f"shard{k}") for k in (1, 2)]
cmds = [" ".join(sweep_cmd(shards[k - 1], "--shard", f"{k}/2", "--jobs", "1")) for k in (1, 2)]
run(["parallel", "--halt", "now,fail=1", ":::", *cmds])
merged = os.path.join(work, "merged")
run([sweep, "merge", "--out", merged, *shards])
check(read(os.path.join(merged, "results.csv")) == table,
      "2 shards under GNU parallel, merged: the same table")

p = subprocess.run([sweep, "merge", "--out", os.path.join(work, "half"), shards[0]],
                   capture_output=True, text=True)
check(p.returncode != 0 and "missing" in p.stderr, "merging one shard of two says runs are missing")
p = subprocess.run([sweep, "--scenario", "steady_cut", "--grid", "drum-sped=28", "--out",
                    os.path.join(work, "typo"), *RUN_ARGS], capture_output=True, text=True)
check(p.returncode == 2 and "did you mean --drum-speed" in p.stderr,
      "a grid flag the scenario does not know stops the sweep with the suggestion")

if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("all sweep checks passed")
