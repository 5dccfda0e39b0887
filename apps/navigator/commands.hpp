#pragma once
/// @file commands.hpp
/// The navigator's subcommands. Each takes the arguments after its name and returns the exit
/// status; they throw cli::UsageError or nav::InputError for status 2.

#include <string>
#include <vector>

#include "interrupt.hpp"

namespace nav::cli {

using Argv = std::vector<std::string>;

int runInspect(const Argv& args);
int runRun(const Argv& args);
int runImport(const Argv& args);
int runMatch(const Argv& args);
int runEval(const Argv& args);
int runSimulate(const Argv& args);
int runLive(const Argv& args);
int runReport(const Argv& args);
int runBatch(const Argv& args);
int runPerturb(const Argv& args);

/// When one of `outputs` is `-` (standard output), the summary a command prints afterwards must
/// not mix with that data: flushes standard output and points it at standard error from now on.
/// Call it after the outputs are committed.
void summaryToStandardErrorIfStreamed(const std::vector<std::string>& outputs);

}  // namespace nav::cli
