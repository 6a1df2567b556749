"""The model from Python: errors with their source, typed attributes, write and validate."""

import os

import pytest

import shearer


def test_bad_model_raises_model_error_with_its_source(source_dir):
    # tests/data/invalid/negative_damping_ratio.urdf: one defect, a negative damping ratio
    # on line 164 (the C++ loader test pins the same line, element and attribute).
    path = os.path.join(source_dir, "tests", "data", "invalid", "negative_damping_ratio.urdf")
    with pytest.raises(shearer.ModelError) as info:
        shearer.load_model(path)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.file == path
    assert e.line == 164
    assert e.element == "shearer:mesh"
    assert e.attribute == "damping_ratio"
    assert "expected a value >= 0" in str(e)
    assert e.expected in str(e) and e.message in str(e)


def test_a_run_of_a_bad_model_raises_model_error(source_dir, tmp_path):
    path = os.path.join(source_dir, "tests", "data", "invalid", "k_double_below_k_single.urdf")
    with pytest.raises(shearer.ModelError) as info:
        shearer.steady_cut(path, out=str(tmp_path / "bad"), duration=0.01, no_progress=True)
    assert info.value.line == 168
    assert info.value.attribute == "k_double"


def test_a_mistyped_flag_names_the_nearest(tmp_path):
    with pytest.raises(TypeError, match="did you mean 'duration'"):
        shearer.steady_cut(duraton=0.01, out=str(tmp_path / "x"))
    with pytest.raises(ValueError, match="--duration"):
        shearer.steady_cut(duration=-1.0, out=str(tmp_path / "x"))


def test_edited_model_is_written_and_read_back(default_model, tmp_path):
    m = shearer.load_model(default_model)
    original = shearer.load_model(default_model)
    m.motor.R_s = m.motor.R_s * 1.25  # ohm
    m.planetary.sun_planet.k_single *= 0.9  # N/m, through two nested attributes
    m.drive.dtc.T_s = 1e-5  # s
    # The edits reach the model itself, not copies of its parts.
    assert m.motor.R_s == original.motor.R_s * 1.25
    assert m.planetary.sun_planet.k_single == original.planetary.sun_planet.k_single * 0.9
    assert m.drive.dtc.T_s == 1e-5
    assert m != original
    path = str(tmp_path / "edited.urdf")
    m.write(path)
    back = shearer.load_model(path)
    assert back == m
    assert back.motor.R_s == m.motor.R_s
    assert back.planetary.sun_planet.k_single == m.planetary.sun_planet.k_single
    assert back.drive.type == "dtc"
    assert back.op.w_m > 0 and back.total_ratio > 1


def test_validate_rechecks_an_edit(default_model):
    m = shearer.load_model(default_model)
    m.validate()
    m.planetary.sun_planet.k_double = 0.5 * m.planetary.sun_planet.k_single
    with pytest.raises(shearer.ModelError) as info:
        m.validate()
    assert info.value.attribute == "k_double"


def test_model_string_errors_name_the_given_file():
    with pytest.raises(shearer.ModelError) as info:
        shearer.load_model_string("<robot name='x'>", name="inline.urdf")
    assert info.value.file == "inline.urdf"
