#!/usr/bin/python3
"""Measured and fitted drum torque of a calibration, over drum speed per haul speed.

Usage: /usr/bin/python3 viz/calibration_fit.py DIR

Reads DIR/fit.csv (the points: drum_speed_rpm, haul_speed_m_min, seam or sigma_t_MPa,
measured_Nm, fitted_Nm) and DIR/curve.csv (the calibrated model's torque over drum speed,
one curve per haul speed and seam) that the calibrate tool writes, and draws DIR/fit.png:
the measured points as markers and the fitted curves as lines, torque in N m against drum
speed in r/min.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fail(msg):
    print("calibration_fit.py: error: " + msg, file=sys.stderr)
    sys.exit(2)


def read(path, columns):
    """The rows of a CSV the calibrate tool wrote; exit 2 when missing, empty or short of
    one of `columns`."""
    if not os.path.isfile(path):
        fail("missing " + path + " (written by the calibrate executable)")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, csv.Error, UnicodeDecodeError) as e:
        fail("cannot read %s: %s" % (path, e))
    if not rows:
        fail("no data rows in " + path)
    missing = [c for c in columns if c not in rows[0]]
    if missing:
        fail("%s lacks the column(s) %s" % (path, ", ".join(missing)))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Measured points and fitted curves of a calibration (DIR/fit.csv, "
                    "DIR/curve.csv), drawn into DIR/fit.png.")
    ap.add_argument("folder", metavar="DIR", help="the calibrate run's output folder")
    a = ap.parse_args(argv)
    folder = a.folder
    points = read(os.path.join(folder, "fit.csv"),
                  ("drum_speed_rpm", "haul_speed_m_min", "measured_Nm"))
    curve = read(os.path.join(folder, "curve.csv"),
                 ("drum_speed_rpm", "haul_speed_m_min", "fitted_Nm"))
    if "sigma_t_MPa" not in curve[0] and "seam" not in curve[0]:
        fail(os.path.join(folder, "curve.csv") + " has neither a seam nor a sigma_t_MPa column")
    seam_col = "sigma_t_MPa" if "sigma_t_MPa" in curve[0] else "seam"

    def key(row):
        return (float(row["haul_speed_m_min"]), row[seam_col])

    def label(k):
        seam = f"sigma_t {k[1]} MPa" if seam_col == "sigma_t_MPa" else f"{k[1]} seam"
        return f"{k[0]:g} m/min, {seam}"

    curves = {}
    for row in curve:
        xs, ys = curves.setdefault(key(row), ([], []))
        xs.append(float(row["drum_speed_rpm"]))
        ys.append(float(row["fitted_Nm"]))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (k, (xs, ys)) in enumerate(sorted(curves.items())):
        c = colours[i % len(colours)]
        ax.plot(xs, ys, color=c, label=f"fitted, {label(k)}")
        px = [float(r["drum_speed_rpm"]) for r in points if key(r) == k]
        py = [float(r["measured_Nm"]) for r in points if key(r) == k]
        ax.plot(px, py, "o", color=c, label=f"measured, {label(k)}")
    ax.set_xlabel("drum speed n_d (r/min)")
    ax.set_ylabel("drum torque M_d (N m)")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title("Calibration: measured and fitted drum torque")
    fig.tight_layout()
    path = os.path.join(folder, "fit.png")
    try:
        fig.savefig(path, dpi=120)
    except OSError as e:
        fail("cannot write %s: %s" % (path, e))
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
