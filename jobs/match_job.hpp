#pragma once
// One `navigator match` from parsed options on a loaded map: the trace read and matched, the
// outputs committed, the summary returned. `match` prints it; `batch` runs many of these on
// threads that share one map.
#include <cstddef>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "map_area.hpp"
#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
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
  /// --gt-route: the ground-truth route the report's missed and extra stretches are drawn from.
  std::optional<std::string> gt_route_path;
  MapLoad map_load = MapLoad::kAuto;  ///< --map-load
  mapmatch::MatchConfig cfg;
  gps::FixQualityConfig quality;
};

/// What one match gave.
struct MatchOutcome {
  bool interrupted = false;
  bool matched_any = false;  ///< false: nothing matched, nothing written (exit status 1)
  nlohmann::json summary;    ///< the `match --json` object
};

/// Gives the map for a trace (read whole, by the trace's area, or one already loaded).
using MapForTrace =
    std::function<std::shared_ptr<const maps::MemoryRoadNetwork>(const gps::GpsTrace&)>;

/// Reads `opt.gps_path`, matches it on the map `map_for` gives for it and commits the outputs
/// when anything matched. Throws InputError for a bad trace or map.
MatchOutcome executeMatch(const MatchOptions& opt, const MapForTrace& map_for);

}  // namespace nav::cli
