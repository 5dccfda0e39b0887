#pragma once
/// @file input_error.hpp
/// The exception loaders throw for invalid input files: it names the file and the line.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace nav {

/// A file that breaks its format. what() reads "FILE:LINE: PROBLEM" (or "FILE: PROBLEM" when
/// the problem has no line), the problem cut to kMaxProblemChars (it may quote a cell of a
/// hostile file). Command-line front ends map it to exit status 2.
class InputError : public std::runtime_error {
 public:
  static constexpr std::size_t kMaxProblemChars = 200;

  InputError(const std::string& file, std::size_t line, const std::string& problem)
      : std::runtime_error(format(file, line, cut(problem))),
        file_(file),
        line_(line),
        problem_(cut(problem)) {}

  const std::string& file() const { return file_; }
  /// Physical 1-based line number (comment lines count); 0 when not about a line.
  std::size_t line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string cut(const std::string& problem) {
    if (problem.size() <= kMaxProblemChars) return problem;
    return problem.substr(0, kMaxProblemChars - 12) + "... (cut)";
  }
  static std::string format(const std::string& file, std::size_t line, const std::string& problem) {
    std::string m = file;
    if (line > 0) {
      m.push_back(':');
      m.append(std::to_string(line));
    }
    m.append(": ");
    m.append(problem);
    return m;
  }
  std::string file_;
  std::size_t line_;
  std::string problem_;
};

}  // namespace nav
