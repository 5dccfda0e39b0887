#pragma once
// Runs a shell command for CLI tests and captures its exit status and combined output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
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

/// The first capture of `pattern` in `text` as a number; -1 when absent.
inline double capturedNumber(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return -1.0;
  return std::stod(m[1]);
}
inline std::string dataPath(const std::string& name) {
  return std::string(NAV_TEST_DATA_DIR) + "/" + name;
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
