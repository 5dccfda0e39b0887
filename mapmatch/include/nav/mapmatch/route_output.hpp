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

/// The node rows of the matched pieces.
std::vector<RouteNode> routeNodes(const maps::RoadNetwork& net,
                                  const std::vector<RoutePiece>& pieces);
/// Writes the header and the rows.
void writeRouteCsv(std::ostream& out, const std::vector<RouteNode>& nodes);

}  // namespace nav::mapmatch
