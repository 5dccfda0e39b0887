#pragma once
// Runs a shell command for CLI tests and captures its exit status and combined output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

namespace nav::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline CommandResult runCommand(const std::string& cmd) {
  CommandResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string navigator() { return NAV_NAVIGATOR_EXE; }

/// The first capture of `pattern` in `text` as a number. When absent the test fails here and
/// the value is NaN, which no later comparison passes.
inline double capturedNumber(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) {
    ADD_FAILURE() << "no match for /" << pattern << "/ in:\n" << text;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::stod(m[1]);
}

/// A command's exit status, its standard output parsed as JSON (null when it is not JSON, and
/// the test fails) and its standard error.
struct JsonResult {
  int exit_code = -1;
  nlohmann::json json;
  std::string errors;
};

/// Runs a command that prints one JSON object (`--json`), its stderr kept apart.
inline JsonResult runJson(const std::string& cmd) {
  char tmpl[] = "/tmp/navtest-stderr.XXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd >= 0) ::close(fd);
  const CommandResult r = runCommand("{ " + cmd + " 2>" + tmpl + "; }");
  JsonResult j;
  j.exit_code = r.exit_code;
  {
    std::ifstream in(tmpl);
    j.errors.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::remove(tmpl);
  j.json = nlohmann::json::parse(r.output, nullptr, /*allow_exceptions=*/false);
  if (j.json.is_discarded()) {
    ADD_FAILURE() << "not JSON from: " << cmd << "\n" << r.output << j.errors;
    j.json = nullptr;
  }
  return j;
}

/// The number at JSON pointer `path` ("/truth/heading_error_deg/rms"). When absent or not a
/// number the test fails here and the value is NaN.
inline double numberAt(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json::json_pointer p(path);
  if (!j.is_object() || !j.contains(p) || !j.at(p).is_number()) {
    ADD_FAILURE() << "no number at " << path << " in " << j.dump(1);
    return std::numeric_limits<double>::quiet_NaN();
  }
  return j.at(p).get<double>();
}
inline std::string dataPath(const std::string& name) {
  return std::string(NAV_TEST_DATA_DIR) + "/" + name;
}

/// The whole file as a string (empty if it cannot be read).
inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh temporary directory for one test, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/navtest.XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() { runCommand("rm -rf '" + path_ + "'"); }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }

 private:
  std::string path_;
};

}  // namespace nav::test
