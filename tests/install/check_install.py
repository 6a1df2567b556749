#!/usr/bin/env python3
"""An installed tree (cmake --install) runs for a user other than the one who built it.

usage: check_install.py BUILD_DIR

Installs the build into a fresh prefix under the system's temporary folder (readable by every
user), checks that the programs' run path is relative to themselves ($ORIGIN) and that a short
steady_cut runs from the installed tree with the installed model and writes its results. When
run as root, the run is made as the unprivileged user 'nobody' too, which cannot read the
building user's home folder: the dynamic loader must find Simbody inside the prefix.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile


def fail(msg):
    print(f"check_install: FAILED: {msg}", file=sys.stderr)
    sys.exit(1)


def run(argv, **kw):
    p = subprocess.run(argv, capture_output=True, text=True, **kw)
    return p.returncode, p.stdout, p.stderr


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    build = sys.argv[1]
    prefix = tempfile.mkdtemp(prefix="shearer-install-")
    try:
        os.chmod(prefix, 0o755)
        rc, out, err = run(["cmake", "--install", build, "--prefix", prefix])
        if rc != 0:
            fail(f"cmake --install exited {rc}:\n{err}")
        exe = os.path.join(prefix, "bin", "steady_cut")
        if not os.path.isfile(exe):
            fail(f"{exe} was not installed")
        rc, out, err = run(["readelf", "-d", exe])
        runpath = [l for l in out.splitlines() if "RUNPATH" in l or "RPATH" in l]
        if not runpath or "$ORIGIN" not in runpath[0]:
            fail(f"the installed program's run path is not relative to it: {runpath}")
        model = os.path.join(prefix, "share", "shearer-sim", "models", "shearer.urdf")
        if not os.path.isfile(model):
            fail(f"{model} was not installed")
        users = [None]
        if os.geteuid() == 0 and shutil.which("runuser"):
            users.append("nobody")
        for user in users:
            out_dir = os.path.join(prefix, f"out-{user or 'self'}")
            os.mkdir(out_dir)
            os.chmod(out_dir, 0o777)
            # No --model: the installed program must find the installed default model.
            argv = [exe, "--duration", "0.05", "--output-rate", "2000", "--no-progress",
                    "--out", out_dir]
            if user:
                argv = ["runuser", "-u", user, "--"] + argv
            rc, out, err = run(argv, cwd=prefix)
            if rc != 0:
                fail(f"{' '.join(argv)} exited {rc}:\n{err}")
            with open(os.path.join(out_dir, "summary.json")) as f:
                summary = json.load(f)
            if not summary["run"]["completed"]:
                fail(f"the run as {user or 'the building user'} did not complete: {summary['run']}")
            if not summary["scenario"]["model"].startswith(prefix):
                fail(f"the installed program used the model {summary['scenario']['model']}, "
                     f"not the installed one")
            print(f"check_install: steady_cut from {prefix} ran as "
                  f"{user or 'the building user'}: {summary['run']['ended_by']}")
    finally:
        shutil.rmtree(prefix, ignore_errors=True)
    print("check_install: passed")


if __name__ == "__main__":
    main()
