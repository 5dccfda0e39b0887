#include "nav/mapmatch/route_output.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "nav/core/fixed_ring.hpp"
#include "nav/maps/router.hpp"

namespace nav::mapmatch {

void RouteDecisions::add(const OnlineMatch& m) {
  if (m.offroad) offRoad();
  if (m.matched) onRoad({m.edge, m.offset_m, false, m.travelled_m});
}

void RouteDecisions::offRoad() {
  if (!points_.empty()) ++off_road_epochs_;
}

void RouteDecisions::onRoad(RoutePoint p) {
  p.break_before = p.break_before || off_road_epochs_ >= min_off_road_epochs_;
  points_.push_back(p);
  off_road_epochs_ = 0;
}

namespace {

/// Edge length over its plane polyline length: turns plane steps into offsets along the edge.
double planeScale(const maps::RoadNetwork& net, EdgeIndex e) {
  const auto g = net.geometry(e);
  double plane = 0.0;
  for (std::size_t i = 1; i < g.size(); ++i) {
    plane += std::hypot(g[i].east_m - g[i - 1].east_m, g[i].north_m - g[i - 1].north_m);
  }
  return plane > 0.0 ? net.edge(e).length_m / plane : 1.0;
}

/// Index of the segment (between node k and k+1) holding `offset_m` along the edge.
std::size_t segmentAt(const maps::RoadNetwork& net, EdgeIndex e, double offset_m) {
  const auto g = net.geometry(e);
  const double scale = planeScale(net, e);
  double walked = 0.0;
  for (std::size_t i = 1; i < g.size(); ++i) {
    walked += scale * std::hypot(g[i].east_m - g[i - 1].east_m, g[i].north_m - g[i - 1].north_m);
    if (offset_m < walked || i + 1 == g.size()) return i - 1;
  }
  return 0;
}

/// Appends the part of edge `e` between the offsets `from_m` and `to_m` to `line`.
void appendEdgePart(const maps::RoadNetwork& net, EdgeIndex e, double from_m, double to_m,
                    std::vector<EastNorth>& line) {
  const auto g = net.geometry(e);
  const double scale = planeScale(net, e);
  const auto add = [&line](const EastNorth& p) {
    if (line.empty() ||
        std::hypot(p.east_m - line.back().east_m, p.north_m - line.back().north_m) > 1e-3) {
      line.push_back(p);
    }
  };
  add(maps::pointAlongEdge(net, e, from_m).snapped);
  double walked = 0.0;
  for (std::size_t i = 1; i + 1 < g.size(); ++i) {
    walked += scale * std::hypot(g[i].east_m - g[i - 1].east_m, g[i].north_m - g[i - 1].north_m);
    if (walked > from_m && walked < to_m) add(g[i]);
  }
  add(maps::pointAlongEdge(net, e, to_m).snapped);
}

}  // namespace

std::vector<std::vector<EastNorth>> routeGeometry(const maps::RoadNetwork& net,
                                                  const std::vector<RoutePiece>& pieces) {
  std::vector<std::vector<EastNorth>> lines;
  for (const RoutePiece& rp : pieces) {
    if (rp.edges.empty()) continue;
    std::vector<EastNorth> line;
    for (std::size_t k = 0; k < rp.edges.size(); ++k) {
      const EdgeIndex e = rp.edges[k];
      const double from = k == 0 ? rp.start_offset_m : 0.0;
      const double to = k + 1 == rp.edges.size() ? rp.end_offset_m : net.edge(e).length_m;
      appendEdgePart(net, e, from, std::max(from, to), line);
    }
    if (line.size() >= 2) lines.push_back(std::move(line));
  }
  return lines;
}

namespace {

/// Joins the matched points one by one (routeThrough). A point that no route reaches, or only
/// a detour, is held back: a momentary wrong decision of the matcher is skipped; when the
/// disagreement lasts (DetourRule::max_held_points), the reference was the wrong one: a new piece
/// starts at the first point held back.
class PieceBuilder {
 public:
  PieceBuilder(const maps::RoadNetwork& net, double jitter_m, double max_gap_m,
               const DetourRule& detour)
      : net_(net), router_(net), jitter_m_(jitter_m), max_gap_m_(max_gap_m), detour_(detour) {}

  void add(const RoutePoint& m) {
    if (!ref_ || m.break_before) {
      startPiece(m);
      return;
    }
    switch (link(*ref_, m)) {
      case Link::kBehind:
        return;
      case Link::kJoined:
        extend(m);
        return;
      case Link::kHeld:
        if (held_count_ < std::min(detour_.max_held_points, kHeldCapacity)) {
          held_[held_count_++] = &m;
          return;
        }
        restartAtHeld(m);
        return;
    }
  }
  std::vector<RoutePiece> take() { return std::move(pieces_); }

 private:
  static constexpr std::size_t kHeldCapacity = 8;  ///< the most max_held_points may be
  static constexpr std::size_t kHistory = 6;       ///< extensions that can be undone
  enum class Link { kBehind, kJoined, kHeld };

  /// How `m` follows `ref`; on kJoined route_ holds the route.
  Link link(const RoutePoint& ref, const RoutePoint& m) {
    const bool behind =
        (m.edge == ref.edge && m.offset_m <= ref.offset_m &&
         ref.offset_m - m.offset_m <= jitter_m_) ||
        (m.edge != ref.edge &&
         router_.route({m.edge, m.offset_m}, {ref.edge, ref.offset_m}, {jitter_m_, false}, route_));
    if (behind) return Link::kBehind;
    // The decoder may have linked these with a U-turn.
    const bool ok =
        router_.route({ref.edge, ref.offset_m}, {m.edge, m.offset_m}, {max_gap_m_, false},
                      route_) ||
        router_.route({ref.edge, ref.offset_m}, {m.edge, m.offset_m}, {max_gap_m_, true}, route_);
    return ok && !isDetour(ref, m) ? Link::kJoined : Link::kHeld;
  }

  /// A point that only a long detour reaches (a momentary wrong direction or road) is an
  /// outlier of the decisions, not a loop the car drove.
  bool isDetour(const RoutePoint& ref, const RoutePoint& m) const {
    const EastNorth a = maps::pointAlongEdge(net_, ref.edge, ref.offset_m).snapped;
    const EastNorth b = maps::pointAlongEdge(net_, m.edge, m.offset_m).snapped;
    const double straight = std::hypot(b.east_m - a.east_m, b.north_m - a.north_m);
    const double driven = m.travelled_m - ref.travelled_m;  // NaN without an odometer
    const bool too_far_for_odometer =
        std::isfinite(driven) &&
        route_.distance_m > detour_.odometer_factor * driven + detour_.odometer_slack_m;
    const bool long_gap = m.time_s - ref.time_s > detour_.straight_max_gap_s;  // false if NaN
    return (!long_gap &&
            route_.distance_m > detour_.straight_factor * straight + detour_.straight_slack_m) ||
           too_far_for_odometer;
  }

  void startPiece(const RoutePoint& m) {
    held_count_ = 0;
    history_.clear();
    piece_distance_m_ = 0.0;
    pieces_.emplace_back();
    pieces_.back().edges.push_back(m.edge);
    pieces_.back().start_offset_m = pieces_.back().end_offset_m = m.offset_m;
    ref_ = &m;
  }

  void extend(const RoutePoint& m) {
    held_count_ = 0;
    RoutePiece& rp = pieces_.back();
    history_.push({ref_, rp.edges.size(), rp.end_offset_m, piece_distance_m_});
    for (std::size_t i = 1; i < route_.edges.size(); ++i) rp.edges.push_back(route_.edges[i]);
    rp.end_offset_m = m.offset_m;
    piece_distance_m_ += route_.distance_m;
    ref_ = &m;
    replaceLoopTheOdometerDenies(m);
  }

  /// The piece as it was before one of its extensions.
  struct Undo {
    const RoutePoint* ref = nullptr;
    std::size_t edges = 0;
    double end_offset_m = 0.0;
    double distance_m = 0.0;  ///< route length of the piece up to `ref`
  };

  void rollBack(const Undo& u) {
    RoutePiece& rp = pieces_.back();
    rp.edges.resize(u.edges);
    rp.end_offset_m = u.end_offset_m;
    piece_distance_m_ = u.distance_m;
    ref_ = u.ref;
  }

  /// Several short links may add up to a loop (a small one-way block, a roundabout beside the
  /// road) around a direct path that the odometer prefers: the points of the last few epochs
  /// lie on the loop only because the decisions were wrong for a moment. The oldest point of
  /// the window is routed to `m` directly; when the route through the points is longer than
  /// the distance driven by more than the slack and the direct route fits that distance
  /// clearly better, the direct one replaces it.
  void replaceLoopTheOdometerDenies(const RoutePoint& m) {
    if (!std::isfinite(m.travelled_m)) return;
    for (std::size_t back = history_.size(); back >= 2; --back) {
      const Undo u = history_.back(back - 1);  // the oldest first
      if (!std::isfinite(u.ref->travelled_m)) continue;
      const double driven = m.travelled_m - u.ref->travelled_m;
      const double through = piece_distance_m_ - u.distance_m;
      if (through - driven < detour_.odometer_slack_m) return;  // the points fit the odometer
      maps::RouteResult direct;
      // The direct route must fit the distance driven clearly better (by half the slack).
      if (!router_.route({u.ref->edge, u.ref->offset_m}, {m.edge, m.offset_m}, {through, false},
                         direct) ||
          std::abs(direct.distance_m - driven) >
              std::abs(through - driven) - 0.5 * detour_.odometer_slack_m) {
        continue;
      }
      rollBack(u);
      history_.clear();
      route_ = std::move(direct);
      RoutePiece& rp = pieces_.back();
      for (std::size_t i = 1; i < route_.edges.size(); ++i) rp.edges.push_back(route_.edges[i]);
      rp.end_offset_m = m.offset_m;
      piece_distance_m_ += route_.distance_m;
      ref_ = &m;
      return;
    }
  }

  /// The disagreement lasted. If the points held back follow the reference before it, the last
  /// extension was the wrong decision: it is undone. Else a new piece starts at the first point
  /// held back. Then the others are added again.
  void restartAtHeld(const RoutePoint& m) {
    std::array<const RoutePoint*, kHeldCapacity> held = held_;
    const std::size_t n = held_count_;
    held_count_ = 0;
    // The newest extension first, then older ones: a few points that went astray together
    // (into a dead end and back, say) are undone together.
    bool undone = false;
    for (std::size_t i = 0; i < history_.size() && !undone; ++i) {
      const Undo u = history_.back(i);
      if (link(*u.ref, *held[0]) != Link::kJoined) continue;
      maps::RouteResult joined = std::move(route_);
      rollBack(u);
      history_.clear();
      route_ = std::move(joined);
      extend(*held[0]);
      undone = true;
    }
    if (!undone) startPiece(*held[0]);
    for (std::size_t i = 1; i < n; ++i) add(*held[i]);
    add(m);
  }

  const maps::RoadNetwork& net_;
  maps::Router router_;
  maps::RouteResult route_;
  double jitter_m_, max_gap_m_;
  DetourRule detour_;
  std::vector<RoutePiece> pieces_;
  const RoutePoint* ref_ = nullptr;
  std::array<const RoutePoint*, kHeldCapacity> held_{};
  std::size_t held_count_ = 0;
  double piece_distance_m_ = 0.0;      ///< route length of the current piece
  FixedRing<Undo, kHistory> history_;  ///< the piece before each of its last extensions
};

}  // namespace

std::vector<RoutePiece> routeThrough(const maps::RoadNetwork& net,
                                     const std::vector<RoutePoint>& points, double jitter_m,
                                     double max_gap_m, const DetourRule& detour) {
  PieceBuilder b(net, jitter_m, max_gap_m, detour);
  for (const RoutePoint& m : points) b.add(m);
  return b.take();
}

std::vector<RouteNode> routeNodes(const maps::RoadNetwork& net,
                                  const std::vector<RoutePiece>& pieces) {
  std::vector<RouteNode> out;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const RoutePiece& rp = pieces[p];
    if (rp.edges.empty()) continue;
    const int piece = static_cast<int>(p);
    for (std::size_t k = 0; k < rp.edges.size(); ++k) {
      const EdgeIndex e = rp.edges[k];
      const auto nodes = net.osmNodes(e);
      std::size_t first = 0, last = nodes.size() - 1;
      if (k == 0) first = segmentAt(net, e, rp.start_offset_m);
      if (k + 1 == rp.edges.size()) last = segmentAt(net, e, rp.end_offset_m) + 1;
      if (k > 0) first = std::max<std::size_t>(first, 1);  // shared with the previous edge
      if (k == 0 && rp.edges.size() == 1 && last <= first) last = first + 1;
      for (std::size_t i = first; i <= last && i < nodes.size(); ++i)
        out.push_back({nodes[i], piece});
    }
  }
  return out;
}

void writeRouteCsv(std::ostream& out, const std::vector<RouteNode>& nodes) {
  out << "osm_node_id,piece\n";
  for (const RouteNode& n : nodes) out << n.node.value() << ',' << n.piece << '\n';
}

}  // namespace nav::mapmatch
