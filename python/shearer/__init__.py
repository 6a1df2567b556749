"""shearer-sim from Python: models, the executables' runs, a supervisor in Python, analyses.

A run function has the name of its executable (steady_cut, scheme1, scheme2, closed_loop,
coordinated) and takes the options its scenario declares as keyword arguments: the flag's
name with underscores, the same default, unit and checks (``inspect.signature(scheme1)``
and ``help(scheme1)`` list them, ``flags("scheme1")`` too): ``scheme1(duration=2.0,
no_figures=True)`` runs as ``scheme1 --duration 2.0 --no-figures`` does, through the same
library code, and writes the same output folder. A value of the wrong type raises
TypeError, one out of range ValueError, both before the run; a bad model raises ModelError
(file, line, element, attribute, message, expected).

A run releases the GIL. Ctrl-C (SIGINT) or SIGTERM during a run stops it as it stops an
executable: the data up to the stop are kept and written, and the result says
``ended == "interrupted"`` (no KeyboardInterrupt is raised; check ``result.interrupted``).
A runtime guard that stops a run says so in ``ended`` ("guard: ...").
"""

# Imported under private names: the package's namespace holds only its own API.
import difflib as _difflib
import inspect as _inspect
import json as _json
import os as _os
import tempfile as _tempfile

import numpy as _np

from . import _shearer
from ._shearer import (  # noqa: F401  (the public API)
    BodyParams,
    CoalParams,
    DriveParams,
    DrumParams,
    MeshParams,
    Model,
    ModelError,
    MotorParams,
    OperatingPoint,
    PlanetaryParams,
    ShaftParams,
    SpurStageParams,
    SupervisorInputs,
    SupervisorLawParams,
    SupervisorParams,
    SupervisorState,
    ToothFaultParams,
    flags,
    load_model,
    load_model_string,
    ridges,
    stft,
)

__version__ = _shearer.__version__

__all__ = [
    "BodyParams", "CoalParams", "DriveParams", "DrumParams", "MeshParams", "Model",
    "ModelError", "MotorParams", "OperatingPoint", "PlanetaryParams", "RunResult",
    "ShaftParams", "SpurStageParams", "SupervisorInputs", "SupervisorLawParams",
    "SupervisorParams", "SupervisorState", "ToothFaultParams", "closed_loop", "coordinated",
    "flags", "load_model", "load_model_string", "modal", "read_csv", "read_timeseries",
    "ridges", "scheme1", "scheme2", "steady_cut", "stft",
]

# The file name a ModelError gives for a Model passed as an object (its line is a line of
# model.to_string()).
_MODEL_OBJECT_NAME = "<Model>"


class RunResult:
    """What a run gave: the columns of timeseries.csv, summary.json, how it ended.

    columns: {CSV header: numpy array}, one value per output row, in the column's unit
        (the header's suffix); the full doubles (the CSV holds them at 9 significant digits).
        Empty when the run was made with keep_columns=False.
    summary: summary.json as a dict (the executable's, written to ``out`` as well).
    ended: "completed", "interrupted", or "guard: <diagnosis>".
    out: the output folder (absolute path).
    """

    def __init__(self, raw, out):
        data = raw["data"]
        self.columns = {name: _np.ascontiguousarray(data[:, i]) for i, name in enumerate(raw["names"])}
        self.summary = _json.loads(raw["summary"])
        self.ended = self.summary["run"]["ended_by"]
        self.out = out

    @property
    def completed(self):
        """True when the run reached its end time."""
        return bool(self.summary["run"]["completed"])

    @property
    def interrupted(self):
        """True when a signal (Ctrl-C, SIGTERM) stopped the run."""
        return self.ended == "interrupted"

    @property
    def t_end(self):
        """Simulated time reached, s."""
        return float(self.summary["run"]["t_end_s"])

    def __repr__(self):
        rows = len(next(iter(self.columns.values()))) if self.columns else 0
        return f"RunResult(ended={self.ended!r}, t_end={self.t_end} s, rows={rows}, out={self.out!r})"


def _check_callback(on_output, signals):
    """TypeError or ValueError, before a run, for an on_output or signals that cannot work."""
    if on_output is not None and not callable(on_output):
        raise TypeError("on_output must be a callable on_output(t, values), got %s"
                        % type(on_output).__name__)
    if signals is None:
        return []
    if isinstance(signals, (str, bytes)) or not hasattr(signals, "__iter__"):
        raise TypeError("signals must be a list of signal names (str), got %s"
                        % type(signals).__name__)
    signals = list(signals)
    for s in signals:
        if not isinstance(s, str):
            raise TypeError("signals: %r is not a signal name (str)" % (s,))
    if signals and on_output is None:
        raise ValueError("signals name what on_output receives; give on_output as well")
    return signals


def _run(name, model, keep_columns, on_output, signals, call, options):
    """Runs scenario `name`; `model` is a path or a Model (written to a temporary file)."""
    signals = _check_callback(on_output, signals)
    options = dict(options)
    with _tempfile.TemporaryDirectory(prefix="shearer-model-") as tmp:
        written = None
        if isinstance(model, Model):
            written = _os.path.join(tmp, "model.urdf")
            model.write(written)
            options["model"] = written
        elif model is not None:
            options["model"] = model
        out = options.get("out") or flags(name)["out"][0]
        try:
            raw = call(options, keep_columns, on_output, signals)
        except ModelError as e:
            if written is None:
                raise
            raise _renamed(e, written) from None
    return RunResult(raw, _os.path.abspath(_os.fspath(out)))


# The Python type of each declared option type (src/app/option.h, OptionInfo::type).
_TYPES = {"bool": bool, "int": int, "uint": int, "float": float, "str": str,
          "list[float]": list, "list[str]": list}
# The arguments of every run function besides the options: (name, default).
_RUN_ARGUMENTS = (("keep_columns", True), ("on_output", None), ("signals", None))


def _option_line(o):
    """One option of a run function's docstring: keyword (type, unit, default): help, and
    its range or choices."""
    unit = ", " + o["unit"] if o["unit"] else ""
    limits = ""
    if o["range"] is not None:
        limits = " Range [%g, %g]." % tuple(o["range"])
    elif o["choices"]:
        limits = " One of %s." % ", ".join(o["choices"])
    return "    %s (%s%s, default %r): %s [%s]%s" % (o["keyword"], o["type"], unit, o["default"],
                                                     o["help"], o["flag"], limits)


def _run_function(name, doc, call, extra=()):
    """The run function `name`: its signature and docstring made from the options its
    scenario declares (_shearer._options(name)), `extra` ((name, default) pairs) after them."""
    options = _shearer._options(name)
    P = _inspect.Parameter
    params = [P("model", P.POSITIONAL_OR_KEYWORD, default=None)]
    for o in options:
        if o["keyword"] != "model":
            params.append(P(o["keyword"], P.KEYWORD_ONLY, default=o["default"],
                            annotation=_TYPES[o["type"]]))
    for arg, default in _RUN_ARGUMENTS + tuple(extra):
        params.append(P(arg, P.KEYWORD_ONLY, default=default))
    signature = _inspect.Signature(params)
    model_default = next(o["default"] for o in options if o["keyword"] == "model")

    def run(*args, **kwargs):
        try:
            given = dict(signature.bind(*args, **kwargs).arguments)
        except TypeError as e:
            near = _difflib.get_close_matches(str(e).rpartition("'")[0].rpartition("'")[2],
                                              list(signature.parameters), n=1)
            raise TypeError("%s(): %s%s" % (name, e, "; did you mean %r?" % near[0] if near
                                            else "")) from None
        model = given.pop("model", None)
        rest = {arg: given.pop(arg, default) for arg, default in _RUN_ARGUMENTS + tuple(extra)}
        more = {arg: rest[arg] for arg, _ in extra}
        return _run(name, model, rest["keep_columns"], rest["on_output"], rest["signals"],
                    lambda opts, keep, cb, sig: call(opts, keep, cb, sig, **more), given)

    run.__name__ = run.__qualname__ = name
    run.__module__ = __name__
    run.__signature__ = signature
    run.__doc__ = (doc + "\n\nmodel: a path or a Model (None: the option's default, %s).\n"
                   "Options (keyword (type, unit, default): help [the executable's flag]):\n%s"
                   % (model_default,
                      "\n".join(_option_line(o) for o in options if o["keyword"] != "model")))
    return run


def _renamed(error, path):
    """The ModelError `error` of the temporary file `path` as one of the Model object."""
    e = ModelError(str(error).replace(path, _MODEL_OBJECT_NAME))
    for attr in ("line", "element", "attribute", "message", "expected"):
        setattr(e, attr, getattr(error, attr, None))
    e.file = _MODEL_OBJECT_NAME
    e.message = (e.message or "").replace(path, _MODEL_OBJECT_NAME)
    return e


steady_cut = _run_function("steady_cut", """The model at its operating point (the steady_cut executable).

on_output(t, values): called at every output row (t in s) with {signal: value} for the
names in `signals` (CSV headers or optional signals such as "alpha_s_rad_s2"; default
every CSV column). It holds the GIL at each row, which makes a run several times slower
at the default 25 kHz output rate: ask for few signals or a lower output_rate.
keep_columns: keep every row in memory (RunResult.columns).""",
                           lambda o, k, cb, sig: _shearer._run("steady_cut", o, k, cb, sig))

scheme1 = _run_function("scheme1", "The paper's scheme 1 (the scheme1 executable). See steady_cut.",
                        lambda o, k, cb, sig: _shearer._run("scheme1", o, k, cb, sig))

scheme2 = _run_function("scheme2", "The paper's scheme 2 (the scheme2 executable). See steady_cut.",
                        lambda o, k, cb, sig: _shearer._run("scheme2", o, k, cb, sig))

coordinated = _run_function(
    "coordinated", "The coordinated scheme (the coordinated executable). See steady_cut.",
    lambda o, k, cb, sig: _shearer._run("coordinated", o, k, cb, sig))

closed_loop = _run_function("closed_loop", """The seam hardens and a supervisor reacts (the closed_loop executable).

supervisor: None (the option scheme decides: "1", "2" or "c"), or a law in Python,
supervisor(params, state, inputs) -> commands, called every supervisor_period (s) from
t_harden on by the same event handler as the C++ laws, with the same arguments:
params (SupervisorLawParams: settings I_allow A, w_max rad/s, phase_s s, v_low m/s, ...),
state (SupervisorState: triggered, w_cmd rad/s, cycles; the memory kept in the Simbody
State, valid during the call only) and inputs (SupervisorInputs: t s, i_rms A,
w_ref rad/s, v_haul m/s, w_m rad/s, T_e N m, theta_d rad, w_d rad/s). It returns None or
a dict with any of speed_reference (rad/s), speed_ramp and haul_ramp, each a tuple
(t0 s, t1 s, target rad/s or m/s). shearer.schemes.NaiveScheme2 is the C++ scheme 2
written this way. An exception in the law stops the run and is raised after the results
are written. See steady_cut for on_output, signals and keep_columns.""",
                            lambda o, k, cb, sig, supervisor, supervisor_period:
                            _shearer._closed_loop(o, k, cb, sig, supervisor, supervisor_period),
                            extra=(("supervisor", None), ("supervisor_period", 1e-3)))


def modal(model=None, stiffness="analytic", mesh_form="generalized", combinations=True):
    """Natural frequencies of every meshing condition (the modal executable's analysis).

    model: a Model, a path, or None (models/shearer.urdf). Returns a dict: coordinates
    (names), conditions (list of dicts: name, cycle_fraction, tau_cycles, ...), and per
    condition name frequencies_hz (array, Hz, mode 0 the rigid-body mode), shapes and
    kinetic_share (modes x coordinates arrays; shapes in rad with the largest component +1)
    and kinds.
    """
    if model is None:
        model = flags("steady_cut")["model"][0]
    if not isinstance(model, Model):
        model = load_model(_os.fspath(model))
    return _shearer.modal(model, stiffness, mesh_form, combinations)


def read_timeseries(path):
    """A run's time series as {column name: numpy float64 array}: timeseries.csv (the values
    as written, 9 significant digits) or timeseries.h5 (--format hdf5: the full doubles; h5py
    is imported only for it; a file a killed run left reads up to its last whole block).
    `path` is the file or a results folder (then the file its summary.json names)."""
    from . import _timeseries_io
    path = _os.fspath(path)
    if _os.path.isdir(path):
        path = _timeseries_io.timeseries_path(path)
    return _timeseries_io.read_timeseries(path)


def read_csv(path):
    """timeseries.csv as {header: numpy array} (the values as written, 9 digits)."""
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = _np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}
