#pragma once
/// @file commands.hpp
/// The navigator's subcommands. Each takes the arguments after its name and returns the exit
/// status; they throw cli::UsageError or nav::InputError for status 2.

#include <string>
#include <vector>

namespace nav::cli {

using Argv = std::vector<std::string>;

int runInspect(const Argv& args);
int runRun(const Argv& args);
int runImport(const Argv& args);
int runMatch(const Argv& args);
int runEval(const Argv& args);
int runSimulate(const Argv& args);

/// Exit status for an interrupted command (Ctrl-C).
inline constexpr int kExitInterrupted = 130;

/// Installs a SIGINT/SIGTERM handler that sets interrupted(); long loops poll it.
void installInterruptHandler();
bool interrupted();

}  // namespace nav::cli
