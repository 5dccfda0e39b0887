#pragma once
/// @file route_score.hpp
/// Route scores (docs/INTERFACES.md, "Scores"): directed consecutive OSM node pairs compared as
/// sets, weighted by their length.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace nav {

using Segment = std::pair<std::int64_t, std::int64_t>;  ///< (from node, to node)

struct RouteScore {
  double truth_m = 0.0;
  double matched_m = 0.0;
  double common_m = 0.0;
  double missing_m = 0.0;  ///< truth not matched
  double extra_m = 0.0;    ///< matched not in truth
  std::size_t truth_segments = 0, matched_segments = 0, unknown_segments = 0;
  /// Newson & Krumm: (missing + extra) / truth.
  double mismatch() const { return truth_m > 0 ? (missing_m + extra_m) / truth_m : 0.0; }
  /// common / max(truth, matched).
  double accuracy() const {
    const double d = std::max(truth_m, matched_m);
    return d > 0 ? common_m / d : 0.0;
  }
};

/// Scores `matched` against `truth`; `length_m` gives a segment's length (NaN if the map does
/// not know it: such a segment counts as unknown and weighs nothing).
RouteScore scoreRoute(const std::vector<Segment>& truth, const std::vector<Segment>& matched,
                      const std::function<double(const Segment&)>& length_m);

/// Segments of a ROUTE.csv (`osm_node_id,piece`): consecutive rows of one piece. Throws
/// InputError with the line for a broken file.
std::vector<Segment> readRouteCsv(const std::string& path);
/// Segments of a ground-truth route (`from_node_id,to_node_id` columns, any others ignored).
std::vector<Segment> readTruthRouteCsv(const std::string& path);

}  // namespace nav
