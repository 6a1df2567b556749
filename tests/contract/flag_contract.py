#!/usr/bin/python3
"""The flag contract: every flag an executable's --help lists changes its results, or is
documented here as leaving them alone, with the reason (issue 24, item 10).

For every executable the table below gives a short base command and, for each flag, a
changed value. The test reads the flags of each --help and fails on a flag the table does
not list (and on a table entry --help no longer lists); it runs the base and the changed
command and compares what they produced: every file of the output folder (summary.json and
the other JSON files without wall-clock and CPU times and without the echo of the options,
CSV and text files, the bytes of the figures, maps and videos) and the printed table (with
its wall-clock times masked). A flag of kind CHANGE must change them; one of kind SAME must
leave them identical; a flag of kind META is not run (what it does is not a result).

usage: flag_contract.py BUILD_DIR SOURCE_DIR WORK_DIR
"""
import concurrent.futures
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys

BUILD, SOURCE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
# Two runs at a time: the machine the suite runs on has 2 cores.
JOBS = 2
MODELS = os.path.join(SOURCE, "models")
RIG = os.path.join(MODELS, "test_rig.urdf")
RIG_DATA = os.path.join(MODELS, "data", "rig_3m_min.csv")

CHANGE, SAME, META, SHARED = "change", "same", "meta", "shared"


def change(args, extra=()):
    """The flag with `args` changes the results of the base command plus `extra`."""
    return (CHANGE, list(args), list(extra), "")


def same(args, reason, extra=()):
    """The flag leaves the results alone, documented with `reason`."""
    return (SAME, list(args), list(extra), reason)


def meta(reason):
    """Not run: what the flag does is not a result (`reason`)."""
    return (META, [], [], reason)


def shared(reason):
    """Not run here: the same code as a flag tested on another executable (`reason`)."""
    return (SHARED, [], [], reason)


REMOVE = "<remove>"  # change(["--no-figures", REMOVE]): the base without the flag

# A copy of the default model with a random load fluctuation: --seed has something to seed.
FLUCT = os.path.join(WORK, "fluctuating.urdf")
# The rig's measured torques, 10 % higher: another --data file.
DATA2 = os.path.join(WORK, "rig_higher.csv")

ORDERS = ["--orders", "motor", "--order-samples", "8"]
HELP = meta("prints the flags; tested by reading them")
OUT = meta("names the output folder: every run of this test sets it")

# Video flags: a tiny video (64x48, 5 fps) or snapshot into the run's media folder.
VIDEO = ["--video", "{media}/v.mp4", "--video-size", "64x48", "--video-fps", "5"]
SNAP = ["--snapshot", "{media}/s.png", "--video-size", "64x48"]


def video_flags():
    return {
        "--video": change(["--video", "{media}/v.mp4", "--video-size", "64x48",
                           "--video-fps", "5"]),
        "--video-fps": change(["--video-fps", "8"], VIDEO),
        "--video-size": change(["--video-size", "96x64"], VIDEO),
        "--video-slowdown": change(["--video-slowdown", "5"], VIDEO),
        "--video-start": change(["--video-start", "0.05"], VIDEO),
        "--video-end": change(["--video-end", "0.05"], VIDEO),
        "--video-view": change(["--video-view", "iso"], VIDEO),
        "--video-parts": change(["--video-parts", "all"], VIDEO),
        "--video-focus": change(["--video-focus", "drum"], VIDEO),
        "--snapshot": change(SNAP),
        "--snapshot-time": change(["--snapshot-time", "0.05"], SNAP),
    }


def run_flags(figures):
    """The common flags of a time-domain run (src/app/run_options.h, declareRun)."""
    t = {
        "--help": HELP,
        "--out": OUT,
        "--model": change(["--model", RIG]),
        "--duration": change(["--duration", "0.62"]),
        "--seed": change(["--seed", "7"], ["--model", FLUCT]),
        "--output-rate": change(["--output-rate", "1000"]),
        "--step": change(["--step", "1e-5"]),
        "--overspeed": change(["--overspeed", "100"]),
        "--drum-speed": change(["--drum-speed", "31"]),
        "--haul-speed": change(["--haul-speed", "2.5"]),
        "--integrator": change(["--integrator", "rk3"]),
        "--start": change(["--start", "rest"]),
        "--mesh-form": change(["--mesh-form", "spatial"]),
        "--drive": change(["--drive", "ideal"]),
        "--rhs": change(["--rhs", "realize"]),
        # timeseries.h5 in place of timeseries.csv, and summary.json names it.
        "--format": change(["--format", "hdf5"]),
        "--no-progress": same(["--no-progress"], "progress lines go to stderr only"),
        # The motor turns 2.25 times in 0.1 s (order tracking needs one revolution); 8 and 16
        # samples per revolution fit the 500 Hz rows.
        "--orders": change(["--orders", "motor", "--order-samples", "8"]),
        "--order-signal": change(["--order-signal", "T_cd_Nm"], ORDERS),
        "--order-samples": change(["--order-samples", "16"], ORDERS),
        "--order-frame": change(["--order-frame", "0.5"], ORDERS),
        "--current-signature": change(["--current-signature"]),
    }
    if figures:
        t["--no-figures"] = change(["--no-figures", REMOVE])
    t.update(video_flags())
    return t


# The video settings are one code path for every run through runScheme (viz/video_flags.h,
# scenarios/video/video_extension.cpp): tested in full on steady_cut, scheme1 and compare (one video
# per scheme); the other scheme executables run --video and --snapshot themselves.
VIDEO_SHARED = shared("the video settings of runScheme's video, tested on scheme1 and compare")


def scheme_flags(haul_low=True, schedule=True, video=True):
    t = run_flags(True)
    if not video:
        for flag in video_flags():
            if flag not in ("--video", "--snapshot"):
                t[flag] = VIDEO_SHARED
    t.update({
        "--rise": change(["--rise", "20"]),
        "--allowable-current": change(["--allowable-current", "150"]),
        "--stft-window": change(["--stft-window", "0.05"]),
        # The base run ends before the change has settled (0.5 s after it): 1.5 s reach past
        # it, and the last 0.1 s start later than the settling.
        "--after-window": change(["--after-window", "0.1"], ["--duration", "1.5"]),
    })
    if schedule:
        t["--t-change"] = change(["--t-change", "0.54"])
        t["--ramp-time"] = change(["--ramp-time", "0.04"])
    if haul_low:
        t["--haul-low"] = change(["--haul-low", "1.5"])
    return t


# fault_study (src/app/fault_study_app.cpp) takes the scheme flags but for these, which it does
# not offer: --drive (it compares the stator current's sidebands, so it runs the model's
# drive), --current-signature (always computed), --stft-window (it writes no time-frequency
# map), --after-window (its current window runs from the settling to the end) and the video
# flags (it attaches no video).
FAULT_STUDY_NOT_OFFERED = (["--drive", "--current-signature", "--stft-window", "--after-window"]
                           + list(video_flags()))
FAULT_STUDY_SCHEME_FLAGS = {f: v for f, v in scheme_flags(haul_low=False).items()
                            if f not in FAULT_STUDY_NOT_OFFERED}

# compare hands a copy of its run options to runScheme, as scheme1 does: those flags are
# tested on scheme1. Tested here: what compare handles itself (--schemes, the schedule its
# own scenarios take, the figures, one video per scheme).
COMPARE_SHARED = {f: shared("compare passes its run options whole to runScheme, tested on "
                            "scheme1")
                  for f in ["--model", "--duration", "--seed", "--output-rate", "--step",
                            "--overspeed", "--drum-speed", "--haul-speed", "--integrator",
                            "--start", "--mesh-form", "--drive", "--rhs", "--format",
                            "--no-progress",
                            "--orders", "--order-signal", "--order-samples", "--order-frame",
                            "--current-signature", "--stft-window", "--allowable-current"]}

SCHEME_BASE = ["--duration", "0.6", "--t-change", "0.52", "--ramp-time", "0.02",
               "--output-rate", "500", "--no-figures"]
STEADY_BASE = ["--duration", "0.1", "--output-rate", "500"]

TABLE = {
    "steady_cut": (STEADY_BASE, dict(run_flags(False), **{
        "--settle": change(["--settle", "0.02"]),
        "--duration": change(["--duration", "0.12"]),
    })),
    "scheme1": (SCHEME_BASE, scheme_flags(haul_low=False)),
    "scheme2": (SCHEME_BASE, scheme_flags(video=False)),
    "coordinated": (SCHEME_BASE, dict(scheme_flags(haul_low=False, video=False),
                                      **{"--rate": change(["--rate", "100"])})),
    "closed_loop": (["--duration", "0.6", "--t-harden", "0.52", "--output-rate", "500",
                     "--no-figures"],
                    dict(scheme_flags(haul_low=False, schedule=False, video=False), **{
                        "--scheme": change(["--scheme", "2"]),
                        "--rate": change(["--rate", "100"]),
                        "--t-harden": change(["--t-harden", "0.54"]),
                        "--sigma-soft": change(["--sigma-soft", "1.5"]),
                        "--sigma-hard": change(["--sigma-hard", "3.5"]),
                    })),
    "compare": (["--schemes", "1"] + SCHEME_BASE, dict(scheme_flags(haul_low=False),
                                                       **COMPARE_SHARED, **{
        "--schemes": change(["--schemes", "1,c"]),
        # --haul-low is scheme 2's: the base runs scheme 1 only, so scheme 2 runs here.
        "--haul-low": change(["--haul-low", "1.5"], ["--schemes", "2"]),
    })),
    "fault_study": (["--duration", "1.1", "--t-change", "0.52", "--ramp-time", "0.02",
                     "--output-rate", "500", "--no-figures"],
                    dict(FAULT_STUDY_SCHEME_FLAGS, **{
                        "--duration": change(["--duration", "1.12"]),
                        "--scheme": change(["--scheme", "2"]),
                        "--haul-low": change(["--haul-low", "1.5"], ["--scheme", "2"]),
                        "--fault-gear": change(["--fault-gear", "sun"]),
                        "--fault-planet": change(["--fault-planet", "2"]),
                        "--fault-tooth": change(["--fault-tooth", "3"]),
                        "--fault-type": change(["--fault-type", "spall"]),
                        "--crack-depth": change(["--crack-depth", "50"]),
                        "--crack-angle": change(["--crack-angle", "30"]),
                        "--spall-width": change(["--spall-width", "5"],
                                                ["--fault-type", "spall"]),
                        "--spall-length": change(["--spall-length", "2"],
                                                 ["--fault-type", "spall"]),
                    })),
    "modal": (["--no-figures"], {
        "--help": HELP,
        "--out": OUT,
        "--model": change(["--model", RIG]),
        "--drum-speed": change(["--drum-speed", "40"]),
        "--mesh-form": change(["--mesh-form", "spatial"], ["--stiffness", "fd"]),
        "--no-figures": change(["--no-figures", REMOVE]),
        "--stiffness": change(["--stiffness", "fd"]),
        "--orders": change(["--orders", "1:5"]),
        "--speed-range": change(["--speed-range", "0.8:1.2"]),
        "--phase": change(["--phase", "0.3"]),
    }),
    "mesh_stiffness": (["--samples", "50", "--no-figures"], {
        "--help": HELP,
        "--out": OUT,
        "--model": change(["--model", RIG]),
        "--samples": change(["--samples", "60"]),
        "--no-figures": change(["--no-figures", REMOVE]),
    }),
    "calibrate": (["--model", RIG, "--data", RIG_DATA, "--law", "power", "--fit",
                   "sigma_t_hard", "--no-figures"], {
        "--help": HELP,
        "--out": OUT,
        "--model": change(["--model", os.path.join(MODELS, "test_rig_calibrated.urdf")]),
        "--data": change(["--data", DATA2]),
        "--fit": change(["--fit", "sigma_t_hard,power_exponent"]),
        "--law": change(["--law", "goktan"]),
        "--confidence": change(["--confidence", "0.9"]),
        "--no-figures": change(["--no-figures", REMOVE]),
    }),
    "motor_bench": (["--duration", "0.05", "--output-rate", "1000"], {
        "--help": HELP,
        "--out": OUT,
        "--model": change(["--model", RIG]),
        "--Rs": change(["--Rs", "0.05"]),
        "--Rr": change(["--Rr", "0.05"]),
        "--Lls": change(["--Lls", "0.002"]),
        "--Llr": change(["--Llr", "0.002"]),
        "--Lm": change(["--Lm", "0.05"]),
        "--poles": change(["--poles", "6"]),
        "--J": change(["--J", "5"]),
        "--supply": change(["--supply", "dol"]),
        "--v-line": change(["--v-line", "1000"], ["--supply", "dol"]),
        "--frequency": change(["--frequency", "40"], ["--supply", "dol"]),
        "--connection": change(["--connection", "delta"], ["--supply", "dol"]),
        "--switch-on": change(["--switch-on", "0.01"]),
        "--format": change(["--format", "hdf5"]),
        "--speed-ref": change(["--speed-ref", "500"]),
        "--ramp": change(["--ramp", "100"]),
        "--load": change(["--load", "constant"]),
        "--load-torque": change(["--load-torque", "500"], ["--load", "constant"]),
        "--load-speed": change(["--load-speed", "500"], ["--load", "linear"]),
        "--load-inertia": change(["--load-inertia", "2"]),
        "--duration": change(["--duration", "0.06"]),
        "--output-rate": change(["--output-rate", "2000"]),
        "--seed": same(["--seed", "7"], "the bench has no random process (recorded only)"),
    }),
    "sweep": (["--scenario", "modal", "--grid", "drum-speed=28,30", "--jobs", "1"], {
        "--help": HELP,
        "--out": OUT,
        "--scenario": change(["--scenario", "steady_cut"]),
        "--grid": change(["--grid", "drum-speed=28,31"]),
        "--jobs": same(["--jobs", "2"], "runs are independent and deterministic; the wall "
                                        "times, which depend on it, stay in runs.jsonl"),
        "--shard": change(["--shard", "1/2"]),
    }),
}

# Of summary.json and the other JSON files: what depends on the machine and the clock, and
# the echo of the command line (the options as given are not a result).
TIMING_KEY = re.compile(r"wall|_ms|^cpu_s$|^renderer$|^software$")
# Printed wall-clock and CPU times.
TIMING_TEXT = [
    (re.compile(r"simulated in [0-9.e+-]+ s"), "simulated in <t> s"),
    (re.compile(r"\(wall [0-9.]+ s, CPU [0-9.]+ s\)"), "(wall <t>)"),
    (re.compile(r"[0-9.e+-]+ s wall"), "<t> s wall"),
    (re.compile(r"[0-9.e+-]+ runs/h"), "<n> runs/h"),
    (re.compile(r"on \d+ jobs?"), "on <n> jobs"),  # sweep's echo of --jobs
    (re.compile(r"\(\d+/(\d+)\): "), r"(<k>/\1): "),  # sweep's count of runs ended so far
    (re.compile(r"[0-9.e+-]+ ms render per frame"), "<t> ms render per frame"),
    (re.compile(r"(K \w+), [0-9.e+-]+ s\)"), r"\1, <t> s)"),
]


def clean_json(j, top=True):
    if isinstance(j, dict):
        out = {}
        for k, v in j.items():
            if TIMING_KEY.search(k):
                continue
            if top and k == "scenario" and isinstance(v, dict):
                v = {"definition": v["definition"]} if "definition" in v else {}
            out[k] = clean_json(v, False)
        return out
    if isinstance(j, list):
        return [clean_json(v, False) for v in j]
    return j


def clean_text(text, run_dir):
    text = text.replace(run_dir, "<RUN>")
    for pattern, repl in TIMING_TEXT:
        text = pattern.sub(repl, text)
    return text


def fingerprint(run_dir, stdout):
    """What a run produced, comparable across runs: {relative path: digest}, and stdout."""
    files = {}
    for root, _, names in os.walk(run_dir):
        for n in names:
            path = os.path.join(root, n)
            rel = os.path.relpath(path, run_dir)
            if n.startswith(".shearer-run.lock"):
                continue
            data = open(path, "rb").read()
            if n.endswith(".json") or n.endswith(".jsonl"):
                try:
                    text = data.decode()
                    lines = text.splitlines() if n.endswith(".jsonl") else [text]
                    items = sorted(json.dumps(clean_json(json.loads(l)), sort_keys=True)
                                   for l in lines if l.strip())
                    data = clean_text("\n".join(items), run_dir).encode()
                except (ValueError, UnicodeDecodeError):
                    pass
            elif n.endswith((".csv", ".txt", ".md", ".urdf")):
                data = clean_text(data.decode(errors="replace"), run_dir).encode()
            files[rel] = hashlib.sha256(data).hexdigest()
    lines = sorted(clean_text(stdout, run_dir).splitlines())  # sweep prints in end order
    return files, lines


def command(exe, base, extra, args, run_dir):
    """The base command with `extra`, then `args` (a flag given there replaces its value in
    the base; REMOVE drops it)."""
    cmd = list(base)
    tail = []
    if "--" in cmd:
        cut = cmd.index("--")
        cmd, tail = cmd[:cut], cmd[cut:]
    for part in (extra, args):
        i = 0
        while i < len(part):
            flag = part[i]
            has_value = i + 1 < len(part) and not part[i + 1].startswith("--")
            value = part[i + 1] if has_value else None
            i += 2 if has_value else 1
            if value == REMOVE:
                while flag in cmd:
                    cmd.pop(cmd.index(flag))
                continue
            if flag in cmd:
                at = cmd.index(flag)
                if value is not None and at + 1 < len(cmd) and not cmd[at + 1].startswith("--"):
                    cmd[at + 1] = value
                continue
            cmd += [flag] + ([value] if value is not None else [])
    media = os.path.join(run_dir, "media")
    full = [os.path.join(BUILD, "bench" if exe == "shearer_bench" else "", exe).replace("//", "/")]
    full += [a.replace("{media}", media) for a in cmd]
    full += ["--out", os.path.join(run_dir, "out")] + tail
    return full


RUNS = {}  # command (without the run folder) -> run folder name


def run(exe, full, key):
    run_dir = os.path.join(WORK, "runs", key)
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(os.path.join(run_dir, "media"))
    p = subprocess.run(full, capture_output=True, text=True, cwd=run_dir)
    return p.returncode, fingerprint(run_dir, p.stdout), p.stderr


def help_flags(exe):
    p = subprocess.run([os.path.join(BUILD, exe), "--help"], capture_output=True, text=True)
    flags = []
    for line in p.stdout.splitlines():
        words = line.split()
        if not words or not words[0].startswith("-"):
            continue
        for n in words[0].split(","):
            if n.startswith("--"):
                flags.append(re.split(r"[{=]", n)[0])
    return flags


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    model = open(os.path.join(MODELS, "shearer.urdf")).read()
    if 'fluctuation="0"' not in model:
        sys.exit("FAIL: models/shearer.urdf has no fluctuation=\"0\" to replace")
    open(FLUCT, "w").write(model.replace('fluctuation="0"', 'fluctuation="0.1"'))
    col = None
    with open(DATA2, "w") as f:
        for r in open(RIG_DATA).read().splitlines():
            if r.strip() and not r.startswith("#"):
                v = r.split(",")
                if col is None:
                    col = v.index("drum_torque_Nm")
                else:
                    v[col] = repr(1.1 * float(v[col]))
                r = ",".join(v)
            f.write(r + "\n")

    failures = []
    jobs = {}  # key -> (exe, command)
    checks = []  # (exe, flag, kind, reason, base key, changed key)

    def key_of(exe, full_without_out):
        k = json.dumps(full_without_out)
        if k not in RUNS:
            RUNS[k] = "%s_%03d" % (exe, len(RUNS))
        return RUNS[k]

    for exe, (base, table) in TABLE.items():
        listed = help_flags(exe)
        if not listed:
            failures.append(f"{exe}: --help lists no flags")
        for flag in listed:
            if flag not in table:
                failures.append(f"{exe} {flag}: offered by --help but not in the contract table")
        for flag in table:
            if flag not in listed:
                failures.append(f"{exe} {flag}: in the contract table but not offered by --help")
        for flag, (kind, args, extra, reason) in table.items():
            if kind in (META, SHARED) or flag not in listed:
                continue
            keys = []
            for a in ([], args):
                probe = command(exe, base, extra, a, "<RUN>")
                k = key_of(exe, probe)
                jobs[k] = (exe, probe)
                keys.append(k)
            checks.append((exe, flag, kind, reason, keys[0], keys[1]))

    results = {}
    with concurrent.futures.ThreadPoolExecutor(JOBS) as pool:
        futures = {}
        for k, (exe, probe) in jobs.items():
            run_dir = os.path.join(WORK, "runs", k)
            full = [a.replace("<RUN>", run_dir) for a in probe]
            futures[pool.submit(run, exe, full, k)] = k
        for f in concurrent.futures.as_completed(futures):
            results[futures[f]] = f.result()

    for exe, flag, kind, reason, kb, kc in checks:
        rb, fb, eb = results[kb]
        rc, fc, ec = results[kc]
        cmd = " ".join(jobs[kc][1])
        if rb != 0:
            failures.append(f"{exe} {flag}: the base command exits {rb}: {eb.strip()[-300:]}")
            continue
        if rc not in (0, 3):
            failures.append(f"{exe} {flag}: `{cmd}` exits {rc}: {ec.strip()[-300:]}")
            continue
        if kind == CHANGE and fb == fc:
            failures.append(f"{exe} {flag}: accepted but the results do not change (`{cmd}`)")
        if kind == SAME and fb != fc:
            changed = sorted(p for p in set(fb[0]) | set(fc[0])
                             if fb[0].get(p) != fc[0].get(p))
            failures.append(f"{exe} {flag}: documented as leaving the results alone ({reason}) "
                            f"but changes {changed or 'the printed table'}")
    n_flags = sum(len(t) for _, t in TABLE.values())
    print(f"flag contract: {len(TABLE)} executables, {n_flags} flags, {len(jobs)} runs")
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
