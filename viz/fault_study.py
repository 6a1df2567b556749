#!/usr/bin/python3
"""Figures of a fault study: the healthy and the faulted run side by side.

Usage: /usr/bin/python3 viz/fault_study.py OUT_DIR

Reads OUT_DIR/healthy/ and OUT_DIR/faulted/ (order_map.csv with columns t_s, speed_rev_s,
order and the signal's amplitude; order_spectrum.csv; current_spectrum.csv with f_Hz, amp_A,
dB; summary.json) and OUT_DIR/summary.json, and writes into OUT_DIR:

- order_maps.png: the order maps of both runs side by side (order against time, amplitude in
  dB of the signal's unit), the fault orders and their harmonics marked;
- order_spectra.png: both order spectra overlaid, the fault orders marked;
- current_spectra.png: both current spectra overlaid (dB relative to each run's supply line)
  with the predicted fault sidebands f_s -/+ k f_fault marked.

A figure whose data a run could not compute (its summary.json gives the reason: under one
shaft revolution for the order spectrum, too few frames for the order map, too short a
current window) is skipped with a note naming the run and the reason; the others are drawn,
and the script exits 0. A data file missing without such a reason is an error (exit 2).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RUNS = ("healthy", "faulted")
# Orders drawn in the maps and spectra: the fault orders lie below 20 for the default
# planetary (planet tooth 2.68, sun tooth 15.8, ring tooth 4), the mesh order at 67.
MAX_ORDER = 80.0
# Floor of the dB scale, relative to the largest amplitude of both maps.
DB_RANGE = 80.0


def fail(msg):
    print("fault_study.py: error: " + msg, file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    if not os.path.isfile(path):
        fail("missing " + path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, csv.Error, UnicodeDecodeError) as e:
        fail("cannot read %s: %s" % (path, e))
    if len(rows) < 2:
        fail("no data in " + path)
    header = rows[0]
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:] if len(r) == len(header)])
    except ValueError as e:
        fail("%s: a value is not a number (%s)" % (path, e))
    return header, data


def read_json(path):
    if not os.path.isfile(path):
        fail("missing " + path)
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail("cannot read %s: %s" % (path, e))


def fault_orders(run_summary):
    orders = run_summary.get("diagnostics", {}).get("orders", {}).get("fault_orders", {})
    return {name: [h["order_expected"] for h in v["harmonics"]] for name, v in orders.items()}


def fault_sidebands(run_summary):
    sb = run_summary.get("diagnostics", {}).get("current_signature", {}).get("sidebands", {})
    out = {}
    for name, v in sb.items():
        if name.startswith("fault_"):
            out[name] = [s["f_expected_Hz"] for s in v["sidebands"]]
    return out


def skip_reason(summary, part, keys):
    """Why summary.json's diagnostics part `part` has no data for a figure ("" when it has):
    the first of `keys` it gives a reason under."""
    d = summary.get("diagnostics", {}).get(part)
    if not isinstance(d, dict):
        return ""
    for k in keys:
        if isinstance(d.get(k), str) and d[k]:
            return d[k]
    return ""


# Each figure: its file, the data file each run must hold, and where summary.json says that
# a run could not compute it.
FIGURES = (
    ("order_maps.png", "order_map.csv", "orders", ("skipped", "order_map_skipped")),
    ("order_spectra.png", "order_spectrum.csv", "orders", ("skipped",)),
    ("current_spectra.png", "current_spectrum.csv", "current_signature", ("skipped",)),
)


def order_maps(out, summaries):
    fig, axes = plt.subplots(1, 2, figsize=(13, 5), sharey=True)
    maps = []
    for run in RUNS:
        header, d = read_csv(os.path.join(out, run, "order_map.csv"))
        maps.append((header, d))
    top = max(np.max(d[:, 3]) for _, d in maps)
    unit = maps[0][0][3].rsplit("_amplitude", 1)[0]
    mesh = None
    for ax, run, (header, d) in zip(axes, RUNS, maps):
        t = np.unique(d[:, 0])
        orders = np.unique(d[:, 2])
        keep = orders <= MAX_ORDER
        amp = d[:, 3].reshape(len(t), len(orders))[:, keep]
        db = 20 * np.log10(np.maximum(amp, top * 10 ** (-DB_RANGE / 20)) / top)
        mesh = ax.pcolormesh(orders[keep], t, db, shading="nearest", cmap="viridis",
                             vmin=-DB_RANGE, vmax=0)
        for name, ks in fault_orders(summaries[run]).items():
            for i, o in enumerate(k for k in ks if k <= orders[keep][-1]):
                ax.axvline(o, color="r", lw=0.5, ls="--", alpha=0.6,
                           label=name if i == 0 else None)
        ax.set_xlim(0, orders[keep][-1])
        ax.set_xlabel("order (cycles per drum revolution)")
        ax.set_title(run)
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_ylabel("frame time t (s)")
    cb = fig.colorbar(mesh, ax=axes)
    cb.set_label("amplitude of %s (dB re %.3g)" % (unit, top))
    fig.suptitle("Order maps of %s, healthy and faulted" % unit)
    path = os.path.join(out, "order_maps.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def order_spectra(out, summaries):
    fig, ax = plt.subplots(figsize=(11, 4.5))
    unit = ""
    for run in RUNS:
        header, d = read_csv(os.path.join(out, run, "order_spectrum.csv"))
        unit = header[1].rsplit("_amplitude", 1)[0]
        keep = d[:, 0] <= MAX_ORDER
        ax.semilogy(d[keep, 0], np.maximum(d[keep, 1], 1e-30), lw=0.8, label=run)
    for name, ks in fault_orders(summaries["faulted"]).items():
        for i, o in enumerate(k for k in ks if k <= MAX_ORDER):
            ax.axvline(o, color="r", lw=0.5, ls="--", alpha=0.6, label=name if i == 0 else None)
    ax.set_xlim(0, MAX_ORDER)
    ax.set_xlabel("order (cycles per drum revolution)")
    ax.set_ylabel("amplitude of %s" % unit)
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Order spectra, healthy and faulted")
    fig.tight_layout()
    path = os.path.join(out, "order_spectra.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def current_spectra(out, summaries):
    fig, ax = plt.subplots(figsize=(11, 4.5))
    lo, hi = np.inf, -np.inf
    for run in RUNS:
        _, d = read_csv(os.path.join(out, run, "current_spectrum.csv"))
        ax.plot(d[:, 0], d[:, 2], lw=0.8, label=run)
        lo, hi = min(lo, d[0, 0]), max(hi, d[-1, 0])
    for name, fs in fault_sidebands(summaries["faulted"]).items():
        for i, f in enumerate(f for f in fs if lo <= f <= hi):
            ax.axvline(f, color="r", lw=0.5, ls="--", alpha=0.6,
                       label="predicted " + name if i == 0 else None)
    ax.set_xlim(lo, hi)
    ax.set_xlabel("frequency f (Hz)")
    ax.set_ylabel("i_a relative to the supply line (dB)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Stator current spectra after the change, healthy and faulted")
    fig.tight_layout()
    path = os.path.join(out, "current_spectra.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Figures of a fault study: order maps, order spectra and current spectra "
                    "of OUT_DIR/healthy and OUT_DIR/faulted, written into OUT_DIR.")
    ap.add_argument("out", metavar="OUT_DIR", help="the fault_study run's output folder")
    out = ap.parse_args(argv).out
    if not os.path.isdir(out):
        fail("missing folder " + out)
    summaries = {run: read_json(os.path.join(out, run, "summary.json")) for run in RUNS}
    draw = {"order_maps.png": order_maps, "order_spectra.png": order_spectra,
            "current_spectra.png": current_spectra}
    for figure, data, part, keys in FIGURES:
        why = ["%s run: %s" % (run, skip_reason(summaries[run], part, keys)) for run in RUNS
               if skip_reason(summaries[run], part, keys)]
        if why:
            print("fault_study.py: skipped %s (no %s): %s" % (figure, data, "; ".join(why)))
            continue
        print(draw[figure](out, summaries))
    return 0


if __name__ == "__main__":
    sys.exit(main())
