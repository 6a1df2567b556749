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
    m.drive.T_s = 1e-5  # s
    # The edits reach the model itself, not copies of its parts.
    assert m.motor.R_s == original.motor.R_s * 1.25
    assert m.planetary.sun_planet.k_single == original.planetary.sun_planet.k_single * 0.9
    assert m.drive.T_s == 1e-5
    assert m != original
    path = str(tmp_path / "edited.urdf")
    m.write(path)
    back = shearer.load_model(path)
    assert back == m
    assert back.motor.R_s == m.motor.R_s
    assert back.planetary.sun_planet.k_single == m.planetary.sun_planet.k_single
    assert back.drive.type == "dtc"
    assert back.operating_point.motor_speed > 0 and back.total_ratio > 1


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


# Each model class and the element whose attributes it carries (models/README.md).
ELEMENT_CLASSES = {
    "shearer:operating_point": shearer.OperatingPoint,
    "shearer:motor": shearer.MotorParams,
    "shearer:drive": shearer.DriveParams,
    "shearer:shaft": shearer.ShaftParams,
    "shearer:planetary": shearer.PlanetaryParams,
    "shearer:parallel_stage": shearer.SpurStageParams,
    "shearer:mesh": shearer.MeshParams,
    "shearer:fault": shearer.ToothFaultParams,
    "shearer:drum": shearer.DrumParams,
    "shearer:coal": shearer.CoalParams,
}


def readme_attributes(source_dir):
    """{element: [attribute, ...]} from the tables of models/README.md."""
    table, element = {}, None
    with open(os.path.join(source_dir, "models", "README.md"), encoding="utf-8") as f:
        for line in f:
            if line.startswith("### `shearer:"):
                element = line.split("`")[1]
                table[element] = []
            elif element and line.startswith("| `"):
                table[element].append(line.split("`")[1])
    return table


def test_every_attribute_of_the_file_is_a_documented_property(source_dir):
    table = readme_attributes(source_dir)
    assert set(table) == set(ELEMENT_CLASSES)
    structural = {("shearer:mesh", "kind"), ("shearer:shaft", "name")}
    for element, cls in ELEMENT_CLASSES.items():
        for attribute in table[element]:
            if (element, attribute) in structural:
                continue
            name = attribute + "_" if attribute in ("from",) else attribute
            prop = getattr(cls, name)
            assert element in prop.__doc__ and "Unit:" in prop.__doc__, (element, attribute)


def test_a_property_checks_type_and_range_as_the_loader(default_model):
    m = shearer.load_model(default_model)
    with pytest.raises(TypeError, match="expected a number"):
        m.motor.R_s = "0.1"
    with pytest.raises(TypeError, match="expected an int"):
        m.motor.pole_pairs = 2.0
    with pytest.raises(ValueError, match="out of range, expected > 0"):
        m.planetary.module = 0.0
    with pytest.raises(ValueError, match="not one of"):
        m.drive.type = "servo"
    assert m == shearer.load_model(default_model)  # nothing changed by the refused values
    m.drive.type = "dol"  # a choice selects the kind; the grid's values are the file's
    assert m.drive.dol_voltage == m.motor.rated_voltage
