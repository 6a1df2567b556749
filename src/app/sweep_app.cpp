#include "app/sweep_app.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "sim/child_process.h"
#include "sim/output_folder.h"

extern char** environ;

namespace shearer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Exit code of a sweep in which some run did not complete, or of a merge with runs missing:
/// the result is incomplete (the contract's "stopped early").
constexpr int kSomeRunFailed = kExitStopped;
/// Exit code of a sweep stopped by SIGINT/SIGTERM (its finished runs are recorded).
constexpr int kInterrupted = kExitStopped;

std::atomic<bool> g_stop{false};
void onSignal(int) {
  g_stop = true;
}

/// One axis of the grid: a flag of the scenario and its values, as given.
struct Axis {
  std::string name;                 ///< flag without its dashes, e.g. "haul-speed"
  std::vector<std::string> values;  ///< in the order given
};

/// What a sweep is: the folder's sweep.json, compared on resume and on merge.
struct Definition {
  std::string scenario;
  std::vector<Axis> axes;
  std::vector<std::string> args;  ///< passed to every run
  int shard = 1, shards = 1;      ///< this folder holds runs with index % shards == shard - 1

  json toJson() const {
    json a = json::array();
    for (const Axis& x : axes) a.push_back({{"name", x.name}, {"values", x.values}});
    return {
        {"scenario", scenario}, {"grid", a}, {"args", args}, {"shard", shard}, {"shards", shards}};
  }
  static Definition fromJson(const json& j) {
    Definition d;
    d.scenario = j.at("scenario").get<std::string>();
    for (const json& a : j.at("grid"))
      d.axes.push_back(
          {a.at("name").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
    d.args = j.at("args").get<std::vector<std::string>>();
    d.shard = j.at("shard").get<int>();
    d.shards = j.at("shards").get<int>();
    return d;
  }
  /// Same scenario, grid and arguments (the shard may differ).
  bool sameGrid(const Definition& o) const {
    json a = toJson(), b = o.toJson();
    for (json* j : {&a, &b}) {
      j->erase("shard");
      j->erase("shards");
    }
    return a == b;
  }
  std::size_t runCount() const {
    std::size_t n = 1;
    for (const Axis& a : axes) n *= a.values.size();
    return n;
  }
  /// The grid values of run `index`: the last axis varies fastest.
  std::vector<std::string> valuesOf(std::size_t index) const {
    std::vector<std::string> v(axes.size());
    for (std::size_t k = axes.size(); k-- > 0;) {
      v[k] = axes[k].values[index % axes[k].values.size()];
      index /= axes[k].values.size();
    }
    return v;
  }
};

Axis parseAxis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("--grid '" + text +
                                "': expected NAME=V1,V2,... (a flag of the "
                                "scenario without its dashes, and its values)");
  Axis a;
  a.name = text.substr(0, eq);
  while (!a.name.empty() && a.name.front() == '-') a.name.erase(0, 1);
  std::stringstream in(text.substr(eq + 1));
  std::string v;
  while (std::getline(in, v, ','))
    if (!v.empty()) a.values.push_back(v);
  if (a.values.empty()) throw std::invalid_argument("--grid '" + text + "': no values");
  if (std::set<std::string>(a.values.begin(), a.values.end()).size() != a.values.size())
    throw std::invalid_argument("--grid '" + text + "': a value is repeated");
  for (const char* own : {"out", "no-progress", "no-figures", "check-flags"})
    if (a.name == own)
      throw std::invalid_argument("--grid: the sweep sets --" + a.name + " itself");
  return a;
}

std::string runName(std::size_t index) {
  char b[32];
  std::snprintf(b, sizeof b, "run_%04zu", index);
  return b;
}

json readJsonFile(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return json::parse(in);
}

/// Writes `text` to `path` through a temporary file and a rename, so a reader (or a crash)
/// never sees half a file.
void writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

/// The numbers a run contributes to its row: summary["metrics"]'s numbers and booleans
/// (booleans as 0/1), or, for a scenario without metrics, the mean and RMS fluctuation of
/// every recorded column ("M_d_Nm.mean").
json metricsOf(const json& summary) {
  json m = json::object();
  if (summary.contains("metrics") && summary["metrics"].is_object()) {
    for (const auto& [k, v] : summary["metrics"].items()) {
      if (v.is_number())
        m[k] = v;
      else if (v.is_boolean())
        m[k] = v.get<bool>() ? 1 : 0;
    }
  } else if (summary.contains("statistics")) {
    for (const auto& [k, v] : summary["statistics"].items())
      for (const char* f : {"mean", "rms_fluct"})
        if (v.contains(f) && v[f].is_number()) m[k + "." + f] = v[f];
  }
  return m;
}

/// The last non-empty line of a log file, "" when there is none.
std::string lastLine(const fs::path& p) {
  std::ifstream in(p);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

/// Reads the records of a folder's runs.jsonl, by run index. A line that is not a record (cut
/// short by a crash of the sweep, or edited by hand) is reported on stderr with its file and
/// line, and that run runs again; nothing is dropped without a word.
std::map<std::size_t, json> readRecords(const fs::path& file) {
  std::map<std::size_t, json> r;
  std::ifstream in(file);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    try {
      json j = json::parse(line);
      r[j.at("run").get<std::size_t>()] = j;
    } catch (const json::exception& e) {
      std::cerr << "sweep: " << file.string() << ":" << number
                << ": unreadable record, its run will run again (" << e.what() << ")\n";
    }
  }
  return r;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

/// results.csv: run, the grid values, the run's status, then the union of all metric names
/// (sorted; empty where a run lacks one). Rows in run order. Wall-clock times stay in
/// runs.jsonl, so the table is the same however the runs were spread over cores and shards.
std::string resultsTable(const Definition& d, const std::map<std::size_t, json>& records) {
  std::set<std::string> names;
  for (const auto& [i, r] : records)
    for (const auto& [k, v] : r["metrics"].items()) names.insert(k);
  std::ostringstream o;
  o << "run";
  for (const Axis& a : d.axes) o << "," << csvField(a.name);
  o << ",exit_code,ended_by,t_end_s";
  for (const std::string& n : names) o << "," << csvField(n);
  o << "\n";
  for (const auto& [i, r] : records) {
    o << i;
    for (const auto& v : r["values"]) o << "," << csvField(v.get<std::string>());
    o << "," << r["exit_code"].get<int>() << "," << csvField(r["ended_by"].get<std::string>());
    o << "," << (r["t_end_s"].is_number() ? number(r["t_end_s"].get<double>()) : "");
    for (const std::string& n : names)
      o << "," << (r["metrics"].contains(n) ? number(r["metrics"][n].get<double>()) : "");
    o << "\n";
  }
  return o.str();
}

/// The scenario executable: beside this one.
fs::path scenarioExecutable(const std::string& name) {
  if (name.find('/') != std::string::npos)
    throw std::invalid_argument("--scenario '" + name + "': a scenario name, not a path");
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const fs::path exe = self.parent_path() / name;
  if (name == "sweep" || !fs::exists(exe))
    throw std::invalid_argument(
        "--scenario '" + name +
        "': no such scenario executable next to "
        "sweep (steady_cut, scheme1, scheme2, coordinated, closed_loop, ...)");
  return exe;
}

/// The flags an executable's --help lists ("--no-figures", ...): the first word of each
/// line that starts with a dash, split at commas, without a default ("{false}", "=...").
std::set<std::string> offeredFlags(const fs::path& exe) {
  const ChildResult r =
      runChild({exe.string(), "--help"}, {ChildStream::capture(), ChildStream::capture()});
  if (!r.succeeded())
    throw std::runtime_error("cannot read the flags of " + exe.string() +
                             " (--help: " + r.describe() + ")");
  std::set<std::string> flags;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string first;
    if (!(words >> first) || first[0] != '-') continue;
    std::istringstream names(first);
    for (std::string n; std::getline(names, n, ',');)
      if (n.rfind("--", 0) == 0) flags.insert(n.substr(0, n.find_first_of("{=")));
  }
  return flags;
}

/// The arguments of run `index` without the executable: --out, the sweep's own quiet flags
/// where the scenario offers them, the arguments after "--", one --NAME VALUE per axis.
std::vector<std::string> runArguments(const Definition& d, std::size_t index, const fs::path& dir,
                                      const std::set<std::string>& offered) {
  std::vector<std::string> args = {"--out", dir.string()};
  for (const char* quiet : {"--no-progress", "--no-figures"})
    if (offered.count(quiet)) args.push_back(quiet);
  args.insert(args.end(), d.args.begin(), d.args.end());
  const std::vector<std::string> values = d.valuesOf(index);
  for (std::size_t k = 0; k < d.axes.size(); ++k) {
    args.push_back("--" + d.axes[k].name);
    args.push_back(values[k]);
  }
  return args;
}

/// The first line of a refusal on stderr that says why (CLI11 adds "Run with --help ...").
std::string refusalLine(const std::string& err) {
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos &&
        line.rfind("Run with --help", 0) != 0)
      return line;
  return err;
}

/// Checks the command line of every run of the grid with the scenario's own parser
/// (kCheckFlagsFlag: nothing runs) before any run starts; throws std::invalid_argument
/// naming the grid values and the scenario's message for the first refused runs.
void checkGrid(const fs::path& exe, const Definition& d, const fs::path& out,
               const std::set<std::string>& offered) {
  constexpr std::size_t kReported = 5;  // refusals named in the message; the rest counted
  std::string why;
  std::size_t refused = 0;
  for (std::size_t i = 0; i < d.runCount(); ++i) {
    std::vector<std::string> argv = {exe.string(), kCheckFlagsFlag};
    for (std::string& a : runArguments(d, i, out / "runs" / runName(i), offered))
      argv.push_back(std::move(a));
    const ChildResult r = runChild(argv, {ChildStream::capture(), ChildStream::capture()});
    if (r.succeeded()) continue;
    if (++refused > kReported) continue;
    std::string values;
    const std::vector<std::string> v = d.valuesOf(i);
    for (std::size_t k = 0; k < d.axes.size(); ++k)
      values += (k ? " " : "") + std::string("--") + d.axes[k].name + " " + v[k];
    why += "\n  " + runName(i) + " (" + (values.empty() ? "no grid values" : values) +
           "): " + (r.started && r.exit_code >= 0 ? refusalLine(r.err) : r.describe());
  }
  if (refused > 0)
    throw std::invalid_argument(
        std::to_string(refused) + " of the " + std::to_string(d.runCount()) + " runs of the grid " +
        (refused == 1 ? "is" : "are") + " refused by " + d.scenario + "; nothing was run:" + why +
        (refused > kReported ? "\n  and " + std::to_string(refused - kReported) + " more" : ""));
}

/// A run in progress.
struct Child {
  pid_t pid = 0;
  std::size_t index = 0;
  fs::path dir;
  std::chrono::steady_clock::time_point start;
};

Child spawnRun(const fs::path& exe, const Definition& d, std::size_t index, const fs::path& out,
               const std::set<std::string>& offered) {
  Child c;
  c.index = index;
  c.dir = out / "runs" / runName(index);
  fs::remove_all(c.dir);
  fs::create_directories(c.dir);
  std::vector<std::string> args = {exe.string()};
  for (std::string& a : runArguments(d, index, c.dir, offered)) args.push_back(std::move(a));
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = (c.dir / "log.txt").string();
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  const int rc = posix_spawn(&c.pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + exe.string());
  c.start = std::chrono::steady_clock::now();
  return c;
}

/// The record of a finished run, from its exit status and summary.json.
json recordOf(const Definition& d, const Child& c, int status) {
  json r;
  r["run"] = c.index;
  r["values"] = d.valuesOf(c.index);
  r["exit_code"] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
  r["t_end_s"] = nullptr;
  r["metrics"] = json::object();
  const fs::path summary = c.dir / "summary.json";
  if (fs::exists(summary)) {
    try {
      const json s = readJsonFile(summary);
      r["ended_by"] = s.at("run").at("ended_by");
      r["t_end_s"] = s.at("run").at("t_end_s");
      r["metrics"] = metricsOf(s);
      return r;
    } catch (const std::exception& e) {
      // The record says so, and so does the terminal: the run counts as not completed.
      std::cerr << "sweep: " << summary.string() << ": unreadable summary (" << e.what() << ")\n";
      r["ended_by"] = "unreadable summary: " + std::string(e.what());
      return r;
    }
  }
  // Without a summary: a scenario that writes none (modal) completed, or the run was refused
  // (exit 2: its message) or failed before it began (its last line).
  const int code = r["exit_code"].get<int>();
  if (code == 0) {
    r["ended_by"] = "completed";
  } else if (code == kExitBadInput) {
    std::ifstream log(c.dir / "log.txt");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    r["ended_by"] = "refused: " + refusalLine(text);
  } else {
    r["ended_by"] = "no summary: " + lastLine(c.dir / "log.txt");
  }
  return r;
}

int runSweep(const Definition& d, const fs::path& out, int jobs) {
  const fs::path exe = scenarioExecutable(d.scenario);
  const std::set<std::string> offered = offeredFlags(exe);
  checkGrid(exe, d, out, offered);
  fs::create_directories(out);
  const fs::path def_file = out / "sweep.json";
  if (fs::exists(def_file)) {
    const Definition old = Definition::fromJson(readJsonFile(def_file));
    if (!(old.sameGrid(d) && old.shard == d.shard && old.shards == d.shards))
      throw std::invalid_argument(out.string() + " holds another sweep (" + def_file.string() +
                                  "); use a new --out, or delete that folder to start over");
  } else {
    writeAtomically(def_file, d.toJson().dump(2) + "\n");
  }
  std::map<std::size_t, json> records = readRecords(out / "runs.jsonl");
  std::vector<std::size_t> pending;
  const std::size_t n = d.runCount();
  for (std::size_t i = 0; i < n; ++i)
    if (static_cast<int>(i % d.shards) == d.shard - 1 && !records.count(i)) pending.push_back(i);
  const std::size_t mine = (n + d.shards - d.shard) / d.shards;
  std::cout << "sweep: " << d.scenario << ", " << n << " runs in the grid, " << mine
            << " in this shard, " << (mine - pending.size()) << " already recorded, "
            << pending.size() << " to run on " << jobs << " job" << (jobs > 1 ? "s" : "") << "\n";

  // Without SA_RESTART, so that waitpid returns at once and the runs are told to stop.
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::ofstream log(out / "runs.jsonl", std::ios::app);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Child> running;
  std::size_t next = 0, done = 0, failed = 0;
  double simulated = 0;
  while ((next < pending.size() && !g_stop) || !running.empty()) {
    while (!g_stop && next < pending.size() && static_cast<int>(running.size()) < jobs)
      running.push_back(spawnRun(exe, d, pending[next++], out, offered));
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        for (const Child& c : running) ::kill(c.pid, SIGINT);
        continue;
      }
      break;
    }
    const auto it = std::find_if(running.begin(), running.end(),
                                 [pid](const Child& c) { return c.pid == pid; });
    if (it == running.end()) continue;
    const Child c = *it;
    running.erase(it);
    // A run the scenario refused (a combination its parser cannot see, checkGrid() passed
    // every flag) is recorded like any other, and the sweep goes on.
    json r = recordOf(d, c, status);
    // A run the sweep's own interruption stopped is not a result: it runs again on resume.
    if (g_stop && r["ended_by"] == "interrupted") continue;
    log << r.dump() << "\n" << std::flush;
    records[c.index] = r;
    ++done;
    if (r["exit_code"].get<int>() != 0) ++failed;
    if (r["t_end_s"].is_number()) simulated += r["t_end_s"].get<double>();
    writeAtomically(out / "results.csv", resultsTable(d, records));
    std::cout << "  " << runName(c.index) << " (" << done << "/" << pending.size()
              << "): " << r["ended_by"].get<std::string>() << ", "
              << number(r["wall_s"].get<double>()) << " s wall\n"
              << std::flush;
  }
  writeAtomically(out / "results.csv", resultsTable(d, records));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "sweep: " << done << " runs (" << failed << " not completed) in " << number(wall)
            << " s wall, " << number(simulated) << " s simulated, "
            << number(wall > 0 ? 3600.0 * done / wall : 0) << " runs/h on " << jobs << " job"
            << (jobs > 1 ? "s" : "") << "; table " << (out / "results.csv").string() << "\n";
  if (g_stop) {
    std::cerr << "sweep: interrupted; run it again with the same flags to resume\n";
    return kInterrupted;
  }
  return failed ? kSomeRunFailed : 0;
}

int merge(const fs::path& out, const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw std::invalid_argument("merge: name the shard folders to join");
  std::map<std::size_t, json> records;
  std::set<int> shards_seen;
  Definition first;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const fs::path in = inputs[k];
    const Definition d = Definition::fromJson(readJsonFile(in / "sweep.json"));
    if (k == 0)
      first = d;
    else if (!d.sameGrid(first) || d.shards != first.shards)
      throw std::invalid_argument("merge: " + in.string() + " is another sweep than " + inputs[0]);
    if (!shards_seen.insert(d.shard).second)
      throw std::invalid_argument("merge: shard " + std::to_string(d.shard) + " given twice");
    for (auto& [i, r] : readRecords(in / "runs.jsonl")) records[i] = r;
  }
  Definition merged = first;
  merged.shard = merged.shards = 1;
  fs::create_directories(out);
  std::string jsonl;
  for (const auto& [i, r] : records) jsonl += r.dump() + "\n";
  writeAtomically(out / "sweep.json", merged.toJson().dump(2) + "\n");
  writeAtomically(out / "runs.jsonl", jsonl);
  writeAtomically(out / "results.csv", resultsTable(merged, records));
  const std::size_t n = merged.runCount();
  std::cout << "merge: " << records.size() << " of " << n << " runs from " << inputs.size()
            << " of " << first.shards << " shards into " << (out / "results.csv").string() << "\n";
  if (records.size() < n) {
    std::cerr << "merge: " << (n - records.size()) << " runs of the grid are missing\n";
    return kSomeRunFailed;
  }
  return 0;
}

}  // namespace

void declare(OptionVisitor& v, SweepOptions& o) {
  v.visit(o.scenario,
          option("--scenario", "", "scenario executable to run (steady_cut, scheme1, ...)")
              .noDefault());
  v.visit(o.grid, option("--grid", "",
                         "NAME=V1,V2,...: a flag of the scenario (without dashes) and its values; "
                         "repeat for more axes (the grid is their product, the last varying "
                         "fastest)")
                      .noDefault());
  v.visit(
      o.out,
      option("--out", "", "sweep folder: sweep.json, runs.jsonl, results.csv, runs/").noDefault());
  v.visit(o.jobs, option("--jobs", "", "runs at a time (default: the number of cores)")
                      .range(1, 1024)
                      .resultsUnchanged());
  v.visit(o.shard, option("--shard", "", "K/N: run only the K-th of N slices of the grid"));
  v.visit(o.args, option("args", "", "arguments for every run, after --").noDefault());
}

void declare(OptionVisitor& v, SweepMergeOptions& o) {
  v.visit(o.out, option("--out", "", "folder of the joined table").mandatory().noDefault());
  v.visit(o.shards, option("shards", "", "shard folders").mandatory().noDefault());
}

void checkOptions(const SweepOptions&) {}

void checkOptions(const SweepMergeOptions&) {}

int sweepMergeProgram(const SweepMergeOptions& o) {
  // One merge per folder at a time (src/sim/output_folder.h).
  const OutputFolder folder(o.out, outputSetOf("sweep merge"));
  return merge(o.out, o.shards);
}

int sweepProgram(const SweepOptions& o) {
  Definition d;
  d.scenario = o.scenario;
  d.args = o.args;
  const std::string& out = o.out;
  const std::string& shard = o.shard;
  const int jobs = o.jobs;
  if (d.scenario.empty()) throw std::invalid_argument("--scenario is required");
  if (out.empty()) throw std::invalid_argument("--out is required");
  // One sweep per folder at a time (src/sim/output_folder.h).
  const OutputFolder folder(out, outputSetOf(SweepOptions::kName));
  for (const std::string& g : o.grid) d.axes.push_back(parseAxis(g));
  std::set<std::string> names;
  for (const Axis& a : d.axes)
    if (!names.insert(a.name).second)
      throw std::invalid_argument("--grid: axis '" + a.name + "' given twice");
  const auto slash = shard.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument(shard);
    std::size_t used = 0;
    d.shard = std::stoi(shard.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(shard);
    d.shards = std::stoi(shard.substr(slash + 1), &used);
    if (used != shard.size() - slash - 1) throw std::invalid_argument(shard);
  } catch (const std::logic_error&) {
    throw std::invalid_argument("--shard '" + shard + "': expected K/N, e.g. 2/4");
  }
  if (d.shards < 1 || d.shard < 1 || d.shard > d.shards)
    throw std::invalid_argument("--shard '" + shard + "': expected 1 <= K <= N");
  return runSweep(d, out, jobs);
}

}  // namespace shearer
