#pragma once
/// @file route_output.hpp
/// ROUTE.csv (docs/INTERFACES.md): `osm_node_id,piece`, the nodes of every road segment the car
/// was on, in driving order, the partly driven first and last segments included whole.

#include <ostream>
#include <vector>

#include "nav/mapmatch/matcher.hpp"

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
};

/// Joins matched positions into route pieces by shortest paths. A point a little behind the
/// previous one (within `jitter_m`, standstill jitter) adds nothing: the car drove no loop.
std::vector<RoutePiece> routeThrough(const maps::RoadNetwork& net,
                                     const std::vector<RoutePoint>& points, double jitter_m,
                                     double max_gap_m);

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
