// Issue 26 on hand-drawn grids in metres: a stop beside a junction is one observation (twenty
// fixes of a standing car do not outvote the route), and a jump the car cannot drive splits the
// match into two pieces instead of leaving fixes on a road "off the road".
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/mapmatch/route_output.hpp"

namespace nav::mapmatch {
namespace {

using test::GridDrawer;

/// A one-way link 1 -> 2 (47 m, north) with roads before and after it, and a one-way loop
/// that starts at node 5, 1 m from the fixes of the stop and 15 m beside the link's middle:
/// 5 -> 6 -> 7 -> 8 -> 2 (28 + 14 + 21 + 55 m), back to the link's end.
///
///        8 ---- 7
///        |      |            (drawing, not to scale)
///   0 -- 1 ===== 2 -- 3
///          5 -- 6
maps::MemoryRoadNetwork stopBesideJunction() {
  GridDrawer g;
  g.node(0, -200.0, 0.0);
  g.node(1, 0.0, 0.0);
  g.node(2, 47.0, 0.0);
  g.node(3, 300.0, 0.0);
  // The loop: from node 5 15 m south of the link's middle, east, then north across, back west
  // to the link's end.
  g.node(5, 23.5, -15.0);
  g.node(6, 51.5, -15.0);
  g.node(7, 65.5, -15.0);
  g.node(8, 65.5, 6.0);
  g.road(20, {0, 1}, maps::Oneway::kForward);
  g.road(10, {1, 2}, maps::Oneway::kForward);
  g.road(30, {2, 3}, maps::Oneway::kForward);
  g.road(40, {1, 5}, maps::Oneway::kForward);           // the loop leaves the link's start...
  g.road(41, {5, 6, 7, 8, 2}, maps::Oneway::kForward);  // ... and comes back at its end
  return g.build();
}

/// The way ids of the route's edges, in order, repeats removed.
std::vector<std::int64_t> waysOf(const maps::RoadNetwork& net, const MatchResult& r) {
  std::vector<std::int64_t> ways;
  for (const RoutePiece& p : r.pieces) {
    for (EdgeIndex e : p.edges) {
      const std::int64_t w = net.edge(e).way_id.value();
      if (ways.empty() || ways.back() != w) ways.push_back(w);
    }
  }
  return ways;
}

/// Fixes every `every_s` seconds of a car driving 0 -> 1 -> 2 -> 3 at 10 m/s, standing 20 s at
/// the link's middle with its fixes 15 m south (1 m from node 5). Speed and course given.
std::vector<Observation> stopTrace(const maps::RoadNetwork& net, double every_s) {
  const EastNorth o = net.geometry(*test::edgeOf(net, 10, 1))[0];  // node 1
  std::vector<Observation> obs;
  auto fix = [&](double t, double east, double north, double speed) {
    Observation f;
    f.time_s = t;
    f.position = {o.east_m + east, o.north_m + north};
    f.sigma_m = 5.0;
    if (speed > 0.0) {
      f.heading_rad = degToRad(90.0);
      f.heading_sd_rad = degToRad(15.0);
    }
    f.speed_mps = speed;
    obs.push_back(f);
  };
  double t = 0.0;
  // Approach: from 150 m before node 1 to the link's middle.
  for (double x = -150.0; x < 23.5; x += 10.0 * every_s, t += every_s) fix(t, x, 1.0, 10.0);
  const double stop_end = t + 20.0;
  for (; t < stop_end; t += every_s) fix(t, 23.5, -14.0, 0.0);
  for (double x = 23.5; x < 250.0; x += 10.0 * every_s, t += every_s) fix(t, x, 1.0, 10.0);
  return obs;
}

TEST(StopBesideJunction, GivenTwentyStandingFixesAtTheLoopsStartWhenMatchedThenTheLinkNotTheLoop) {
  const auto net = stopBesideJunction();
  for (double every_s : {1.0, 10.0, 30.0}) {
    const MatchResult r = matchTrace(net, stopTrace(net, every_s));
    const std::vector<std::int64_t> ways = waysOf(net, r);
    const std::set<std::int64_t> driven(ways.begin(), ways.end());
    EXPECT_TRUE(driven.count(10)) << "every " << every_s << " s: the link is on the route";
    EXPECT_FALSE(driven.count(41)) << "every " << every_s << " s: the loop is not";
    EXPECT_FALSE(driven.count(40)) << "every " << every_s << " s";
  }
}

/// A straight two-way road due east, 3 km.
maps::MemoryRoadNetwork longRoad() {
  GridDrawer g;
  g.node(1, 0.0, 0.0);
  g.node(2, 1500.0, 0.0);
  g.node(3, 3000.0, 0.0);
  g.road(10, {1, 2});
  g.road(11, {2, 3});
  return g.build();
}

Observation onLongRoad(const maps::RoadNetwork& net, double along_m, double t) {
  const EastNorth o = net.geometry(*test::edgeOf(net, 10, 1))[0];
  Observation f;
  f.time_s = t;
  f.position = {o.east_m + along_m, o.north_m + 1.0};
  f.sigma_m = 5.0;
  return f;
}

TEST(ImplausibleJump, GivenFixesThatJump950mInOneSecondWhenMatchedThenTwoPiecesBothOnTheRoad) {
  // OSRM's "speed greater than speed threshold": a, b on the road, c, d 950 m further 1 s later.
  const auto net = longRoad();
  const std::vector<Observation> obs = {onLongRoad(net, 100.0, 0.0), onLongRoad(net, 110.0, 1.0),
                                        onLongRoad(net, 1060.0, 2.0), onLongRoad(net, 1070.0, 3.0)};
  const MatchResult r = matchTrace(net, obs);
  ASSERT_EQ(r.epochs.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(r.epochs[i].matched) << i;  // on a road: never "off the road"
    EXPECT_FALSE(r.epochs[i].offroad) << i;
  }
  ASSERT_EQ(r.pieces.size(), 2u);
  EXPECT_EQ(r.epochs[0].piece, r.epochs[1].piece);
  EXPECT_EQ(r.epochs[2].piece, r.epochs[3].piece);
  EXPECT_NE(r.epochs[1].piece, r.epochs[2].piece);
  EXPECT_EQ(r.unmatched, 0u);
}

TEST(ImplausibleJump, GivenTwoFixes845mApartOneSecondApartWhenMatchedThenTwoPieces) {
  // OSRM's exclude tests with 1-s timestamps: two fixes on one road the car cannot join.
  const auto net = longRoad();
  const MatchResult r = matchTrace(net, {onLongRoad(net, 100.0, 0.0), onLongRoad(net, 945.0, 1.0)});
  ASSERT_EQ(r.epochs.size(), 2u);
  EXPECT_TRUE(r.epochs[0].matched);
  EXPECT_TRUE(r.epochs[1].matched);
  EXPECT_EQ(r.pieces.size(), 2u);
}

}  // namespace
}  // namespace nav::mapmatch
