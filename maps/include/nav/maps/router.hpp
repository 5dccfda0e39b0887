#pragma once
/// @file router.hpp
/// Bounded shortest paths between positions on edges: edge-based Dijkstra (so that turn
/// restrictions hold), one-way respected, no U-turn onto the same road except at a dead end.
/// A Router keeps its work arrays between queries: after the first query on a network it does
/// not allocate. Not thread-safe: one Router per thread.

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "nav/maps/road_network.hpp"

namespace nav::maps {

/// A position on a directed edge.
struct EdgePosition {
  EdgeIndex edge;
  double offset_m = 0.0;  ///< from the edge's start
};

struct RouteResult {
  bool found = false;
  double distance_m = std::numeric_limits<double>::infinity();
  std::vector<EdgeIndex> edges;  ///< from the source edge to the target edge, inclusive
};

class Router {
 public:
  explicit Router(const RoadNetwork& net);

  /// Shortest drive from `from` to `to` no longer than `max_distance_m`. Fills `out`.
  bool route(const EdgePosition& from, const EdgePosition& to, double max_distance_m,
             RouteResult& out);
  /// Shortest drive from `from` to each of `targets` within `max_distance_m`: `distances[i]`
  /// is infinity for a target not reached. One search for all targets (the matcher's
  /// transitions). `distances` must have targets.size() elements.
  void routeToMany(const EdgePosition& from, std::span<const EdgePosition> targets,
                   double max_distance_m, std::span<double> distances);
  /// Allows U-turns onto the same road at intersections (off by default; the matcher uses it
  /// to recover where no route without one joins two fixes).
  void setAllowUTurns(bool allow) { allow_uturns_ = allow; }
  /// Edges settled by the last query (its work).
  std::size_t lastSettled() const { return settled_; }

 private:
  bool uTurn(EdgeIndex from, EdgeIndex to) const;
  const RoadNetwork& net_;
  std::vector<double> dist_;         ///< cost at the end of each edge
  std::vector<std::uint32_t> seen_;  ///< generation stamp per edge
  std::vector<std::uint32_t> parent_;
  std::uint32_t generation_ = 0;
  std::vector<std::pair<double, std::uint32_t>> heap_;
  std::size_t settled_ = 0;
  bool allow_uturns_ = false;
};

}  // namespace nav::maps
