#include "reliability/run_files.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim/child_process.h"

namespace shearer::test {
namespace {

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

bool isNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

std::string freshDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("shearer_reliability_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string executable(const std::string& name) {
  return std::string(SHEARER_BIN_DIR) + "/" + name;
}

ProcessResult runProcess(const std::string& exe, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {exe};
  argv.insert(argv.end(), args.begin(), args.end());
  const ChildResult c = runChild(argv, {ChildStream::capture(), ChildStream::capture()});
  ProcessResult r;
  r.exit_code = c.exit_code;
  r.out = c.out;
  r.err = c.started ? c.err : c.start_error;
  return r;
}

ProcessResult runProcess(const std::string& exe, const std::vector<std::string>& args,
                         const std::string&) {
  return runProcess(exe, args);
}

int startProcess(const std::string& exe, const std::vector<std::string>& args,
                 const std::string& err_file) {
  std::vector<std::string> argv = {exe};
  argv.insert(argv.end(), args.begin(), args.end());
  return startChild(argv, {ChildStream::discard(), ChildStream::file(err_file)});
}

bool waitForRows(int pid, const std::string& csv_path, double timeout_s, bool* ended) {
  const auto start = std::chrono::steady_clock::now();
  *ended = false;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
         timeout_s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (checkCsv(csv_path).rows > 0) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      *ended = true;
      return false;
    }
  }
  return false;
}

int waitForExit(int pid, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
         timeout_s) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

CsvCheck checkCsv(const std::string& path) {
  CsvCheck c;
  const std::string text = readBytes(path);
  if (text.empty()) return c;
  c.readable = true;
  c.ends_with_newline = text.back() == '\n';
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  c.header = splitFields(line);
  c.fields = c.header.size();
  while (std::getline(in, line)) {
    ++c.rows;
    const std::vector<std::string> f = splitFields(line);
    bool ok = f.size() == c.fields;
    double t = 0;
    for (std::size_t i = 0; ok && i < f.size(); ++i) {
      double v = 0;
      ok = isNumber(f[i], &v);
      if (i == 0) t = v;
    }
    if (!ok) {
      ++c.bad_rows;
      continue;
    }
    if (c.rows == 1) c.first_time = t;
    c.last_time = t;
  }
  return c;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(in);
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The data rows of a CSV, split at the commas (the header dropped).
std::vector<std::vector<std::string>> rowsOf(const std::string& path) {
  std::istringstream in(readBytes(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

}  // namespace shearer::test
