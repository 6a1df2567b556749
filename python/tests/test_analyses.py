"""Analyses from Python: the modal executable's frequencies, an STFT of a known tone."""

import json
import math
import os
import subprocess

import numpy as np

import shearer


def test_modal_frequencies_are_those_of_modes_json(build_dir, default_model, tmp_path):
    out = tmp_path / "modal"
    subprocess.run([os.path.join(build_dir, "modal"), "--out", str(out), "--no-figures"],
                   check=True, stdout=subprocess.DEVNULL)
    with open(out / "modes.json") as f:
        ref = json.load(f)
    r = shearer.modal(default_model)
    assert r["coordinates"] == ref["coordinates"]
    assert [c["name"] for c in r["conditions"]] == [c["name"] for c in ref["conditions"]]
    # modes.json holds each double with 17 significant digits: it reads back exactly.
    for name, f_hz in ref["frequencies_hz"].items():
        assert list(r["frequencies_hz"][name]) == f_hz, name
    nq = len(r["coordinates"])
    assert r["shapes"]["single"].shape == (len(ref["frequencies_hz"]["single"]), nq)
    assert np.allclose(r["kinetic_share"]["single"].sum(axis=1), 1.0, rtol=0, atol=1e-12)


def test_stft_of_a_tone_on_a_bin(tmp_path):
    # A sinusoid of amplitude A on a bin centre shows as A at that bin (src/analysis/stft.h).
    fs, f0, A = 10000.0, 500.0, 2.0  # Hz, Hz, signal units
    n = int(fs)  # one second
    x = [A * math.sin(2 * math.pi * f0 * k / fs) for k in range(n)]
    s = shearer.stft(x, fs, window_s=0.02, f_max=2000.0)  # 50 Hz bins: 500 Hz is a centre
    j = int(np.argmin(np.abs(s["f"] - f0)))
    # Tolerance: the float32 amplitudes and the DFT's round-off (relative 1e-5).
    assert np.allclose(s["amp"][:, j], A, rtol=1e-5)
    rid = shearer.ridges(s, count=1, min_separation_hz=100.0)
    assert rid.shape == (1, 3)
    # The parabolic refinement of a peak on a bin centre stays on it (within 1e-6 Hz of
    # round-off of the log-parabola vertex).
    assert abs(rid[0, 1] - f0) < 1e-6
