#pragma once
/// @file route_output.hpp
/// ROUTE.csv (docs/INTERFACES.md): `osm_node_id,piece`, the nodes of every road segment the car
/// was on, in driving order, the partly driven first and last segments included whole.

#include <ostream>
#include <vector>

#include "nav/mapmatch/matcher.hpp"
#include "nav/mapmatch/online_matcher.hpp"

namespace nav::mapmatch {

struct RouteNode {
  OsmNodeId node;
  int piece = 0;
};

/// A position on the road network that a route passes.
struct RoutePoint {
  EdgeIndex edge;
  double offset_m = 0.0;
  bool break_before = false;  ///< no route joins it to the previous point: a new piece
  /// Odometer distance driven up to this point from any fixed origin (kUnknown without one):
  /// a route between two points much longer than what the car drove between them is a
  /// wrong decision, not a loop it drove.
  double travelled_m = kUnknown;
  /// When the car was there (kUnknown if not known): across a long gap the straight line says
  /// little of the route, and DetourRule::straight_max_gap_s lifts its rule.
  double time_s = kUnknown;
};

/// Collects the online matcher's decisions (the lagged ones, then the newest at the end of a
/// drive) as route points: a stay in the off-road state between two road decisions starts a
/// new piece there (ROUTE.csv's `piece`) when it lasted `min_off_road_epochs` decisions (a
/// single off-road decision between road ones is a wrong one, skipped like a fix far from
/// every road).
class RouteDecisions {
 public:
  explicit RouteDecisions(std::size_t min_off_road_epochs = MatchConfig{}.off_road.break_min_epochs)
      : min_off_road_epochs_(min_off_road_epochs) {}
  /// Adds a decision: a road match becomes a point; an off-road one marks a stay off the road;
  /// one with neither (no road near, none yet) adds nothing.
  void add(const OnlineMatch& m);
  /// An off-road decision (one before the first point counts for nothing).
  void offRoad();
  /// A road decision: `p`, a new piece when the stay off the road before it was long enough.
  void onRoad(RoutePoint p);
  const std::vector<RoutePoint>& points() const { return points_; }
  std::size_t size() const { return points_.size(); }

 private:
  std::vector<RoutePoint> points_;
  std::size_t min_off_road_epochs_;
  std::size_t off_road_epochs_ = 0;  ///< off-road decisions since the last point
};

/// When a point only a detour reaches is an outlier of the decisions, not a loop the car drove,
/// and how long such points are held back before the reference is taken to be the wrong one.
struct DetourRule {
  /// A route longer than straight_factor x the straight line + straight_slack_m is a detour...
  double straight_factor = 3.0;
  double straight_slack_m = 60.0;
  /// ... between points at most this far apart in time (or untimed): over a longer gap a
  /// loop much longer than the straight line is a route the car may well have driven.
  double straight_max_gap_s = 30.0;
  /// ... and, with an odometer, one longer than odometer_factor x the distance driven +
  /// odometer_slack_m.
  double odometer_factor = 2.0;
  double odometer_slack_m = 30.0;
  std::size_t max_held_points = 3;  ///< held back at most this many points, then a new piece
};

/// Joins matched positions into route pieces by shortest paths. A point a little behind the
/// previous one (within `jitter_m`, standstill jitter) adds nothing: the car drove no loop.
std::vector<RoutePiece> routeThrough(const maps::RoadNetwork& net,
                                     const std::vector<RoutePoint>& points, double jitter_m,
                                     double max_gap_m, const DetourRule& detour = {});

/// The node rows of the matched pieces.
std::vector<RouteNode> routeNodes(const maps::RoadNetwork& net,
                                  const std::vector<RoutePiece>& pieces);
/// The matched pieces as polylines in the network's frame, one per piece, the first and last
/// edges cut at the piece's offsets (for maps: the GeoJSON of `navigator run`).
std::vector<std::vector<EastNorth>> routeGeometry(const maps::RoadNetwork& net,
                                                  const std::vector<RoutePiece>& pieces);
/// Writes the header and the rows.
void writeRouteCsv(std::ostream& out, const std::vector<RouteNode>& nodes);

}  // namespace nav::mapmatch
