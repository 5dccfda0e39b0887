// The road-network API and routing on hand-drawn grids (metres).
#include <gtest/gtest.h>

#include <cmath>

#include "grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/maps/router.hpp"

namespace nav::maps {
namespace {
using test::edgeOf;
using test::GridDrawer;

/// The edge driving `way` from OSM node `from`; throws (failing the test) if there is none.
EdgeIndex edge(const RoadNetwork& net, std::int64_t way, std::int64_t from) {
  const auto e = edgeOf(net, way, from);
  if (!e)
    throw std::logic_error("no edge of way " + std::to_string(way) + " from node " +
                           std::to_string(from));
  return *e;
}

// A 3x3 grid, 100 m spacing:   7 - 8 - 9
//                              |   |   |
//                              4 - 5 - 6
//                              |   |   |
//                              1 - 2 - 3
GridDrawer grid3() {
  GridDrawer g;
  int id = 1;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) g.node(id++, 100.0 * c, 100.0 * r);
  }
  std::int64_t way = 100;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 2; ++c) g.road(way++, {3 * r + c + 1, 3 * r + c + 2});
  }
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 2; ++r) g.road(way++, {3 * r + c + 1, 3 * r + c + 4});
  }
  return g;
}
}  // namespace

TEST(RoadNetwork, GivenAGridWhenBuiltThenEveryTwoWayRoadHasTwoEdgesAndNodesAreIntersections) {
  const MemoryRoadNetwork net = grid3().build();
  EXPECT_EQ(net.roadCount(), 12u);
  EXPECT_EQ(net.edgeCount(), 24u);
  EXPECT_EQ(net.nodeCount(), 9u);
  const EdgeIndex e = edge(net, 100, 1);
  EXPECT_NEAR(net.edge(e).length_m, 100.0, 0.01);
  EXPECT_TRUE(net.edge(e).has_reverse);
  EXPECT_EQ(net.osmNodes(net.edge(e).reverse).front().value(), 2);
}

TEST(RoadNetwork, GivenAPointBesideARoadWhenProjectedThenOffsetCrossTrackAndBearingAreRight) {
  const MemoryRoadNetwork net = grid3().build();
  // 30 m along road 1->2 (heading east), 4 m south of it: right of the direction of travel.
  const EastNorth n1 = net.geometry(edge(net, 100, 1))[0];
  const EastNorth p{n1.east_m + 30.0, n1.north_m - 4.0};
  const EdgeProjection east = projectOntoEdge(net, edge(net, 100, 1), p);
  EXPECT_NEAR(east.offset_m, 30.0, 0.01);
  EXPECT_NEAR(east.cross_track_m, 4.0, 0.01);
  EXPECT_NEAR(radToDeg(east.bearing_rad), 90.0, 0.01);
  const EdgeProjection west = projectOntoEdge(net, edge(net, 100, 2), p);
  EXPECT_NEAR(west.offset_m, 70.0, 0.01);
  EXPECT_NEAR(west.cross_track_m, -4.0, 0.01);
  EXPECT_NEAR(wrap180Deg(radToDeg(west.bearing_rad)), -90.0, 0.01);
  const EdgeProjection along = pointAlongEdge(net, edge(net, 100, 1), 25.0);
  EXPECT_NEAR(along.snapped.east_m - n1.east_m, 25.0, 0.01);
}

TEST(RoadNetwork, GivenARadiusWhenSearchingNearestEdgesThenOnlyRoadsWithinItAreReturned) {
  const MemoryRoadNetwork net = grid3().build();
  const EastNorth n1 = net.geometry(edge(net, 100, 1))[0];
  std::vector<EdgeProjection> found;
  // 50 m east, 10 m north of node 1: road 1-2 is 10 m away, 4-5 90 m, 1-4 and 2-5 50 m.
  net.nearestEdges({n1.east_m + 50.0, n1.north_m + 10.0}, 20.0, found);
  ASSERT_EQ(found.size(), 2u);  // both directions of road 1-2
  for (const auto& c : found) {
    EXPECT_EQ(net.edge(c.edge).way_id.value(), 100);
    EXPECT_NEAR(c.distance_m, 10.0, 0.01);
  }
  // Within 50.5 m: also 1-4 and 2-5 (50 m); 2-3 (51 m) is out.
  net.nearestEdges({n1.east_m + 50.0, n1.north_m + 10.0}, 50.5, found);
  EXPECT_EQ(found.size(), 6u);
}

TEST(Router, GivenTwoPointsOnTheGridWhenRoutedThenShortestDistanceAndEdges) {
  const MemoryRoadNetwork net = grid3().build();
  Router router(net);
  RouteResult r;
  // Ways: rows 100-105 (1-2, 2-3, 4-5, 5-6, 7-8, 8-9), columns 106-111 (1-4, 4-7, 2-5, 5-8,
  // 3-6, 6-9). From 10 m along 1->2 to 20 m along 6->9: 90 + 100 + 100 + 20 = 310 m.
  ASSERT_TRUE(router.route({edge(net, 100, 1), 10.0}, {edge(net, 111, 6), 20.0}, {1000.0}, r));
  EXPECT_NEAR(r.distance_m, 310.0, 0.05);
  EXPECT_EQ(r.edges.size(), 4u);
  EXPECT_EQ(r.edges.front(), edge(net, 100, 1));
  EXPECT_EQ(r.edges.back(), edge(net, 111, 6));
}

TEST(Router, GivenADistanceBoundWhenTheTargetIsFartherThenNoRoute) {
  const MemoryRoadNetwork net = grid3().build();
  Router router(net);
  RouteResult r;
  EXPECT_FALSE(router.route({edge(net, 100, 1), 10.0}, {edge(net, 111, 6), 20.0}, {300.0}, r));
  EXPECT_TRUE(router.route({edge(net, 100, 1), 10.0}, {edge(net, 111, 6), 20.0}, {311.0}, r));
  // Bounded work: a 150 m bound settles only the edges near the source.
  router.route({edge(net, 100, 1), 10.0}, {edge(net, 111, 6), 20.0}, {150.0}, r);
  EXPECT_LT(router.lastSettled(), 8u);
}

TEST(Router, GivenAOneWayStreetWhenRoutingAgainstItThenTheDetourIsTaken) {
  GridDrawer g = grid3();
  // Make 2->5 one-way northbound: from 5 to 2 the car goes round.
  GridDrawer h;
  int id = 1;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) h.node(id++, 100.0 * c, 100.0 * r);
  }
  for (const auto& road : g.data().roads) {
    std::vector<std::int64_t> ids;
    for (auto n : road.node_ids) ids.push_back(n.value());
    const bool oneway = road.node_ids.front().value() == 2 && road.node_ids.back().value() == 5;
    h.road(road.way_id.value(), {ids[0], ids[1]}, oneway ? Oneway::kForward : Oneway::kBoth);
  }
  const MemoryRoadNetwork net = h.build();
  EXPECT_FALSE(edgeOf(net, 108, 5).has_value());  // 5->2 does not exist
  EXPECT_TRUE(edgeOf(net, 108, 2).has_value());
  Router router(net);
  RouteResult r;
  // From node 5 (the end of 4->5) to node 2 (the end of 3->2): 5->2 is forbidden and a U-turn
  // at 5 too, so 5-6-3-2 = 300 m.
  ASSERT_TRUE(router.route({edge(net, 102, 4), 100.0}, {edge(net, 101, 3), 100.0}, {2000.0}, r));
  EXPECT_NEAR(r.distance_m, 300.0, 0.05);
}

TEST(Router, GivenATwoWayRoadWhenTheTargetIsBehindThenNoUTurnMidBlockButAtADeadEnd) {
  GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 100, 0);
  g.node(3, 200, 0);
  g.road(10, {1, 2});
  g.road(11, {2, 3});  // 3 is a dead end
  const MemoryRoadNetwork net = g.build();
  Router router(net);
  RouteResult r;
  // From 50 m along 1->2 to 20 m along 2->1: no U-turn at node 2 (it has a way on), so the
  // car drives to the dead end 3, turns there, and comes back: 50 + 100 + 100 + 20 = 270 m,
  // and the room to turn (RouteOptions::dead_end_uturn_m).
  RouteOptions options{1000.0};
  ASSERT_TRUE(router.route({edge(net, 10, 1), 50.0}, {edge(net, 10, 2), 20.0}, options, r));
  EXPECT_NEAR(r.distance_m, 270.0 + options.dead_end_uturn_m, 0.05);
  EXPECT_EQ(r.edges.size(), 4u);
  options.dead_end_uturn_m = 0.0;
  ASSERT_TRUE(router.route({edge(net, 10, 1), 50.0}, {edge(net, 10, 2), 20.0}, options, r));
  EXPECT_NEAR(r.distance_m, 270.0, 0.05);
}

TEST(Router, GivenTurnRestrictionsWhenRoutingThenTheyAreHonoured) {
  // No left turn from way 100 (1->2) onto way 108 (2->5). To 50 m along 5->6 the car would
  // drive 1-2-5 (250 m); instead 1-2-3-6-9-8-5 and on: 600 + 50 = 650 m.
  GridDrawer g = grid3();
  g.restriction(100, 2, 108, false);
  const MemoryRoadNetwork net = g.build();
  EXPECT_EQ(net.restrictionCount(), 1u);
  Router router(net);
  RouteResult r;
  ASSERT_TRUE(router.route({edge(net, 100, 1), 0.0}, {edge(net, 103, 5), 50.0}, {2000.0}, r));
  EXPECT_NEAR(r.distance_m, 650.0, 0.1);
  for (EdgeIndex e : r.edges) EXPECT_NE(e, edge(net, 108, 2));
  const MemoryRoadNetwork free_net = grid3().build();
  Router free_router(free_net);
  ASSERT_TRUE(free_router.route({edge(free_net, 100, 1), 0.0}, {edge(free_net, 103, 5), 50.0},
                                {2000.0}, r));
  EXPECT_NEAR(r.distance_m, 250.0, 0.1);
  // "Only straight on" from way 100 at node 2: only way 101 may follow.
  GridDrawer h = grid3();
  h.restriction(100, 2, 101, true);
  const MemoryRoadNetwork net2 = h.build();
  EXPECT_FALSE(net2.turnAllowed(edge(net2, 100, 1), edge(net2, 108, 2)));
  EXPECT_TRUE(net2.turnAllowed(edge(net2, 100, 1), edge(net2, 101, 2)));
}

}  // namespace nav::maps
