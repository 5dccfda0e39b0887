#pragma once
// navigator eval --every: a trace matched at several sampling intervals, every starting offset
// of each, scored against the ground-truth route trimmed to the kept fixes.
#include <nlohmann/json.hpp>

#include "args.hpp"

namespace nav::cli {

/// Prints the table (or returns the JSON member "every" when `json`): per interval the runs,
/// the mean and the worst route accuracy and mismatch.
nlohmann::json evalEvery(const Args& args, bool json);

}  // namespace nav::cli
