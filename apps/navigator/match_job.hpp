#pragma once
// One `navigator match` from parsed options on a loaded map: the trace read and matched, the
// outputs committed, the summary returned. `match` prints it; `batch` runs many of these on
// threads that share one map.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "nav/gps/fix_quality.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/maps/memory_road_network.hpp"

namespace nav::cli {

/// What `match` was asked for.
struct MatchOptions {
  std::string map_path, gps_path, route_path;
  std::optional<std::string> points_path;
  std::size_t every = 1;
  bool use_heading = true;
  bool json = false;  ///< --json: the summary as one JSON object
  std::optional<std::string> report_path;
  mapmatch::MatchConfig cfg;
  gps::FixQualityConfig quality;
};

/// What one match gave.
struct MatchOutcome {
  bool interrupted = false;
  bool matched_any = false;  ///< false: nothing matched, nothing written (exit status 1)
  nlohmann::json summary;    ///< the `match --json` object
};

/// Reads `opt.gps_path`, matches it on `net` and commits the outputs when anything matched.
/// `load_s` is the map's load time, for the summary. Throws InputError for a bad trace.
MatchOutcome executeMatch(const MatchOptions& opt, const maps::MemoryRoadNetwork& net,
                          double load_s);

}  // namespace nav::cli
