#pragma once
/// @file args.hpp
/// A small command-line parser for the navigator's subcommands: `--flag VALUE`, `--flag=VALUE`,
/// boolean `--switch`, repeatable flags and positional arguments. Unknown flags are usage errors.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nav::cli {

/// Bad usage: unknown flag, missing value, bad number. Exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FlagSpec {
  std::string name;        ///< without the leading "--"
  std::string value_name;  ///< empty for a switch
  std::string help;
  bool repeatable = false;
};

class Args {
 public:
  /// Parses `argv` after the subcommand name. `--help` and `-h` set helpRequested(). More
  /// than `max_positional` arguments that are no option (a stray word, a value given to a
  /// switch) are a UsageError naming the first.
  Args(const std::string& command, std::vector<FlagSpec> specs,
       const std::vector<std::string>& argv, std::size_t max_positional = 0);

  bool helpRequested() const { return help_; }
  bool has(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  /// The value of a required flag; UsageError if absent.
  std::string required(const std::string& name) const;
  std::optional<double> number(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }
  /// The options block of the help text.
  std::string optionsHelp() const;

 private:
  const FlagSpec* find(const std::string& name) const;
  /// Takes the option at argv[i] (and its value); returns the index of the last word taken.
  std::size_t takeFlag(const std::vector<std::string>& argv, std::size_t i);
  /// Throws the UsageError for argv[at], an argument too many.
  [[noreturn]] void refuseStray(const std::vector<std::string>& argv, std::size_t at,
                                std::size_t max_positional) const;
  /// A UsageError "navigator COMMAND: problem (see navigator COMMAND --help)".
  UsageError usage(const std::string& problem) const;
  std::string command_;
  std::vector<FlagSpec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

/// Parses "A:B" into two numbers; UsageError naming the flag otherwise.
std::pair<double, double> parseRange(const std::string& flag, const std::string& text);

}  // namespace nav::cli
