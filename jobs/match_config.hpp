#pragma once
// The matcher's settings from a `--config` file (`navigator match` and `eval --every`): the
// `map.match.*` keys of the same file `navigator run` reads (docs/INTERFACES.md).
#include <string>

#include "nav/mapmatch/matcher.hpp"

namespace nav::cli {

/// The matcher settings of config file `path`: the defaults, then its `map.match.*` keys. Its
/// other keys are read and checked as `run` does, and do not apply. Throws InputError naming
/// the file and the line for an unknown key or a bad value.
mapmatch::MatchConfig readMatchConfig(const std::string& path);

}  // namespace nav::cli
