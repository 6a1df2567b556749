#!/usr/bin/python3
"""Do the highest natural frequencies stand out during a speed ramp? (docs/vibration.md)

Run as ``/usr/bin/python3 viz/vibration_study.py OUT.png LABEL=RESULTS_DIR ...`` on the
results folders of scheme runs (scheme1 or scheme2 written by the C++ runner, with
summary.json, timeseries.csv (or timeseries.h5) and the maps stft_alpha_d_8k.stft and stft_alpha_s_8k.stft).

For each folder and each signal (alpha_d and alpha_s from their maps; T_sun, F_sp1 and
T_ring from timeseries.csv with the same STFT definition, src/analysis/stft.h) the
amplitude map is averaged in dB over the frames that lie wholly inside the speed ramp
(the first speed ramp of the scenario definition in summary.json). The prominence of a natural frequency f_n
is the highest ramp-averaged level within +-2 % of f_n minus the median level of the band
from 0.7 times the lowest to 1.3 times the highest of the two top modes, dB. Prints one
table row per folder and signal, and draws the ramp-averaged spectra of alpha_s and alpha_d
with the natural frequencies of single- and double-tooth contact as dashed lines.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures  # noqa: E402  (the figure set's readers and STFT definition)

plt = figures.plt
# A peak within this fraction of a natural frequency is at that mode (the match tolerance
# of the scheme summaries, src/app/scheme_run.cpp).
MODE_REL = 0.02
# The reference band of the prominence, as fractions of the lowest and highest top mode.
BAND_LO, BAND_HI = 0.70, 1.30
CSV_SIGNALS = ("T_sun_Nm", "F_sp1_N", "T_ring_Nm")


def ramp_window(summary):
    """(t0, t1) of the speed ramp, s: the scenario's first speed ramp."""
    try:
        r = summary["scenario"]["definition"]["speed_ramps"][0]
        return float(r["t0_s"]), float(r["t1_s"])
    except (KeyError, IndexError, TypeError, ValueError):
        raise figures.InputError("summary.json has no speed ramp")


def ramp_average_db(t, f, amp, t0, t1, window_s):
    """Mean over the frames wholly inside [t0, t1] of 20 log10(amp), per bin."""
    keep = (t - window_s / 2 >= t0) & (t + window_s / 2 <= t1)
    if not keep.any():
        raise figures.InputError("no frame inside the ramp %.3f-%.3f s" % (t0, t1))
    z = np.asarray(amp, float)[keep]
    return 20 * np.log10(np.maximum(z, 1e-30)).mean(axis=0)


def prominence(f, level, f_mode, lo, hi):
    """Highest level within +-MODE_REL of f_mode minus the median over [lo, hi], dB, and
    the frequency of that highest level, Hz."""
    band = (f >= lo) & (f <= hi)
    near = (f >= f_mode * (1 - MODE_REL)) & (f <= f_mode * (1 + MODE_REL))
    i = np.flatnonzero(near)[np.argmax(level[near])]
    return level[i] - np.median(level[band]), f[i]


def study(folder):
    """Ramp-averaged spectra and prominences of one results folder."""
    summary = figures.read_summary(os.path.join(folder, "summary.json"))
    modes = summary.get("modes_Hz") or {}
    if not modes.get("single") or not modes.get("double"):
        raise figures.InputError("%s: summary.json has no modes_Hz" % folder)
    f_s, f_d = max(modes["single"]), max(modes["double"])
    lo, hi = BAND_LO * min(f_s, f_d), BAND_HI * max(f_s, f_d)
    t0, t1 = ramp_window(summary)
    out = {"modes": modes, "top": (f_s, f_d), "band": (lo, hi), "signals": {}}
    maps = {}
    for sym in ("alpha_s", "alpha_d"):
        h, t, f, amp = figures.read_stft(figures.find_stft(folder, "stft_%s_8k" % sym))
        maps[sym + "_rad_s2"] = (t, f, amp, float(h["window_s"]))
    data = figures.read_timeseries(figures.timeseries_path(folder, summary))
    ts = data["time_s"]
    fs = (len(ts) - 1) / (ts[-1] - ts[0])
    w = maps["alpha_d_rad_s2"][3]
    for name in CSV_SIGNALS:
        t, f, amp = figures.numpy_stft(data[name], fs, ts[0], w, 0.75, 0.0, 8000.0)
        maps[name] = (t, f, amp, w)
    for name, (t, f, amp, window_s) in maps.items():
        level = ramp_average_db(np.asarray(t), np.asarray(f), amp, t0, t1, window_s)
        f = np.asarray(f)
        p_s, at_s = prominence(f, level, f_s, lo, hi)
        p_d, at_d = prominence(f, level, f_d, lo, hi)
        out["signals"][name] = {"f": f, "level": level, "single": (p_s, at_s),
                                "double": (p_d, at_d)}
    ridges = []
    for key in ("stft_ridges_top_modes_alpha_s", "stft_ridges_top_modes"):
        for r in summary.get(key) or []:
            if t0 <= r["t_s"] <= t1:
                ridges.append((key, r["f_Hz"], r["mode_relative_error"], r["mode_condition"]))
    out["ridges"] = ridges
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("png", help="figure to write")
    ap.add_argument("runs", nargs="+", metavar="LABEL=DIR", help="results folders")
    a = ap.parse_args(argv)
    runs = []
    for spec in a.runs:
        label, _, folder = spec.partition("=")
        runs.append((label, study(folder)))
    print("%-22s %-16s %9s %9s %16s %16s" % ("run", "signal", "f_single", "f_double",
                                             "prom. single dB", "prom. double dB"))
    for label, r in runs:
        for name, s in r["signals"].items():
            print("%-22s %-16s %9.0f %9.0f %9.1f @%5.0f %9.1f @%5.0f"
                  % (label, name, r["top"][0], r["top"][1], s["single"][0], s["single"][1],
                     s["double"][0], s["double"][1]))
        for key, f, err, cond in r["ridges"]:
            print("%-22s ramp ridge %s: %.0f Hz, %.1f %% from %s" %
                  (label, key.replace("stft_ridges_top_modes", "top") or "alpha_d", f,
                   100 * err, cond or "no mode"))
    fig, axes = plt.subplots(2, 1, figsize=(figures.FIG_WIDTH_IN, 7.5), sharex=True)
    for ax, name in zip(axes, ("alpha_s_rad_s2", "alpha_d_rad_s2")):
        for i, (label, r) in enumerate(runs):
            s = r["signals"][name]
            band = (s["f"] >= 3000) & (s["f"] <= 6500)
            ax.plot(s["f"][band], s["level"][band], color="C%d" % i, lw=1.0, label=label)
            for cond, ls in (("single", "--"), ("double", ":")):
                ax.axvline(max(r["modes"][cond]), color="C%d" % i, ls=ls, lw=0.8)
        sym, unit = figures.split_column(name)
        ax.set_ylabel("ramp mean of 20 log10 |%s| (dB re 1 %s)" % (sym, unit), fontsize=8)
        ax.set_title("%s, averaged over the speed ramp; dashed: highest mode in single-, "
                     "dotted: in double-tooth contact" % sym, fontsize=9)
        ax.legend(fontsize=7, loc="lower left")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("frequency f (Hz)")
    fig.tight_layout()
    fig.savefig(a.png, dpi=figures.DPI)
    print(a.png)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except figures.InputError as e:
        print("vibration_study.py: error: %s" % e, file=sys.stderr)
        sys.exit(2)
