#!/usr/bin/python3
"""Checks what viz/README.md promises of every figure script.

Usage: check_viz_scripts.py SOURCE_DIR SCRATCH_DIR

For every viz/*.py with a command line: `--help` exits 0 and prints a usage; a missing
input exits 2 with one line "NAME: error: ..." that names the missing file, and no Python
traceback. The scripts that draw from small inputs (campbell.py, calibration_fit.py,
mesh_stiffness.py) are run on made-up inputs and must print the path of each figure they
wrote, which must exist. Exit status 0 when all hold, 1 otherwise. Standard library only
(the scripts themselves need matplotlib and numpy).
"""

import json
import os
import shutil
import subprocess
import sys

PYTHON = "/usr/bin/python3"
# Each script with arguments that name inputs that do not exist ("{d}": the scratch folder).
MISSING = {
    "figures.py": ["{d}/none"],
    "compare_figures.py": ["{d}/none1", "{d}/none2", "{d}/out"],
    "campbell.py": ["{d}/none/modes.json", "{d}/campbell.png"],
    "fault_study.py": ["{d}/none"],
    "calibration_fit.py": ["{d}/none"],
    "mesh_stiffness.py": ["{d}/none/tvms.csv", "{d}/tvms.png"],
    "vibration_study.py": ["{d}/vib.png", "a={d}/none"],
    "timeseries_io.py": ["{d}/none"],
}


def run(script, args, env):
    return subprocess.run([PYTHON, script] + args, capture_output=True, text=True, env=env,
                          timeout=120)


def made_up_inputs(d):
    """Inputs for the scripts that draw from small files: {script: (args, [figure paths])}."""
    os.makedirs(os.path.join(d, "cal"))
    with open(os.path.join(d, "cal", "fit.csv"), "w") as f:
        f.write("drum_speed_rpm,haul_speed_m_min,seam,measured_Nm,fitted_Nm\n"
                "29.8,3,hard,4300,4301\n32.8,3,hard,3192,3553\n")
    with open(os.path.join(d, "cal", "curve.csv"), "w") as f:
        f.write("drum_speed_rpm,haul_speed_m_min,seam,fitted_Nm\n"
                "28,3,hard,4800\n30,3,hard,4250\n33,3,hard,3500\n")
    with open(os.path.join(d, "tvms.csv"), "w") as f:
        f.write("mesh,xi,k_N_per_m\nsun_planet,0,1e9\nsun_planet,0.5,1.5e9\nsun_planet,1,1e9\n")
    modes = {"model": {"name": "made-up", "planets": 4},
             "campbell": {"drum_speed_range_rpm": [15, 45], "drum_speed_operating_rpm": 30,
                          "f_mesh_hz_per_rpm": 67 / 60.0, "orders": [1, 20], "bands": [],
                          "crossings": []}}
    with open(os.path.join(d, "modes.json"), "w") as f:
        json.dump(modes, f)
    return {
        "calibration_fit.py": ([os.path.join(d, "cal")], [os.path.join(d, "cal", "fit.png")]),
        "mesh_stiffness.py": ([os.path.join(d, "tvms.csv"), os.path.join(d, "tvms.png")],
                              [os.path.join(d, "tvms.png")]),
        "campbell.py": ([os.path.join(d, "modes.json"), os.path.join(d, "campbell.png")],
                        [os.path.join(d, "campbell.png")]),
    }


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    viz = os.path.join(argv[1], "viz")
    d = os.path.abspath(argv[2])
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    env = dict(os.environ, MPLBACKEND="Agg")
    scripts = sorted(f for f in os.listdir(viz) if f.endswith(".py"))
    problems = []
    unlisted = [s for s in scripts if s not in MISSING]
    if unlisted:
        problems.append("no missing-input case for %s: add it to MISSING" % ", ".join(unlisted))
    for name in scripts:
        if name not in MISSING:
            continue
        path = os.path.join(viz, name)
        r = run(path, ["--help"], env)
        if r.returncode != 0 or "usage" not in r.stdout:
            problems.append("%s --help: exit %d, %s" % (name, r.returncode, r.stderr.strip()))
        args = [a.format(d=d) for a in MISSING[name]]
        r = run(path, args, env)
        lines = r.stderr.strip().split("\n")
        if r.returncode != 2:
            problems.append("%s on a missing input: exit %d, expected 2" % (name, r.returncode))
        if "Traceback" in r.stderr:
            problems.append("%s on a missing input: a traceback:\n%s" % (name, r.stderr))
        elif not lines[-1].startswith(name + ": error: ") or os.path.join(d, "none") \
                not in lines[-1]:
            problems.append("%s on a missing input: the message does not name the file: %r"
                            % (name, lines[-1]))
        print("%-20s --help and a missing input: checked" % name)
    for name, (args, figures) in made_up_inputs(d).items():
        r = run(os.path.join(viz, name), args, env)
        printed = r.stdout.split()
        if r.returncode != 0:
            problems.append("%s on made-up inputs: exit %d\n%s" % (name, r.returncode, r.stderr))
        for fig in figures:
            if fig not in printed or not os.path.isfile(fig):
                problems.append("%s: %s not printed or not written (stdout %r)"
                                % (name, fig, r.stdout))
        print("%-20s draws and prints %s" % (name, ", ".join(os.path.basename(f) for f in figures)))
    for p in problems:
        print("FAIL " + p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
