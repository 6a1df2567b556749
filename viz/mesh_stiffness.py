#!/usr/bin/python3
"""Mesh stiffness over one mesh cycle, one curve per mesh.

Usage: /usr/bin/python3 viz/mesh_stiffness.py tvms.csv tvms.png

Reads the CSV the mesh_stiffness tool writes (columns mesh, xi, k_N_per_m) and draws k in
N/m against the mesh-cycle fraction xi (0 to 1), one line per mesh.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    curves = {}
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            xs, ks = curves.setdefault(row["mesh"], ([], []))
            xs.append(float(row["xi"]))
            ks.append(float(row["k_N_per_m"]))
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
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
