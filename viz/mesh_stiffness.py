#!/usr/bin/python3
"""Mesh stiffness over one mesh cycle, one curve per mesh.

Usage: /usr/bin/python3 viz/mesh_stiffness.py tvms.csv tvms.png

Reads the CSV the mesh_stiffness tool writes (columns mesh, xi, k_N_per_m) and draws k in
N/m against the mesh-cycle fraction xi (0 to 1), one line per mesh.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


COLUMNS = ("mesh", "xi", "k_N_per_m")


def fail(msg):
    print("mesh_stiffness.py: error: " + msg, file=sys.stderr)
    sys.exit(2)


def read_curves(path):
    """{mesh: (xi list, k list)} of the tool's CSV; exit 2 when missing or malformed."""
    if not os.path.isfile(path):
        fail("missing " + path + " (written by the mesh_stiffness executable)")
    curves = {}
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                fail("%s lacks the column(s) %s" % (path, ", ".join(missing)))
            for n, row in enumerate(reader, start=2):
                try:
                    xi, k = float(row["xi"]), float(row["k_N_per_m"])
                except (TypeError, ValueError):
                    fail("%s:%d: xi and k_N_per_m must be numbers" % (path, n))
                xs, ks = curves.setdefault(row["mesh"], ([], []))
                xs.append(xi)
                ks.append(k)
    except (OSError, csv.Error, UnicodeDecodeError) as e:
        fail("cannot read %s: %s" % (path, e))
    if not curves:
        fail("no data rows in " + path)
    return curves


def main(argv=None):
    ap = argparse.ArgumentParser(description="Mesh stiffness over one mesh cycle, one curve "
                                             "per mesh, from the mesh_stiffness tool's CSV.")
    ap.add_argument("csv", metavar="tvms.csv", help="the CSV (mesh, xi, k_N_per_m)")
    ap.add_argument("png", metavar="tvms.png", help="figure to write")
    a = ap.parse_args(argv)
    curves = read_curves(a.csv)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, (xs, ks) in curves.items():
        ax.plot(xs, ks, label=name)
    ax.set_xlabel("mesh cycle xi (-)")
    ax.set_ylabel("mesh stiffness k (N/m)")
    ax.set_xlim(0, 1)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Mesh stiffness from the tooth geometry")
    fig.tight_layout()
    try:
        fig.savefig(a.png, dpi=120)
    except OSError as e:
        fail("cannot write %s: %s" % (a.png, e))
    print(a.png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
