"""The run functions have the signatures their scenarios declare: every option by name with
its default and unit, nothing else, and a value of the wrong type refused before the run."""

import inspect
import pydoc

import pytest

import shearer
from shearer import _shearer

# The arguments of every run function besides the options, after them.
RUN_ARGS = ["keep_columns", "on_output", "signals"]
RUNS = {
    "steady_cut": RUN_ARGS,
    "scheme1": RUN_ARGS,
    "scheme2": RUN_ARGS,
    "coordinated": RUN_ARGS,
    "closed_loop": RUN_ARGS + ["supervisor", "supervisor_period"],
}


@pytest.mark.parametrize("name", sorted(RUNS))
def test_the_signature_lists_exactly_the_declared_options(name):
    fn = getattr(shearer, name)
    params = inspect.signature(fn).parameters
    declared = [o for o in _shearer._options(name) if o["keyword"] != "model"]
    # model first (a path or a Model, positional too), then every declared option, keyword
    # only, with its declared default, then the run's own arguments.
    assert list(params) == ["model"] + [o["keyword"] for o in declared] + RUNS[name]
    assert params["model"].default is None
    for o in declared:
        p = params[o["keyword"]]
        assert p.kind is inspect.Parameter.KEYWORD_ONLY, o["keyword"]
        assert p.default == o["default"], o["keyword"]


def test_the_defaults_are_the_executables():
    s1 = inspect.signature(shearer.scheme1).parameters
    assert s1["duration"].default == 6.0
    assert s1["t_change"].default == 1.0
    assert s1["rise"].default == 10.0
    assert s1["no_figures"].default is False
    assert s1["out"].default == "results/scheme1"
    assert "haul_low" not in s1  # scheme 2's reduced haul speed
    assert inspect.signature(shearer.scheme2).parameters["haul_low"].default == 0.0
    sc = inspect.signature(shearer.steady_cut).parameters
    assert sc["duration"].default == 1.0
    assert sc["settle"].default == 0.2
    assert "no_figures" not in sc  # steady_cut draws no figures
    cl = inspect.signature(shearer.closed_loop).parameters
    assert cl["t_harden"].default == 1.0
    assert "t_change" not in cl and "ramp_time" not in cl


def test_help_shows_each_option_with_its_unit():
    text = pydoc.render_doc(shearer.scheme1, renderer=pydoc.plaintext)
    assert "duration (float, s, default 6.0): simulated time, s [--duration]" in text
    assert "output_rate (float, Hz, default 25000.0)" in text
    assert "allowable_current (float, A, default 0.0)" in text
    for o in _shearer._options("scheme1"):
        if o["keyword"] != "model":
            assert o["keyword"] + " (" + o["type"] in text, o["keyword"]


@pytest.mark.parametrize("name", sorted(RUNS))
def test_a_wrong_type_raises_type_error_without_running(name, tmp_path):
    out = tmp_path / "never"
    fn = getattr(shearer, name)
    with pytest.raises(TypeError, match=r"duration='x': expected a number, not str"):
        fn(duration="x", out=str(out))
    with pytest.raises(TypeError, match="unexpected keyword argument 'duraton'"):
        fn(duraton=1.0, out=str(out))
    with pytest.raises(TypeError, match=r"seed=1.5: expected a whole number"):
        fn(seed=1.5, out=str(out))
    with pytest.raises(TypeError, match=r"out=3: expected a string or a path"):
        fn(out=3)
    assert not out.exists()  # nothing ran


def test_a_value_out_of_range_raises_value_error_without_running(tmp_path):
    out = tmp_path / "never"
    with pytest.raises(ValueError,
                       match=r"scheme1\(\): duration=700 \(--duration\): .*not in range"):
        shearer.scheme1(duration=700, out=str(out))
    with pytest.raises(ValueError, match=r"integrator=rk5 \(--integrator\)"):
        shearer.scheme1(integrator="rk5", out=str(out))
    with pytest.raises(ValueError,
                       match=r"t_harden=0.1 \(--t-harden\): 0.1 s lies inside the start-up"):
        shearer.closed_loop(t_harden=0.1, out=str(out))
    assert not out.exists()
