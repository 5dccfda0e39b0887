#pragma once
// One `navigator run` from parsed options: the setup (the map unless one is given), the replay,
// every output committed, and the summary handed to the caller. `run` prints it; `batch` runs
// many of these on threads that share one map.
#include <functional>

#include "run_options.hpp"
#include "run_setup.hpp"
#include "run_summary.hpp"

namespace nav::cli {

/// Runs the drive of `opt` and commits its outputs; then calls `summarise` with the run's
/// report (valid during the call only). A map already in `setup.map` is used as it is (shared,
/// read-only); else `opt.map_path` is read. Returns false when interrupted (nothing written).
/// Throws InputError / UsageError as `run` does (nothing written then either).
bool executeRun(RunOptions& opt, RunSetup& setup,
                const std::function<void(const RunReport&)>& summarise);

}  // namespace nav::cli
