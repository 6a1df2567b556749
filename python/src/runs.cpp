// The runs of the executables from Python: the keyword arguments are the options the
// scenario declares (src/app/run_options.h), converted to their declared types (TypeError
// otherwise) and checked as the executable checks its flags, and the run goes through the
// same library code (src/app/scheme_run.h). The GIL is released while the run goes; Ctrl-C
// (SIGINT) stops it as it stops an executable. A supervisory law may be a Python callable.
#include <pybind11/numpy.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/scheme_run.h"
#include "bindings.h"
#include "model/model_io.h"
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

/// `value` of keyword `info.keyword` as the option's declared type; TypeError, naming the
/// function, the keyword and the type expected, when it is not one (a bool is no number).
OptionValue optionValue(const std::string& fn, const OptionInfo& info, const py::handle& value) {
  const bool is_bool = py::isinstance<py::bool_>(value);
  const bool is_int = !is_bool && PyIndex_Check(value.ptr());
  const bool is_number = is_int || (!is_bool && PyFloat_Check(value.ptr()));
  const bool is_text = py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__");
  auto text = [&](const py::handle& h) {
    return py::isinstance<py::str>(h)
               ? h.cast<std::string>()
               : std::string(py::str(py::module_::import("os").attr("fspath")(h)));
  };
  auto wrong = [&](const char* expected) {
    return py::type_error(fn + "(): " + info.keyword + "=" + std::string(py::repr(value)) +
                          ": expected " + expected + ", not " +
                          std::string(py::str(value.get_type().attr("__name__"))));
  };
  const std::string& t = info.type;
  if (t == "bool") {
    if (!is_bool) throw wrong("True or False (a switch)");
    return value.cast<bool>();
  }
  if (t == "float") {
    if (!is_number) throw wrong("a number");
    return value.cast<double>();
  }
  if (t == "int" || t == "uint") {
    if (!is_int) throw wrong("a whole number");
    const py::int_ n = py::reinterpret_borrow<py::int_>(value);
    if (t == "int") return n.cast<int>();
    if (n < py::int_(0))
      throw py::value_error(fn + "(): " + info.keyword + "=" + std::string(py::repr(value)) +
                            ": expected a whole number >= 0");
    return n.cast<unsigned long long>();
  }
  if (t == "str") {
    if (!is_text) throw wrong("a string or a path");
    return text(value);
  }
  if (is_text || !py::isinstance<py::sequence>(value)) throw wrong("a list");
  if (t == "list[float]") {
    std::vector<double> v;
    for (const py::handle& e : value) {
      if (py::isinstance<py::bool_>(e) || !(PyIndex_Check(e.ptr()) || PyFloat_Check(e.ptr())))
        throw wrong("a list of numbers");
      v.push_back(e.cast<double>());
    }
    return v;
  }
  std::vector<std::string> v;
  for (const py::handle& e : value) {
    if (!py::isinstance<py::str>(e)) throw wrong("a list of strings");
    v.push_back(e.cast<std::string>());
  }
  return v;
}

/// The keyword arguments `kwargs` of run function `fn` as option values by keyword (None:
/// the default). TypeError for a keyword that names no option of `table` or a value of
/// another type.
std::map<std::string, OptionValue> optionValues(const std::string& fn,
                                                const std::vector<OptionInfo>& table,
                                                const py::dict& kwargs) {
  std::map<std::string, OptionValue> values;
  for (const auto& [key, item] : kwargs) {
    const std::string k = py::str(key);
    const auto at = std::find_if(table.begin(), table.end(),
                                 [&k](const OptionInfo& i) { return i.keyword == k; });
    if (at == table.end())
      throw py::type_error(fn + "() got an unexpected keyword argument '" + k + "'");
    if (!item.is_none()) values[k] = optionValue(fn, *at, item);
  }
  return values;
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

/// Runs `body` on the options of Options set from `kwargs` (optionValues(); a value the
/// executable would refuse raises ValueError naming the keyword), collecting every row
/// (keep_columns) and calling on_output(t, {signal: value}) at every output row when given.
template <class Options>
RunOutput runOptions(const py::dict& kwargs, Options& o,
                     const std::function<nlohmann::json(const Options&)>& body, bool keep_columns,
                     const py::object& on_output, const std::vector<std::string>& signals,
                     const std::shared_ptr<PendingError>& pending) {
  const std::string name = Options::kName;
  const std::map<std::string, OptionValue> values =
      optionValues(name, optionTable<Options>(), kwargs);
  try {
    assignOptions(o, values);
  } catch (const InputError& e) {
    throw py::value_error(name + "(): " + e.what());
  } catch (const CLI::Error& e) {
    throw py::value_error(name + "(): " + std::string(e.what()));
  }
  CommonOptions& run = o.run;
  checkSignals(name, run, signals);
  RunOutput out;
  auto sig = std::make_shared<OutputSignals>();
  sig->requested = signals;
  const bool call_back = !on_output.is_none();
  run.on_row = [&out, keep_columns, call_back, &on_output, sig, pending](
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
  const OutputFolder folder(run.out, outputSetOf(name));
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

/// The options of run `name` as a list of dicts: keyword, flag, type, default, unit, help,
/// range (None or (low, high)), choices, changes_results.
template <class Options>
py::list optionList() {
  py::list l;
  for (const OptionInfo& i : optionTable<Options>()) {
    py::dict d;
    d["keyword"] = i.keyword;
    d["flag"] = i.spec.flag;
    d["type"] = i.type;
    d["default"] = std::visit([](const auto& v) { return py::cast(v); }, i.default_value);
    d["default_text"] = i.default_text;
    d["unit"] = i.spec.unit;
    d["help"] = i.spec.help;
    d["range"] = i.spec.has_range ? py::object(py::make_tuple(i.spec.lo, i.spec.hi)) : py::none();
    d["choices"] = i.spec.choices;
    d["changes_results"] = i.spec.changes_results;
    l.append(d);
  }
  return l;
}

/// Calls `f` with a default Options of run `name` (steady_cut, scheme1, scheme2, coordinated,
/// closed_loop); ValueError for another name.
template <class F>
auto withRun(const std::string& name, F&& f) {
  if (name == SteadyCutOptions::kName) return f(SteadyCutOptions{});
  if (name == Scheme1Options::kName) return f(Scheme1Options{});
  if (name == Scheme2Options::kName) return f(Scheme2Options{});
  if (name == CoordinatedOptions::kName) return f(CoordinatedOptions{});
  if (name == ClosedLoopOptions::kName) return f(ClosedLoopOptions{});
  throw py::value_error("no run '" + name +
                        "'; expected steady_cut, scheme1, scheme2, closed_loop or coordinated");
}

/// The options of run `name`: {keyword: (default as --help shows it, help)}.
py::dict flagTable(const std::string& name) {
  return withRun(name, [](auto o) {
    py::dict d;
    for (const OptionInfo& i : optionTable<decltype(o)>())
      d[py::str(i.keyword)] = py::make_tuple(i.default_text, i.spec.help);
    return d;
  });
}

const char* kRunDoc =
    "Runs the scenario `name` with the options `options` ({keyword: value}, the keywords of "
    "options(name)). keep_columns: keep every row in memory; on_output(t, values): called at "
    "every output row with {signal: value} of `signals` (default every CSV column), holding "
    "the GIL (slow: about a Python call per row). Returns {'names', 'data', 'summary'}.";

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
        "The keyword arguments of run `name`: {keyword: (default, help)}");
  m.def(
      "_options",
      [](const std::string& name) {
        return withRun(name, [](auto o) { return optionList<decltype(o)>(); });
      },
      py::arg("name"), "The options of run `name`, as declared (src/app/run_options.h)");

  m.def(
      "_run",
      [](const std::string& name, const py::dict& options, bool keep, const py::object& on_output,
         const std::vector<std::string>& signals) {
        auto pending = std::make_shared<PendingError>();
        auto run = [&](auto o, auto body) {
          using O = decltype(o);
          return toPython(runOptions<O>(options, o, body, keep, on_output, signals, pending));
        };
        if (name == SteadyCutOptions::kName)
          return run(SteadyCutOptions{},
                     [](const SteadyCutOptions& o) { return runSteadyCut(o.run, o.steady); });
        if (name == Scheme1Options::kName)
          return run(Scheme1Options{},
                     [](const Scheme1Options& o) { return runScheme1(o.run, o.scheme); });
        if (name == Scheme2Options::kName)
          return run(Scheme2Options{},
                     [](const Scheme2Options& o) { return runScheme2(o.run, o.scheme); });
        if (name == CoordinatedOptions::kName)
          return run(CoordinatedOptions{}, [](const CoordinatedOptions& o) {
            return runCoordinated(o.run, o.scheme, o.coordinated);
          });
        throw py::value_error("_run(): no run '" + name +
                              "'; expected steady_cut, scheme1, scheme2 or coordinated");
      },
      py::arg("name"), py::arg("options"), py::arg("keep_columns"), py::arg("on_output"),
      py::arg("signals"), kRunDoc);

  m.def(
      "_closed_loop",
      [](const py::dict& options, bool keep, const py::object& on_output,
         const std::vector<std::string>& signals, const py::object& supervisor,
         double supervisor_period) {
        auto pending = std::make_shared<PendingError>();
        ClosedLoopOptions o;
        if (!supervisor.is_none()) {
          if (!(supervisor_period > 0) || !std::isfinite(supervisor_period))
            throw py::value_error("closed_loop(): supervisor_period must be > 0 s, got " +
                                  std::string(py::str(py::float_(supervisor_period))));
          o.closed_loop.custom_law = pythonLaw(supervisor, pending);
          o.closed_loop.custom_period = supervisor_period;
        }
        RunOutput r = runOptions<ClosedLoopOptions>(
            options, o,
            [](const ClosedLoopOptions& c) {
              return runClosedLoop(c.run, c.scheme, c.closed_loop);
            },
            keep, on_output, signals, pending);
        // The law holds a Python object: drop it while the GIL is held.
        o.closed_loop.custom_law = nullptr;
        return toPython(std::move(r));
      },
      py::arg("options"), py::arg("keep_columns"), py::arg("on_output"), py::arg("signals"),
      py::arg("supervisor"), py::arg("supervisor_period"),
      "Runs closed_loop as _run does; supervisor(params, state, inputs): a supervisory law "
      "called every supervisor_period (s) from t_harden on, in place of the option scheme.");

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
