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

/// What one query may do.
struct RouteOptions {
  double max_distance_m = std::numeric_limits<double>::infinity();
  /// U-turns onto the same road at intersections (never by default: the matcher asks for them
  /// only to recover where no route without one joins two fixes).
  bool allow_uturns = false;
  /// What turning round at a dead end adds to a route, metres: the car needs room to turn, and
  /// a fix at a dead end's last node is then matched to the road driven in, not to a U-turn
  /// that ties with it.
  double dead_end_uturn_m = 1.0;
  /// A work budget: the search stops after settling this many edges (0: no limit), whatever
  /// it has not reached then counts as not reached (lastHitBudget()).
  std::size_t max_settled = 0;
};

struct RouteResult {
  bool found = false;
  double distance_m = std::numeric_limits<double>::infinity();
  std::vector<EdgeIndex> edges;  ///< from the source edge to the target edge, inclusive
};

class Router {
 public:
  explicit Router(const RoadNetwork& net);

  /// Shortest drive from `from` to `to` within the options' distance. Fills `out`.
  bool route(const EdgePosition& from, const EdgePosition& to, const RouteOptions& options,
             RouteResult& out);
  /// Shortest drive from `from` to each of `targets` within the options' distance:
  /// `distances[i]` is infinity for a target not reached. One search for all targets (the
  /// matcher's transitions). `distances` must have targets.size() elements.
  void routeToMany(const EdgePosition& from, std::span<const EdgePosition> targets,
                   const RouteOptions& options, std::span<double> distances);
  /// Edges settled by the last query (its work).
  std::size_t lastSettled() const { return settled_; }
  /// Whether the last query stopped at RouteOptions::max_settled.
  bool lastHitBudget() const { return hit_budget_; }

 private:
  bool uTurn(EdgeIndex from, EdgeIndex to, bool allow_uturns) const;
  /// What turning from `from` onto `to` adds to a route (turning round: the room it needs).
  double turnCostM(EdgeIndex from, EdgeIndex to, const RouteOptions& options) const;
  /// The search has settled its budget's worth of edges (noted in hit_budget_).
  bool budgetSpent(const RouteOptions& options);
  /// The one Dijkstra over edges both queries run: from the end of `from`'s edge, settling
  /// edges in order of the cost at their end. For every allowed step from a settled edge `e`
  /// (cost at its end) onto `next`, `step(e, next, cost)` is called and returns the cost
  /// beyond which nothing more is wanted (the search ends there).
  template <class Step>
  void search(const EdgePosition& from, const RouteOptions& options, Step&& step);
  const RoadNetwork& net_;
  std::vector<double> dist_;         ///< cost at the end of each edge
  std::vector<std::uint32_t> seen_;  ///< generation stamp per edge
  std::vector<std::uint32_t> parent_;
  std::uint32_t generation_ = 0;
  std::vector<std::pair<double, std::uint32_t>> heap_;
  std::size_t settled_ = 0;
  bool hit_budget_ = false;
};

}  // namespace nav::maps
