#!/usr/bin/python3
"""Campbell diagram of the planetary mesh-frequency orders against the natural frequencies.

Usage: /usr/bin/python3 viz/campbell.py modes.json campbell.png

Reads the "campbell" section the modal scenario writes into modes.json: drum speed on the x
axis (r/min), the lines k f_mesh for the orders K1..K2, each natural frequency as a band from
all-single- to all-double-tooth contact (the widest range over every meshing condition,
the single- and double-tooth values as edges), and the crossings of the single- and
double-tooth frequencies with the orders inside the speed range.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Every tenth order is drawn darker and labelled.
LABEL_EVERY = 10
# Band labels closer than this fraction of the frequency axis are merged into one label.
LABEL_MERGE = 0.03
# The zoom panel spans the operating drum speed +- this fraction.
ZOOM = 0.1
COLOURS = {"drive-shaft": "tab:green", "rotational": "tab:blue", "planet": "tab:orange"}


def order_text(pair):
    lo, hi = pair
    if hi < lo:
        return "none"
    return f"{lo}" if lo == hi else f"{lo}-{hi}"


def draw_orders(ax, per_rpm, k1, k2, n_lo, n_hi, y_lo, y_hi, label_every, highlight):
    """Lines k f_mesh; every label_every-th labelled where it leaves the plot (0: none)."""
    for k in range(k1, k2 + 1):
        major = label_every > 0 and k % label_every == 0
        hot = highlight[0] <= k <= highlight[1]
        colour = "tab:red" if hot else ("0.45" if major else "0.82")
        ax.plot([n_lo, n_hi], [k * per_rpm * n_lo, k * per_rpm * n_hi], color=colour,
                lw=0.8 if (major or hot) else 0.4, zorder=1)
        if major:
            n_end = min(n_hi, y_hi / (k * per_rpm))
            y_end = k * per_rpm * n_end
            if n_lo <= n_end and y_lo <= y_end <= y_hi:
                ax.text(n_end, y_end, f" {k}", fontsize=6.5, color="0.25", va="bottom",
                        ha="left" if n_end >= n_hi else "center", clip_on=False)


def draw_bands(ax, bands, n_lo, n_hi, y_max, with_labels):
    labels = []
    for b in bands:
        colour = COLOURS.get(b["kind"], "tab:purple")
        lo, hi = b["f_min_hz"], b["f_max_hz"]
        ax.axhspan(lo, hi, color=colour, alpha=0.30, lw=0, zorder=2)
        for f in (b["f_single_hz"], b["f_double_hz"]):
            ax.axhline(f, color=colour, lw=0.9, zorder=3)
        if not with_labels:
            continue
        modes = b["modes"]
        name = f"mode {modes[0]}" if len(modes) == 1 else f"modes {modes[0]}-{modes[-1]}"
        text = (f"{name} {b['kind']}: {b['f_single_hz']:.4g}-{b['f_double_hz']:.4g} Hz, "
                f"orders {order_text(b['orders_at_operating_speed'])} at the operating speed")
        y = 0.5 * (lo + hi)
        if labels and y - labels[-1][0] < LABEL_MERGE * y_max:
            labels[-1][1].append(text)
        else:
            labels.append((y, [text], colour))
    for y, texts, colour in labels:
        ax.text(n_lo + 0.01 * (n_hi - n_lo), y + 0.006 * y_max, "\n".join(texts), fontsize=7.5,
                color=colour, va="bottom", ha="left", zorder=5,
                bbox=dict(facecolor="white", alpha=0.85, lw=0, pad=1.5))


def fail(msg):
    print("campbell.py: error: " + msg, file=sys.stderr)
    sys.exit(2)


def read_modes(src):
    """The modes.json of the modal scenario, with its "campbell" section; exit 2 otherwise."""
    if not os.path.isfile(src):
        fail("missing " + src + " (the modes.json a modal run writes)")
    try:
        with open(src) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        fail("cannot read %s: %s" % (src, e))
    if not isinstance(data, dict) or "campbell" not in data:
        fail(src + " has no \"campbell\" section (written by the modal executable)")
    return data


def main(src, dst):
    data = read_modes(src)
    cb = data["campbell"]
    n_lo, n_hi = cb["drum_speed_range_rpm"]
    n_op = cb["drum_speed_operating_rpm"]
    per_rpm = cb["f_mesh_hz_per_rpm"]
    k1, k2 = cb["orders"]
    bands = cb["bands"]
    f_top = max(b["f_max_hz"] for b in bands) if bands else k2 * per_rpm * n_hi
    y_max = 1.08 * f_top
    top = max(bands, key=lambda b: b["f_max_hz"]) if bands else None
    hot = top["orders_at_operating_speed"] if top else (0, -1)

    fig, (ax, az) = plt.subplots(1, 2, figsize=(14, 7.5), dpi=110,
                                 gridspec_kw={"width_ratios": [2.2, 1]})
    draw_orders(ax, per_rpm, k1, k2, n_lo, n_hi, 0, y_max, LABEL_EVERY, hot)
    draw_bands(ax, bands, n_lo, n_hi, y_max, True)
    ax.axvline(n_op, color="k", ls="--", lw=1.0, zorder=4)
    ax.set_xlim(n_lo, n_hi)
    ax.set_ylim(0, y_max)
    ax.set_xlabel("drum speed, r/min")
    ax.set_ylabel("frequency, Hz")
    model = data.get("model", {})
    ax.set_title(f"{model.get('name', '')} ({model.get('planets', '?')} planets): mesh orders "
                 f"{k1}-{k2} (every {LABEL_EVERY}th labelled; red: in the highest band at "
                 f"{n_op:.1f} r/min, dashed)", fontsize=9, pad=16)

    if top:
        # Zoom on the highest band around the operating speed, every order labelled.
        z_lo, z_hi = max(n_lo, (1 - ZOOM) * n_op), min(n_hi, (1 + ZOOM) * n_op)
        f_lo, f_hi = top["f_min_hz"], top["f_max_hz"]
        pad = 0.25 * (f_hi - f_lo)
        draw_orders(az, per_rpm, k1, k2, z_lo, z_hi, f_lo - pad, f_hi + pad, 0, hot)
        draw_bands(az, [top], z_lo, z_hi, f_hi + pad, False)
        f_op = per_rpm * n_op
        for k in range(hot[0], hot[1] + 1):
            az.text(n_op, k * f_op, f"{k} ", fontsize=7, color="tab:red", ha="right",
                    va="center", zorder=6,
                    bbox=dict(facecolor="white", alpha=0.7, lw=0, pad=0.5))
        for cond, marker in (("single", "o"), ("double", "s")):
            pts = [c for c in cb["crossings"] if c["condition"] == cond and
                   c["mode"] in top["modes"] and z_lo <= c["drum_speed_rpm"] <= z_hi]
            az.scatter([c["drum_speed_rpm"] for c in pts], [c["f_hz"] for c in pts], s=10,
                       marker=marker, facecolors="none", edgecolors="k", lw=0.6, zorder=4,
                       label=f"crossing, {cond}-tooth contact")
        az.axvline(n_op, color="k", ls="--", lw=1.0, zorder=4)
        az.set_xlim(z_lo, z_hi)
        az.set_ylim(f_lo - pad, f_hi + pad)
        az.set_xlabel("drum speed, r/min")
        az.set_title(f"highest mode: {top['f_single_hz']:.0f} Hz single-, "
                     f"{top['f_double_hz']:.0f} Hz double-tooth contact;\norders "
                     f"{order_text(hot)} inside the band at {n_op:.1f} r/min", fontsize=9,
                     pad=16)
        az.legend(loc="lower right", fontsize=7.5, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(dst)


def cli(argv=None):
    """Command line entry point: draws the diagram and prints the path written."""
    ap = argparse.ArgumentParser(
        description="Campbell diagram of a modal run: mesh-frequency orders against the "
                    "natural frequencies (the \"campbell\" section of modes.json).")
    ap.add_argument("modes_json", metavar="modes.json", help="the modal run's modes.json")
    ap.add_argument("png", metavar="campbell.png", help="figure to write")
    a = ap.parse_args(argv)
    try:
        main(a.modes_json, a.png)
    except (KeyError, TypeError, ValueError) as e:
        fail("%s: unexpected content (%s: %s)" % (a.modes_json, type(e).__name__, e))
    except OSError as e:
        fail("cannot write %s: %s" % (a.png, e))
    print(a.png)
    return 0


if __name__ == "__main__":
    sys.exit(cli())
