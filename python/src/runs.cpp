// The runs of the executables from Python: the keyword arguments become the executable's
// flags and are parsed by the same CLI definition (defaults and range checks included), and
// the run goes through the same library glue (scenarios/scheme_common.h,
// scenarios/scenario_common.h). The GIL is released while the run goes; Ctrl-C (SIGINT)
// stops it as it stops an executable. A supervisory law may be a Python callable.
#include <pybind11/numpy.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "model/model_io.h"
#include "scheme_common.h"
#include "sim/columns.h"
#include "sim/output_folder.h"
#include "sim/simulation.h"

namespace py = pybind11;

namespace shearer::python {
namespace {

/// The first Python exception raised by a callback during a run, raised again once the run
/// has written its results.
struct PendingError {
  std::optional<py::error_already_set> error;
};

/// Python's SIGINT and SIGTERM handlers, put back when a run ends however it ends (the run
/// installs its own, which only ask the run to stop).
class SignalHandlersRestored {
 public:
  SignalHandlersRestored() {
    sigaction(SIGINT, nullptr, &int_);
    sigaction(SIGTERM, nullptr, &term_);
  }
  ~SignalHandlersRestored() {
    sigaction(SIGINT, &int_, nullptr);
    sigaction(SIGTERM, &term_, nullptr);
  }
  SignalHandlersRestored(const SignalHandlersRestored&) = delete;
  SignalHandlersRestored& operator=(const SignalHandlersRestored&) = delete;

 private:
  struct sigaction int_ {};
  struct sigaction term_ {};
};

/// The keyword arguments as command-line arguments of `app`: name -> --name (underscores to
/// dashes). A switch (a flag without a value) takes True (given) or False (left out); a flag
/// with a value takes a number, a string or a path (a float in its shortest exact form);
/// None leaves a flag out. Another type raises TypeError, "help" ValueError (it is no run
/// flag); a name that is no flag is left for the parser, which names the nearest.
std::vector<std::string> flagArgs(const CLI::App& app, const std::string& fn,
                                  const py::dict& flags) {
  std::vector<std::string> args;
  for (const auto& [key, item] : flags) {
    const py::object value = py::reinterpret_borrow<py::object>(item);
    const std::string keyword = py::str(key);
    std::string name = keyword;
    for (char& ch : name)
      if (ch == '_') ch = '-';
    if (name == "help")
      throw py::value_error(fn + "(): help is not a run flag; flags(\"" + fn +
                            "\") lists the flags, help(shearer." + fn + ") the function");
    if (value.is_none()) continue;
    const CLI::Option* opt = app.get_option_no_throw("--" + name);
    const std::string given = keyword + "=" + std::string(py::repr(value));
    const bool is_bool = py::isinstance<py::bool_>(value);
    if (opt && opt->get_expected_max() == 0) {
      if (!is_bool)
        throw py::type_error(fn + "(): " + given + ": --" + name +
                             " is a switch; give True or False");
      if (value.cast<bool>()) args.push_back("--" + name);
      continue;
    }
    if (is_bool)
      throw py::type_error(fn + "(): " + given + ": --" + name +
                           " takes a value (a number or a string), not True or False");
    std::string text;
    if (py::isinstance<py::str>(value)) {
      text = value.cast<std::string>();
    } else if (py::hasattr(value, "__fspath__")) {
      text = py::str(py::module_::import("os").attr("fspath")(value));
    } else if (PyIndex_Check(value.ptr())) {
      text = py::str(py::int_(value));
    } else if (PyNumber_Check(value.ptr()) && PyObject_HasAttrString(value.ptr(), "__float__")) {
      text = py::repr(py::float_(value));
    } else {
      throw py::type_error(fn + "(): " + given + ": --" + name +
                           " takes a number or a string, not " +
                           std::string(py::str(value.get_type().attr("__name__"))));
    }
    args.push_back("--" + name);
    args.push_back(text);
  }
  return args;
}

/// Parses `args` with `app`; a bad or unknown flag raises ValueError naming the function.
void parseFlags(CLI::App& app, const std::string& fn, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 pops from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ExtrasError&) {
    throw py::value_error(fn + "(): " + unknownFlagMessage(app, app.remaining()) +
                          " (keyword arguments are the flags with underscores)");
  } catch (const CLI::ParseError& e) {
    throw py::value_error(fn + "(): " + std::string(e.what()));
  }
}

/// Raises ValueError before a run when a name in `signals` is neither a CSV column nor an
/// optional signal of the train that `o` builds (its model, drive and mesh form), listing the
/// names there are.
void checkSignals(const std::string& fn, const CommonOptions& o,
                  const std::vector<std::string>& signals) {
  if (signals.empty()) return;
  const Model model = loadModel(o.model_path);  // its warnings: printed by the run
  BuildOptions b;
  b.use_model_drive = o.drive == "model";
  b.mesh_form = o.mesh_form == "spatial" ? MeshForceForm::Spatial : MeshForceForm::Generalized;
  const DriveTrain train(model, b);
  std::vector<std::string> names;
  for (const Column& c : standardColumns(train)) names.push_back(c.name);
  for (const Column& c : optionalColumns(train)) names.push_back(c.name);
  for (const std::string& n : signals) {
    if (std::find(names.begin(), names.end(), n) != names.end()) continue;
    std::string list;
    for (const std::string& k : names) list += (list.empty() ? "" : ", ") + k;
    throw py::value_error(fn + "(): signals: no signal '" + n + "'; this model has " + list);
  }
}

/// What a run gives back to Python.
struct RunOutput {
  std::vector<std::string> names;  ///< the CSV columns
  std::vector<double> rows;        ///< row-major, names.size() values per row
  std::string summary;             ///< summary.json as written
};

/// The signals on_output asks for: CSV columns by index, optional columns evaluated.
struct OutputSignals {
  std::vector<std::string> requested;
  bool resolved = false;
  std::vector<int> csv;                  ///< index in the row, -1: optional
  std::vector<Column> optional;          ///< the optional columns of the train
  std::vector<const Column*> evaluated;  ///< per requested name, when csv < 0
};

/// Runs `body` with the flags of executable `name` (its own registered by `add_flags`),
/// collecting every row (keep_columns) and calling on_output(t, {signal: value}) at every
/// output row when given.
RunOutput runExecutable(const std::string& name, double default_duration, const py::dict& flags,
                        const std::function<void(CLI::App&)>& add_flags,
                        const std::function<nlohmann::json(const CommonOptions&)>& body,
                        bool keep_columns, const py::object& on_output,
                        const std::vector<std::string>& signals,
                        const std::shared_ptr<PendingError>& pending) {
  CLI::App app{name};
  CommonOptions o;
  addCommonFlags(app, o, name, default_duration);
  add_flags(app);
  parseFlags(app, name, flagArgs(app, name, flags));
  checkSignals(name, o, signals);
  RunOutput out;
  auto sig = std::make_shared<OutputSignals>();
  sig->requested = signals;
  const bool call_back = !on_output.is_none();
  o.on_row = [&out, keep_columns, call_back, &on_output, sig, pending](
                 const ScenarioRun& run, const SimTK::State& s,
                 const std::vector<std::string>& names, const std::vector<double>& row) {
    if (out.names.empty()) out.names = names;
    if (keep_columns) out.rows.insert(out.rows.end(), row.begin(), row.end());
    if (!call_back) return;
    if (!sig->resolved) {
      sig->optional = optionalColumns(*run.train);
      if (sig->requested.empty()) sig->requested = names;
      for (const std::string& n : sig->requested) {
        int at = -1;
        for (std::size_t i = 0; i < names.size(); ++i)
          if (names[i] == n) at = static_cast<int>(i);
        const Column* opt = nullptr;
        for (const Column& c : sig->optional)
          if (at < 0 && c.name == n) opt = &c;
        if (at < 0 && !opt) throw std::invalid_argument("on_output: no signal '" + n + "'");
        sig->csv.push_back(at);
        sig->evaluated.push_back(opt);
      }
      sig->resolved = true;
    }
    std::vector<double> values(sig->requested.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k] = sig->csv[k] >= 0 ? row[sig->csv[k]] : sig->evaluated[k]->get(s);
    py::gil_scoped_acquire gil;
    try {
      py::dict d;
      for (std::size_t k = 0; k < values.size(); ++k) d[py::str(sig->requested[k])] = values[k];
      on_output(s.getTime(), d);
    } catch (py::error_already_set& e) {
      if (!pending->error) pending->error = std::move(e);
      throw std::runtime_error("on_output raised a Python exception");
    }
  };
  // The output folder is this run's alone until it returns (src/sim/output_folder.h): a
  // second run into it, from another thread too, raises ValueError naming the holder.
  const OutputFolder folder(o.out, outputSetOf(name));
  nlohmann::json summary;
  {
    SignalHandlersRestored restore;
    clearStopRequest();
    installStopSignalHandlers();
    py::gil_scoped_release release;
    summary = body(o);
  }
  if (pending->error) throw *pending->error;
  out.summary = summary.dump(2);
  return out;
}

/// The run's result for the Python side: names, a rows x columns array, summary.json text.
py::dict toPython(RunOutput&& r) {
  py::dict d;
  const std::size_t nc = r.names.size();
  const std::size_t nr = nc > 0 ? r.rows.size() / nc : 0;
  auto* rows = new std::vector<double>(std::move(r.rows));
  py::capsule owner(rows, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  d["names"] = r.names;
  d["data"] = py::array_t<double>({nr, nc}, rows->data(), owner);
  d["summary"] = r.summary;
  return d;
}

/// A Python supervisory law: fn(params, state, inputs) -> None or a dict with any of
/// speed_reference (rad/s), speed_ramp and haul_ramp ((t0 s, t1 s, target)).
SupervisorLawFunction pythonLaw(py::object fn, const std::shared_ptr<PendingError>& pending) {
  // Copies of the law live in the scenario and the train, which the run destroys with the
  // GIL released: the last one takes the GIL to drop the Python object.
  std::shared_ptr<py::object> holder(new py::object(std::move(fn)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [holder, pending](const SupervisorLawParams& p, SupervisorState& st,
                           const SupervisorInputs& in) -> SupervisorCommands {
    py::gil_scoped_acquire gil;
    SupervisorCommands c;
    try {
      py::object r = (*holder)(py::cast(&p, py::return_value_policy::reference),
                               py::cast(&st, py::return_value_policy::reference),
                               py::cast(&in, py::return_value_policy::reference));
      if (r.is_none()) return c;
      const py::dict d = r.cast<py::dict>();
      auto ramp = [](const py::handle& h) {
        const auto v = h.cast<std::tuple<double, double, double>>();
        return RampCommand{std::get<0>(v), std::get<1>(v), std::get<2>(v)};
      };
      for (const auto& [key, value] : d) {
        const std::string k = py::str(key);
        if (k == "speed_reference")
          c.speed_reference = value.cast<double>();
        else if (k == "speed_ramp")
          c.speed_ramp = ramp(value);
        else if (k == "haul_ramp")
          c.haul_ramp = ramp(value);
        else
          throw py::key_error("supervisor command '" + k +
                              "': expected speed_reference, speed_ramp or haul_ramp");
      }
    } catch (py::error_already_set& e) {
      if (!pending->error) pending->error = std::move(e);
      throw std::runtime_error("the supervisor raised a Python exception");
    } catch (const py::builtin_exception& e) {
      if (!pending->error) {
        e.set_error();
        pending->error = py::error_already_set();
      }
      throw std::runtime_error("the supervisor raised a Python exception");
    }
    return c;
  };
}

/// The flags (with underscores), their defaults and help of executable `name`.
py::dict flagTable(const std::string& name) {
  if (name != "steady_cut" && name != "scheme1" && name != "scheme2" && name != "closed_loop" &&
      name != "coordinated")
    throw py::value_error("flags(): no run '" + name +
                          "'; expected steady_cut, scheme1, scheme2, closed_loop or coordinated");
  CLI::App app{name};
  CommonOptions o;
  SchemeFlags f;
  SteadyCutFlags sf;
  ClosedLoopFlags cf;
  CoordinatedFlags co;
  double duration = 6.0;
  if (name == "steady_cut") duration = 1.0;
  addCommonFlags(app, o, name, duration);
  if (name == "steady_cut") {
    addSteadyCutFlags(app, sf);
  } else {
    addSchemeFlags(app, f);
    if (name == "closed_loop") addClosedLoopFlags(app, cf);
    if (name == "coordinated") addCoordinatedFlags(app, co);
    // Scheme 1 and the coordinated scheme keep the haul speed: no reduced haul speed.
    if (name == "scheme1" || name == "coordinated") removeFlags(app, {"--haul-low"});
  }
  py::dict d;
  for (const CLI::Option* opt : app.get_options()) {
    std::string flag = opt->get_name(false, true);
    if (flag.rfind("--", 0) != 0) continue;
    flag = flag.substr(2);
    if (flag == "help") continue;
    for (char& ch : flag)
      if (ch == '-') ch = '_';
    d[py::str(flag)] = py::make_tuple(opt->get_default_str(), opt->get_description());
  }
  return d;
}

const char* kRunDoc =
    "Runs the executable of the same name. Keyword arguments are its flags with underscores "
    "(flags(name) lists them with their defaults); a flag without a value takes True. "
    "keep_columns: keep every row in memory; on_output(t, values): called at every output row "
    "with {signal: value} of `signals` (default every CSV column), holding the GIL (slow: "
    "about a Python call per row). Returns {'names', 'data', 'summary'}.";

}  // namespace

void bindRuns(py::module_& m) {
  py::class_<SupervisorParams>(m, "SupervisorParams", "Settings of a supervisor (SI units)")
      .def_readonly("t_arm", &SupervisorParams::t_arm, "controller active from, s")
      .def_readonly("I_allow", &SupervisorParams::I_allow, "allowable filtered RMS current, A")
      .def_readonly("w_max", &SupervisorParams::w_max, "motor speed limit, rad/s")
      .def_readonly("raise_rate", &SupervisorParams::raise_rate, "rad/s^2")
      .def_readonly("period", &SupervisorParams::period, "controller period, s")
      .def_readonly("step_rel", &SupervisorParams::step_rel, "scheme 2 speed raise, relative")
      .def_readonly("phase_s", &SupervisorParams::phase_s, "duration of each ramp, s")
      .def_readonly("v_low", &SupervisorParams::v_low, "scheme 2 reduced haul speed, m/s")
      .def_readonly("J_total", &SupervisorParams::J_total, "inertia on the motor axis, kg m^2")
      .def_readonly("margin", &SupervisorParams::margin, "fraction of the allowable torque");
  py::class_<SupervisorLawParams>(m, "SupervisorLawParams", "What a law needs of the drive")
      .def_readonly("settings", &SupervisorLawParams::settings, "SupervisorParams")
      .def_readonly("m_l", &SupervisorLawParams::m_l, "picks in one transversal line")
      .def_readonly("total_ratio", &SupervisorLawParams::total_ratio, "motor/drum speed, -")
      .def_readonly("T_allow", &SupervisorLawParams::T_allow, "torque at I_allow, N m");
  py::class_<SupervisorInputs>(m, "SupervisorInputs", "The readings of one period")
      .def_readonly("t", &SupervisorInputs::t, "time, s")
      .def_readonly("i_rms", &SupervisorInputs::i_rms, "filtered RMS current, A")
      .def_readonly("w_ref", &SupervisorInputs::w_ref, "speed reference, rad/s")
      .def_readonly("v_haul", &SupervisorInputs::v_haul, "haul speed, m/s")
      .def_readonly("w_m", &SupervisorInputs::w_m, "motor speed, rad/s")
      .def_readonly("T_e", &SupervisorInputs::T_e, "motor torque, N m")
      .def_readonly("theta_d", &SupervisorInputs::theta_d, "drum angle, rad")
      .def_readonly("w_d", &SupervisorInputs::w_d, "drum speed, rad/s");
  py::class_<SupervisorState>(m, "SupervisorState",
                              "The controller's memory kept in the Simbody State (valid "
                              "during the call only)")
      .def_readwrite("triggered", &SupervisorState::triggered,
                     "i_rms was seen above I_allow (set by the triggered event)")
      .def_readwrite("w_cmd", &SupervisorState::w_cmd,
                     "speed reference last commanded, rad/s (the reference at arming)")
      .def_property(
          "cycles", [](const SupervisorState& s) { return s.log.cycles; },
          [](SupervisorState& s, int n) { s.log.cycles = n; }, "scheme 2 cycles started (log)")
      .def_property_readonly(
          "t_trigger", [](const SupervisorState& s) { return s.log.t_trigger; },
          "first trigger time, s (-1: never)");

  m.def("flags", &flagTable, py::arg("name"),
        "The keyword arguments of run `name`: {flag: (default, help)}");

  m.def(
      "_steady_cut",
      [](const py::dict& flags, bool keep, const py::object& on_output,
         const std::vector<std::string>& signals) {
        auto pending = std::make_shared<PendingError>();
        SteadyCutFlags f;
        return toPython(runExecutable(
            "steady_cut", 1.0, flags, [&](CLI::App& app) { addSteadyCutFlags(app, f); },
            [&](const CommonOptions& o) { return runSteadyCut(o, f); }, keep, on_output, signals,
            pending));
      },
      py::arg("flags"), py::arg("keep_columns"), py::arg("on_output"), py::arg("signals"), kRunDoc);

  auto scheme = [&m](const char* name, auto run) {
    m.def((std::string("_") + name).c_str(),
          [name, run](const py::dict& flags, bool keep, const py::object& on_output,
                      const std::vector<std::string>& signals) {
            auto pending = std::make_shared<PendingError>();
            SchemeFlags f;
            return toPython(runExecutable(
                name, 6.0, flags,
                [&](CLI::App& app) {
                  addSchemeFlags(app, f);
                  if (std::string(name) == "scheme1") removeFlags(app, {"--haul-low"});
                },
                [&](const CommonOptions& o) { return run(o, f); }, keep, on_output, signals,
                pending));
          },
          py::arg("flags"), py::arg("keep_columns"), py::arg("on_output"), py::arg("signals"),
          kRunDoc);
  };
  scheme("scheme1", [](const CommonOptions& o, const SchemeFlags& f) { return runScheme1(o, f); });
  scheme("scheme2", [](const CommonOptions& o, const SchemeFlags& f) { return runScheme2(o, f); });

  m.def(
      "_coordinated",
      [](const py::dict& flags, bool keep, const py::object& on_output,
         const std::vector<std::string>& signals) {
        auto pending = std::make_shared<PendingError>();
        SchemeFlags f;
        CoordinatedFlags c;
        return toPython(runExecutable(
            "coordinated", 6.0, flags,
            [&](CLI::App& app) {
              addSchemeFlags(app, f);
              removeFlags(app, {"--haul-low"});
              addCoordinatedFlags(app, c);
            },
            [&](const CommonOptions& o) { return runCoordinated(o, f, c); }, keep, on_output,
            signals, pending));
      },
      py::arg("flags"), py::arg("keep_columns"), py::arg("on_output"), py::arg("signals"), kRunDoc);

  m.def(
      "_closed_loop",
      [](const py::dict& flags, bool keep, const py::object& on_output,
         const std::vector<std::string>& signals, const py::object& supervisor,
         double supervisor_period) {
        auto pending = std::make_shared<PendingError>();
        SchemeFlags f;
        ClosedLoopFlags c;
        if (!supervisor.is_none()) {
          if (!(supervisor_period > 0) || !std::isfinite(supervisor_period))
            throw py::value_error("closed_loop(): supervisor_period must be > 0 s, got " +
                                  std::string(py::str(py::float_(supervisor_period))));
          c.custom_law = pythonLaw(supervisor, pending);
          c.custom_period = supervisor_period;
        }
        RunOutput r = runExecutable(
            "closed_loop", 6.0, flags,
            [&](CLI::App& app) {
              addSchemeFlags(app, f);
              addClosedLoopFlags(app, c);
            },
            [&](const CommonOptions& o) { return runClosedLoop(o, f, c); }, keep, on_output,
            signals, pending);
        // The law holds a Python object: drop it while the GIL is held.
        c.custom_law = nullptr;
        return toPython(std::move(r));
      },
      py::arg("flags"), py::arg("keep_columns"), py::arg("on_output"), py::arg("signals"),
      py::arg("supervisor"), py::arg("supervisor_period"),
      (std::string(kRunDoc) +
       " supervisor(params, state, inputs): a supervisory law called every supervisor_period "
       "(s) from t_harden on, in place of --scheme.")
          .c_str());

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const CLI::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace shearer::python
