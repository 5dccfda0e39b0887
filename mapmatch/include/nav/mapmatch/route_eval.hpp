#pragma once
/// @file route_eval.hpp
/// A matched route scored against a ground-truth route on the map both refer to (Newson &
/// Krumm's route mismatch, and route accuracy): `navigator eval --route` and the tests.

#include <vector>

#include "nav/core/route_score.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/road_network_data.hpp"

namespace nav::mapmatch {

/// The directed node pairs of matched pieces: consecutive nodes of one piece.
std::vector<Segment> routeSegments(const std::vector<RouteNode>& nodes);

/// Scores `matched` against `truth`, each segment weighed by its geodesic length on `map`
/// (a segment the map does not know weighs nothing and is counted unknown).
RouteScore scoreRouteOnMap(const maps::RoadNetworkData& map, const std::vector<Segment>& truth,
                           const std::vector<Segment>& matched);

}  // namespace nav::mapmatch
