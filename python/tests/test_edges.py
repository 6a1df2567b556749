"""The module at its edges: list attributes, bad arguments refused before a run, errors that
name the user's object, a namespace of the module's own names."""

import math
import types

import pytest

import shearer

# Round-off of 2 pi k / N computed in C++ and in Python: a few ulps of an angle below 2 pi.
ANGLE_TOL = 1e-12  # rad


def equally_spaced(n):
    return [2 * math.pi * k / n for k in range(n)]


def test_planet_count_moves_the_default_angles(default_model):
    m = shearer.load_model(default_model)  # the file gives no planet_angles
    m.planetary.planets = 3
    assert m.planetary.planet_angles == pytest.approx(equally_spaced(3), abs=ANGLE_TOL)
    m.validate()
    back = shearer.load_model_string(m.to_string(), name="three.urdf")
    assert back.planetary.planets == 3


def test_planet_count_keeps_a_layout_of_its_own(default_model):
    m = shearer.load_model(default_model)
    step = 2 * math.pi / (17 + 67)  # one tooth of sun + ring, the assembly grid (17/67)
    own = (1 * step, 22 * step, 43 * step, 64 * step)  # the default turned by one tooth
    m.planetary.planet_angles = own
    m.planetary.planets = 3
    assert m.planetary.planet_angles == pytest.approx(own, abs=0)
    with pytest.raises(shearer.ModelError) as info:
        m.validate()
    assert info.value.attribute == "planet_angles"
    assert "4 angles given for 3 planets" in str(info.value)


def test_planet_angles_are_assigned_never_edited_in_place(default_model, tmp_path):
    m = shearer.load_model(default_model)
    assert isinstance(m.planetary.planet_angles, tuple)
    with pytest.raises(AttributeError):
        m.planetary.planet_angles.append(1.0)  # a copy would lose it silently
    m.planetary.planet_angles = []  # the default: equally spaced
    assert m.planetary.planet_angles == pytest.approx(equally_spaced(4), abs=ANGLE_TOL)
    path = str(tmp_path / "default_angles.urdf")
    m.write(path)
    assert shearer.load_model(path) == m
    with pytest.raises(TypeError, match="not a number"):
        m.planetary.planet_angles = ["a", 1.0, 2.0, 3.0]
    with pytest.raises(TypeError, match="sequence of numbers"):
        m.planetary.planet_angles = "0 90 180 270 deg"


def test_bad_signals_and_callbacks_raise_before_the_run(tmp_path):
    out = tmp_path / "never"
    with pytest.raises(ValueError, match="no signal 'nope'"):
        shearer.steady_cut(duration=0.01, out=str(out), no_progress=True,
                           on_output=lambda t, v: None, signals=["nope"])
    with pytest.raises(TypeError, match="on_output must be a callable"):
        shearer.steady_cut(duration=0.01, out=str(out), no_progress=True, on_output=5)
    with pytest.raises(TypeError, match="list of signal names"):
        shearer.steady_cut(duration=0.01, out=str(out), no_progress=True,
                           on_output=lambda t, v: None, signals="n_m_rpm")
    with pytest.raises(ValueError, match="give on_output"):
        shearer.steady_cut(duration=0.01, out=str(out), no_progress=True, signals=["n_m_rpm"])
    assert not out.exists()  # nothing ran


def test_bad_option_types_raise_before_the_run(tmp_path):
    out = tmp_path / "never"
    with pytest.raises(TypeError, match=r"duration=True: expected a number, not bool"):
        shearer.steady_cut(duration=True, out=str(out), no_progress=True)
    with pytest.raises(TypeError, match=r"no_progress=1: expected True or False"):
        shearer.steady_cut(duration=0.01, out=str(out), no_progress=1)
    with pytest.raises(TypeError, match=r"duration=\[1.2\]: expected a number, not list"):
        shearer.scheme1(duration=[1.2], out=str(out), no_progress=True)
    with pytest.raises(TypeError, match="unexpected keyword argument 'help'"):
        shearer.steady_cut(help=True, out=str(out))
    assert not out.exists()
    assert "help" not in shearer.flags("steady_cut")


def test_a_model_object_error_names_the_object(default_model, tmp_path):
    m = shearer.load_model(default_model)
    m.planetary.sun_planet.k_double = 0.5 * m.planetary.sun_planet.k_single  # N/m, invalid
    with pytest.raises(shearer.ModelError) as info:
        shearer.steady_cut(m, duration=0.01, out=str(tmp_path / "bad"), no_progress=True)
    e = info.value
    assert e.file == "<Model>"
    assert str(e).startswith("<Model>:")
    assert "shearer-model-" not in str(e)  # the deleted temporary file
    assert e.attribute == "k_double"
    # The line is a line of the model's own text.
    assert "k_double" in m.to_string().splitlines()[e.line - 1]


def test_the_namespace_holds_the_module_names_only():
    public = [n for n in dir(shearer) if not n.startswith("_")]
    for name in ("json", "np", "os", "tempfile"):
        assert name not in public
    for name in public:
        obj = getattr(shearer, name)
        if isinstance(obj, types.ModuleType):
            assert obj.__name__.startswith("shearer."), name
        else:
            assert name in shearer.__all__, name
    for name in shearer.__all__:
        assert hasattr(shearer, name), name
