#!/usr/bin/python3
"""Overlay two schemes' results on shared axes.

Run as ``/usr/bin/python3 viz/compare_figures.py RESULTS_DIR_1 RESULTS_DIR_2 OUT_DIR``.
Reads each folder's timeseries.csv (or timeseries.h5) and summary.json (as viz/figures.py does) and writes
into OUT_DIR: compare_rms_current.png (filtered RMS current with each allowable value),
compare_drum_load.png (drum load M_d, kN m) and compare_drum_speed.png (drum speed n_d,
r/min). Curves are labelled from the summaries' scenario names ("scheme1" shows as "scheme 1");
each scheme's phases are marked by boundary lines and labels in its colour.
Prints the paths written; exit status 2 when an input is missing or unreadable.
"""

import argparse
import os
import sys

sys.dont_write_bytecode = True  # importing figures.py must not leave __pycache__ in viz/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import figures  # noqa: E402  (after the path and bytecode settings)
from figures import plt, plot_dense, InputError  # noqa: E402
from matplotlib.transforms import blended_transform_factory  # noqa: E402

SCHEME_COLOURS = ("C0", "C3")
COMPARE_COLUMNS = ("time_s", "n_d_rpm", "M_d_Nm")


def labels(runs):
    """Legend labels of the two runs from their summaries ('scheme 1', 'scheme 2').

    Equal scenario names (one scheme on two models, say) get the folder name added.
    """
    out = [r.scenario_label for r in runs]
    if out[0] == out[1]:
        out = ["%s [%s]" % (n, os.path.basename(os.path.normpath(r.folder)))
               for n, r in zip(out, runs)]
    return out


def mark_phases(ax, runs):
    """Each scheme's phase boundaries as lines in its colour, names in a row of its own."""
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    for i, r in enumerate(runs):
        colour = SCHEME_COLOURS[i]
        y = 0.98 - 0.06 * i
        for name, t0, t1 in r.phases:
            ax.axvspan(t0, t1, ymin=y - 0.05, ymax=y + 0.01, color=colour, alpha=0.08,
                       linewidth=0)
            for tb in (t0, t1):
                ax.axvline(tb, color=colour, linestyle=":", linewidth=0.8, alpha=0.7)
            if name:
                ax.text(0.5 * (t0 + t1), y, name, transform=trans, ha="center", va="top",
                        fontsize=7, color=colour, clip_on=True)


def compare_title(runs, what):
    """Title naming both scenarios and their model(s)."""
    models = sorted({r.model for r in runs})
    names = labels(runs)
    return "%s: %s vs %s\nmodel: %s" % (what, names[0], names[1], ", ".join(models))


def overlay(runs, column, scale, ylabel, what, path, allowable=False):
    """One overlay figure of `column` (times `scale`) for both runs; returns path."""
    fig, axes = figures.new_figure(1, 3.8)
    ax = axes[0]
    t_end = 0.0
    names = labels(runs)
    for i, r in enumerate(runs):
        t = r.data["time_s"]
        t_end = max(t_end, t[-1])
        plot_dense(ax, t, r.data[column] * scale, color=SCHEME_COLOURS[i], alpha=0.85,
                   label=names[i] + r.ending)
    if allowable:
        limits = [r.allowable_current for r in runs]
        if limits[0] is not None and limits[0] == limits[1]:
            ax.axhline(limits[0], color="k", linestyle="--", linewidth=1.0,
                       label="allowable %.0f A" % limits[0])
        else:
            for i, a in enumerate(limits):
                if a is not None:
                    ax.axhline(a, color=SCHEME_COLOURS[i], linestyle="--", linewidth=1.0,
                               label="allowable, %s: %.0f A" % (names[i], a))
    mark_phases(ax, runs)
    figures.add_headroom(ax, 0.15)
    ax.set_ylabel(ylabel)
    ax.set_xlabel("time t (s)")
    ax.set_xlim(min(r.data["time_s"][0] for r in runs), t_end)
    ax.grid(True, linewidth=0.3, alpha=0.6)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(compare_title(runs, what))
    fig.tight_layout()
    fig.savefig(path, dpi=figures.DPI)
    plt.close(fig)
    return path


def make_comparison(dir1, dir2, out_dir):
    """Write the comparison figures into out_dir; return the paths written."""
    runs = [figures.load_results(d, COMPARE_COLUMNS) for d in (dir1, dir2)]
    os.makedirs(out_dir, exist_ok=True)
    out = []
    if all(r.has("i_rms_A") for r in runs):
        out.append(overlay(runs, "i_rms_A", 1.0, "RMS current (A)",
                           "filtered RMS a-phase current",
                           os.path.join(out_dir, "compare_rms_current.png"), allowable=True))
    else:
        print("note: i_rms_A missing in a folder, compare_rms_current.png not drawn",
              file=sys.stderr)
    out.append(overlay(runs, "M_d_Nm", 1e-3, "drum load $M_d$ (kN m)", "drum load",
                       os.path.join(out_dir, "compare_drum_load.png")))
    out.append(overlay(runs, "n_d_rpm", 1.0, "drum speed $n_d$ (r/min)", "drum speed",
                       os.path.join(out_dir, "compare_drum_speed.png")))
    return out


def main(argv=None):
    """Command line entry point."""
    ap = argparse.ArgumentParser(
        description="Overlay two schemes' results (RMS current, drum load, drum speed).")
    ap.add_argument("results_dir_1", metavar="RESULTS_DIR_1", help="scheme 1 results folder")
    ap.add_argument("results_dir_2", metavar="RESULTS_DIR_2", help="scheme 2 results folder")
    ap.add_argument("out_dir", metavar="OUT_DIR", help="folder for the PNGs (created)")
    args = ap.parse_args(argv)
    try:
        paths = make_comparison(args.results_dir_1, args.results_dir_2, args.out_dir)
    except InputError as e:
        print("compare_figures.py: error: %s" % e, file=sys.stderr)
        return 2
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
