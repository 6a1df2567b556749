#!/usr/bin/python3
"""Read a run's time series, timeseries.csv or timeseries.h5 (--format csv|hdf5).

One reader for the figure scripts of viz/ and the Python module (shearer.read_timeseries):
read_timeseries(path) gives {column name: float64 array} for either file, h5py imported
only when an .h5 file is read. docs/output_formats.md describes both files.

As a command: timeseries_io.py PATH (a results folder or a time-series file) prints the
file read, its rows and each column with its unit (the HDF5 "unit" attribute, or the
suffix of the CSV name).
"""

import argparse
import json
import os
import sys

import numpy as np

CSV_NAME, H5_NAME = "timeseries.csv", "timeseries.h5"
# The unit of a column from its name's suffix, as src/sim/recorder.cpp columnUnit(): the
# longest suffix first; a name without one is dimensionless ("1").
SUFFIX_UNITS = [("_rad_s2", "rad/s^2"), ("_m_min", "m/min"), ("_rpm", "r/min"), ("_Nm", "N m"),
                ("_Hz", "Hz"), ("_Wb", "Wb"), ("_mm", "mm"), ("_s", "s"), ("_N", "N"),
                ("_A", "A"), ("_W", "W")]


class InputError(Exception):
    """An input file is missing or unreadable; the message says which and why."""


def column_unit(name):
    """The unit a column's name carries (time_s: "s", T_cd_Nm: "N m")."""
    for suffix, unit in SUFFIX_UNITS:
        if len(name) > len(suffix) and name.endswith(suffix):
            return unit
    return "1"


def timeseries_path(folder, summary=None):
    """The time-series file of a results folder: the one summary.json's run.timeseries names
    (`summary`, a dict, or read from the folder), else timeseries.h5 or timeseries.csv,
    whichever exists (the CSV when neither does, so that the error names it)."""
    if summary is None:
        try:
            with open(os.path.join(folder, "summary.json")) as f:
                summary = json.load(f)
        except (OSError, ValueError):
            summary = {}
    run = summary.get("run") if isinstance(summary, dict) else None
    named = run.get("timeseries") if isinstance(run, dict) else None
    if named in (CSV_NAME, H5_NAME):
        return os.path.join(folder, named)
    h5 = os.path.join(folder, H5_NAME)
    return h5 if os.path.isfile(h5) else os.path.join(folder, CSV_NAME)


def _read_csv(path):
    """A recorder CSV (header of symbol_unit names), numpy's C parser (np.loadtxt). A last
    line cut short by a run that was killed while writing is dropped."""
    with open(path, "rb") as f:
        raw = f.read()
    if not raw.strip():
        raise InputError("%s is empty" % path)
    first_nl = raw.find(b"\n")
    if first_nl < 0:
        raise InputError("%s has a header but no data rows" % path)
    names = raw[:first_nl].decode("ascii", "replace").strip().split(",")
    complete_rows = raw.count(b"\n") - 1
    if not raw.endswith(b"\n"):
        print("warning: %s: last line incomplete, dropped" % path, file=sys.stderr)
    del raw
    if complete_rows < 1:
        return {n: np.zeros(0) for n in names}
    try:
        table = np.loadtxt(path, delimiter=",", skiprows=1, max_rows=complete_rows,
                           ndmin=2, dtype=np.float64)
    except ValueError as e:
        raise InputError("%s: cannot parse: %s" % (path, e))
    if table.shape[1] != len(names):
        raise InputError("%s: %d header names but %d values per row"
                         % (path, len(names), table.shape[1]))
    return {n: table[:, i] for i, n in enumerate(names)}


def _open_h5(path):
    """The file opened for SWMR reading: a run killed while writing leaves it marked open,
    which a plain read refuses."""
    import h5py  # only for an .h5 file
    try:
        return h5py.File(path, "r", libver="latest", swmr=True)
    except OSError as e:
        raise InputError("%s: cannot read as HDF5: %s" % (path, e))


def _creation_order(f):
    """The names of the root group in the order the recorder created them (the CSV's
    column order): h5py itself iterates in name order."""
    import h5py
    names = []
    try:
        f.id.links.iterate(lambda n: names.append(n.decode()), idx_type=h5py.h5.INDEX_CRT_ORDER)
    except (KeyError, ValueError, RuntimeError, OSError):  # a file that tracks no order
        names = list(f)
    return names


def _read_h5(path):
    """A timeseries.h5: every dataset, cut to the rows of time_s (written last in every
    block, so a killed run's file reads as whole rows)."""
    with _open_h5(path) as f:
        names = [k for k in _creation_order(f) if getattr(f[k], "ndim", None) == 1]
        if not names:
            raise InputError("%s holds no column" % path)
        rows = len(f["time_s"]) if "time_s" in names else min(len(f[k]) for k in names)
        return {k: np.asarray(f[k][:rows], dtype=np.float64) for k in names}


def read_timeseries(path, min_rows=0):
    """{column name: float64 array} of timeseries.csv or timeseries.h5 (by the extension);
    InputError when the file is missing, unreadable or holds fewer than `min_rows` rows."""
    if not os.path.isfile(path):
        raise InputError("missing %s" % path)
    data = _read_h5(path) if path.endswith(".h5") else _read_csv(path)
    rows = len(next(iter(data.values()))) if data else 0
    if rows < min_rows:
        raise InputError("%s has fewer than %d complete data rows" % (path, min_rows))
    return data


def read_units(path):
    """{column name: unit} of a time-series file: the HDF5 "unit" attributes, or the
    units of the CSV header's names."""
    if path.endswith(".h5"):
        with _open_h5(path) as f:
            return {k: f[k].attrs["unit"] for k in f if "unit" in f[k].attrs}
    with open(path) as f:
        return {n: column_unit(n) for n in f.readline().strip().split(",")}


def read_h5_summary(path):
    """The summary attached to a timeseries.h5 (summary.json as a dict), None when the run
    did not end (killed) and none was attached."""
    with _open_h5(path) as f:
        text = f.attrs.get("summary")
    if text is None:
        return None
    return json.loads(text.decode() if isinstance(text, bytes) else text)


def main(argv=None):
    p = argparse.ArgumentParser(
        prog="timeseries_io.py",
        description="Print a run's time series: the file, its rows, each column and unit.")
    p.add_argument("path", help="results folder or timeseries.csv / timeseries.h5")
    a = p.parse_args(argv)
    path = timeseries_path(a.path) if os.path.isdir(a.path) else a.path
    try:
        data = read_timeseries(path)
        units = read_units(path)
    except InputError as e:
        p.exit(2, "%s: error: %s\n" % (p.prog, e))
    rows = len(next(iter(data.values()))) if data else 0
    print("%s: %d rows" % (path, rows))
    for name in data:
        print("  %-20s %s" % (name, units.get(name, "")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
