#include "nav/maps/router.hpp"

#include <algorithm>
#include <functional>

namespace nav::maps {

namespace {
constexpr std::uint32_t kNoParent = std::numeric_limits<std::uint32_t>::max();
}

Router::Router(const RoadNetwork& net)
    : net_(net),
      dist_(net.edgeCount(), 0.0),
      seen_(net.edgeCount(), 0),
      parent_(net.edgeCount(), kNoParent) {
  // The heap holds at most a few entries per edge reached; a bounded search reaches few. Room
  // for that up front keeps routing free of allocation (the engine's real-time rule).
  heap_.reserve(std::min<std::size_t>(2 * net.edgeCount() + 16, std::size_t{1} << 16));
}

bool Router::uTurn(EdgeIndex from, EdgeIndex to, bool allow_uturns) const {
  const EdgeInfo& f = net_.edge(from);
  if (allow_uturns || !f.has_reverse || f.reverse != to) return false;
  // Allowed at a dead end: the reverse is the only way on.
  for (EdgeIndex e : net_.outEdges(f.to)) {
    if (e != to) return true;
  }
  return false;
}

double Router::turnCostM(EdgeIndex from, EdgeIndex to, const RouteOptions& options) const {
  const EdgeInfo& in = net_.edge(from);
  return in.has_reverse && in.reverse == to ? options.dead_end_uturn_m : 0.0;
}

bool Router::budgetSpent(const RouteOptions& options) {
  if (options.max_settled == 0 || settled_ < options.max_settled) return false;
  hit_budget_ = true;
  return true;
}

template <class Step>
void Router::search(const EdgePosition& from, const RouteOptions& options, Step&& step) {
  settled_ = 0;
  hit_budget_ = false;
  if (++generation_ == 0) {  // wrapped: clear the stamps once every 4 billion queries
    std::fill(seen_.begin(), seen_.end(), 0);
    generation_ = 1;
  }
  heap_.clear();
  const auto relax = [&](std::uint32_t e, double cost, std::uint32_t parent) {
    if (seen_[e] == generation_ && dist_[e] <= cost) return;
    seen_[e] = generation_;
    dist_[e] = cost;
    parent_[e] = parent;
    heap_.emplace_back(cost, e);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  };
  const std::uint32_t src = from.edge.value();
  relax(src, net_.edge(from.edge).length_m - from.offset_m, kNoParent);
  double wanted = std::numeric_limits<double>::infinity();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [cost, e] = heap_.back();
    heap_.pop_back();
    if (seen_[e] == generation_ && cost > dist_[e]) continue;  // stale entry
    if (cost >= wanted || cost > options.max_distance_m) break;
    if (budgetSpent(options)) break;
    ++settled_;
    for (EdgeIndex next : net_.outEdges(net_.edge(EdgeIndex(e)).to)) {
      if (uTurn(EdgeIndex(e), next, options.allow_uturns) || !net_.turnAllowed(EdgeIndex(e), next))
        continue;
      const double turn_m = turnCostM(EdgeIndex(e), next, options);
      wanted = step(EdgeIndex(e), next, cost + turn_m);
      if (next.value() != src) relax(next.value(), cost + turn_m + net_.edge(next).length_m, e);
    }
  }
}

bool Router::route(const EdgePosition& from, const EdgePosition& to, const RouteOptions& options,
                   RouteResult& out) {
  out.found = false;
  out.distance_m = std::numeric_limits<double>::infinity();
  out.edges.clear();
  settled_ = 0;
  if (from.edge == to.edge && to.offset_m >= from.offset_m) {
    out.found = to.offset_m - from.offset_m <= options.max_distance_m;
    if (out.found) {
      out.distance_m = to.offset_m - from.offset_m;
      out.edges.push_back(from.edge);
    }
    return out.found;
  }
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t best_parent = kNoParent;
  search(from, options, [&](EdgeIndex e, EdgeIndex next, double cost) {
    if (next == to.edge && cost + to.offset_m < best) {
      best = cost + to.offset_m;
      best_parent = e.value();
    }
    return best;
  });
  if (best > options.max_distance_m || best_parent == kNoParent) return false;
  out.found = true;
  out.distance_m = best;
  out.edges.push_back(to.edge);
  for (std::uint32_t e = best_parent; e != kNoParent; e = parent_[e]) {
    out.edges.push_back(EdgeIndex(e));
    if (e == from.edge.value()) break;
  }
  std::reverse(out.edges.begin(), out.edges.end());
  return true;
}

void Router::routeToMany(const EdgePosition& from, std::span<const EdgePosition> targets,
                         const RouteOptions& options, std::span<double> distances) {
  const double inf = std::numeric_limits<double>::infinity();
  std::size_t open = 0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const double along = targets[i].offset_m - from.offset_m;
    const bool ahead = targets[i].edge == from.edge && along >= 0.0;
    distances[i] = ahead && along <= options.max_distance_m ? along : inf;
    if (distances[i] == inf) ++open;
  }
  settled_ = 0;
  hit_budget_ = false;
  if (open == 0) return;
  double worst_found = 0.0;  // once every target is found, a cost beyond them all ends it
  search(from, options, [&](EdgeIndex, EdgeIndex next, double cost) {
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const double total = cost + targets[i].offset_m;
      if (targets[i].edge != next || total > options.max_distance_m || total >= distances[i]) {
        continue;
      }
      if (distances[i] == inf) --open;
      distances[i] = total;
    }
    if (open > 0) return inf;
    worst_found = 0.0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      if (distances[i] < inf) worst_found = std::max(worst_found, distances[i]);
    }
    return worst_found;
  });
}

}  // namespace nav::maps
