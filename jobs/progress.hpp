#pragma once
// A progress line on a terminal (stderr), at most five updates a second; silent otherwise.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace nav::cli {

class Progress {
 public:
  Progress(std::string label, bool quiet) : label_(std::move(label)) {
    enabled_ = !quiet && ::isatty(STDERR_FILENO);
  }
  ~Progress() { done(); }
  bool enabled() const { return enabled_; }
  void update(double fraction) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    std::fprintf(stderr, "\r%s %3.0f%%", label_.c_str(), 100.0 * fraction);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r%s 100%%\n", label_.c_str());
    shown_ = false;
  }

 private:
  std::string label_;
  bool enabled_ = false;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace nav::cli
