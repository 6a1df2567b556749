"""--format hdf5 from Python: timeseries.h5 read by h5py holds the CSV's values at
its 9 significant digits, each column's unit, and summary.json; one reader for both files."""

import json

import h5py
import numpy as np
import pytest

import shearer

# A short steady cut: 0.02 s at 20 kHz, 401 rows.
SHORT_S, RATE_HZ = 0.02, 20000.0


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    """The same run written as CSV and as HDF5: (csv folder, h5 folder, h5 result)."""
    base = tmp_path_factory.mktemp("formats")
    shearer.steady_cut(duration=SHORT_S, output_rate=RATE_HZ, out=str(base / "csv"),
                       no_progress=True)
    r = shearer.steady_cut(duration=SHORT_S, output_rate=RATE_HZ, out=str(base / "h5"),
                           format="hdf5", no_progress=True)
    return base / "csv", base / "h5", r


def test_h5py_reads_the_csv_values(both):
    csv_dir, h5_dir, r = both
    assert not (h5_dir / "timeseries.csv").exists()
    text = (csv_dir / "timeseries.csv").read_text().splitlines()
    header = text[0].split(",")
    rows = [line.split(",") for line in text[1:]]
    with h5py.File(h5_dir / "timeseries.h5", "r") as f:
        assert sorted(f) == sorted(header)
        for j, name in enumerate(header):
            values = f[name][:]
            assert values.dtype == np.float64
            # The HDF5 file holds the full doubles: at %.9g they are the CSV's text.
            assert ["%.9g" % v for v in values] == [row[j] for row in rows], name
            # The in-memory columns of the run are the same doubles.
            assert np.array_equal(values, r.columns[name]), name


def test_units_and_summary_attributes(both):
    csv_dir, h5_dir, _ = both
    header = (csv_dir / "timeseries.csv").read_text().splitlines()[0].split(",")
    expected = {"time_s": "s", "n_m_rpm": "r/min", "T_cd_Nm": "N m", "F_sp1_N": "N",
                "i_rms_A": "A", "psi_s_Wb": "Wb", "v_q_m_min": "m/min", "h_mm": "mm",
                "alpha_d_rad_s2": "rad/s^2"}
    with h5py.File(h5_dir / "timeseries.h5", "r") as f:
        units = {k: f[k].attrs["unit"] for k in f}
        summary = json.loads(f.attrs["summary"])
    for name, unit in expected.items():
        assert units[name] == unit, name
    # Every column's unit is the one its CSV name carries (the shared reader's table).
    from shearer import _timeseries_io
    assert units == _timeseries_io.read_units(str(csv_dir / "timeseries.csv"))
    assert summary == json.loads((h5_dir / "summary.json").read_text())
    assert summary["run"]["timeseries"] == "timeseries.h5"


def test_one_reader_for_both_formats(both):
    csv_dir, h5_dir, _ = both
    a = shearer.read_timeseries(csv_dir)
    b = shearer.read_timeseries(h5_dir / "timeseries.h5")
    assert list(a) == list(b)
    for name in a:
        assert ["%.9g" % v for v in b[name]] == ["%.9g" % v for v in a[name]], name
