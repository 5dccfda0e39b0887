// The matcher on hand-drawn roads (metres) and on the real traces in tests/data.
#include "nav/mapmatch/matcher.hpp"

#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/route_eval.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/osm_import.hpp"
#include "run_command.hpp"
#include "trace_observations.hpp"

namespace nav::mapmatch {
namespace {
using test::dataPath;
using test::GridDrawer;
using test::observationsOf;

}  // namespace

// Two parallel one-way carriageways 12 m apart, eastbound north, westbound south, joined at
// their ends. Fixes in the middle, noisy across both: the course decides.
TEST(Matcher, GivenTwoCarriagewaysWhenTheCourseIsKnownThenTheRightOneIsMatched) {
  GridDrawer g;
  g.node(1, 0, 6);
  g.node(2, 500, 6);
  g.node(3, 500, -6);
  g.node(4, 0, -6);
  g.road(10, {1, 2}, maps::Oneway::kForward, maps::RoadClass::kMotorway);  // eastbound, north
  g.road(11, {3, 4}, maps::Oneway::kForward, maps::RoadClass::kMotorway);  // westbound, south
  g.road(12, {2, 3});
  g.road(13, {4, 1});
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth origin = net.geometry(*test::edgeOf(net, 10, 1))[0];
  std::vector<Observation> obs;
  // Driving west, fixes drifting 2 m north of the centre line (nearer the eastbound road).
  for (int i = 0; i < 20; ++i) {
    Observation o;
    o.time_s = i;
    o.position = {origin.east_m + 450.0 - 20.0 * i, origin.north_m - 6.0 + 8.0};
    o.sigma_m = 5.0;
    o.heading_rad = degToRad(270.0);
    obs.push_back(o);
  }
  const MatchResult r = matchTrace(net, obs);
  for (const MatchedEpoch& m : r.epochs) {
    ASSERT_TRUE(m.matched);
    EXPECT_EQ(net.edge(m.edge).way_id.value(), 11);
  }
  EXPECT_EQ(r.pieces.size(), 1u);
}

TEST(Matcher, GivenOneFixFarFromEveryRoadWhenMatchedThenItIsSkippedAndThePieceGoesOn) {
  GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 1000, 0);
  g.road(10, {1, 2});
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o0 = net.geometry(*test::edgeOf(net, 10, 1))[0];
  std::vector<Observation> obs;
  for (int i = 0; i < 30; ++i) {
    Observation o;
    o.time_s = i;
    o.position = {o0.east_m + 10.0 + 15.0 * i, o0.north_m + (i == 12 ? 300.0 : 1.0)};
    obs.push_back(o);
  }
  const MatchResult r = matchTrace(net, obs);
  EXPECT_EQ(r.unmatched, 1u);
  EXPECT_FALSE(r.epochs[12].matched);
  EXPECT_EQ(r.pieces.size(), 1u);
  EXPECT_EQ(r.breaks, 0u);
  EXPECT_TRUE(r.epochs[29].matched);
}

TEST(Matcher, GivenAStandingCarWithJitterOnAOneWayRoadWhenMatchedThenNoLoopIsAddedToTheRoute) {
  GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 200, 0);
  g.node(3, 200, 200);
  g.node(4, 0, 200);
  g.road(10, {1, 2}, maps::Oneway::kForward);
  g.road(11, {2, 3}, maps::Oneway::kForward);
  g.road(12, {3, 4}, maps::Oneway::kForward);
  g.road(13, {4, 1}, maps::Oneway::kForward);
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o0 = net.geometry(*test::edgeOf(net, 10, 1))[0];
  std::vector<Observation> obs;
  for (int i = 0; i < 40; ++i) {
    Observation o;
    o.time_s = i;
    // Stopped at x = 100 m, jittering +-3 m along the road (backwards half the time).
    o.position = {o0.east_m + 100.0 + ((i % 2) ? 3.0 : -3.0), o0.north_m + 1.0};
    obs.push_back(o);
  }
  const MatchResult r = matchTrace(net, obs);
  ASSERT_EQ(r.pieces.size(), 1u);
  EXPECT_EQ(r.breaks, 0u);
  EXPECT_EQ(r.pieces[0].edges.size(), 1u);  // never round the block
  const auto nodes = routeNodes(net, r.pieces);
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_EQ(nodes[0].node.value(), 1);
  EXPECT_EQ(nodes[1].node.value(), 2);
}

// OSRM's "dirty by distance" case: one two-way street a q b c d, both ends dead ends, nodes
// 8 m apart with q halfway between a and b; fixes at a, b, c, b, d one second apart. The fix
// back at b is standstill jitter (8 m behind, within its error), not two U-turns at the ends.
TEST(Matcher, GivenJitterBackwardsOnATwoWayDeadEndWhenMatchedThenTheRouteIsTheStreetOnce) {
  GridDrawer g;
  g.node(1, 0, 0);   // a
  g.node(2, 4, 0);   // q
  g.node(3, 8, 0);   // b
  g.node(4, 16, 0);  // c
  g.node(5, 24, 0);  // d
  g.road(10, {1, 2, 3, 4, 5});
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o0 = net.geometry(*test::edgeOf(net, 10, 1))[0];
  std::vector<Observation> obs;
  const double xs[] = {0, 8, 16, 8, 24};
  for (int i = 0; i < 5; ++i) {
    Observation o;
    o.time_s = i;
    o.position = {o0.east_m + xs[i], o0.north_m};
    obs.push_back(o);
  }
  const MatchResult r = matchTrace(net, obs);
  ASSERT_EQ(r.pieces.size(), 1u);
  const auto nodes = routeNodes(net, r.pieces);
  std::string path;
  for (const auto& n : nodes) path += std::to_string(n.node.value());
  EXPECT_EQ(path, "12345") << "a q b c d, no U-turn";
}

TEST(Matcher, GivenTwelveParallelRoadsWhenTheFixesAreFarApartInTimeThenMoreOfThemAreCandidates) {
  // GIVEN twelve one-way streets side by side, 2 m apart, all within the search radius
  GridDrawer g;
  for (int k = 0; k < 12; ++k) {
    g.node(100 + k, 0, 2.0 * k);
    g.node(200 + k, 400, 2.0 * k);
    g.road(10 + k, {100 + k, 200 + k}, maps::Oneway::kForward);
  }
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o0 = net.geometry(*test::edgeOf(net, 10, 100))[0];
  const auto trace = [&](double gap_s) {
    std::vector<Observation> obs(2);
    obs[0].time_s = 0.0;
    obs[0].position = {o0.east_m + 50.0, o0.north_m + 11.0};
    obs[1].time_s = gap_s;
    obs[1].position = {o0.east_m + 60.0, o0.north_m + 11.0};
    return obs;
  };
  // WHEN the second fix comes 1 s, then 41 s after the first
  const MatchResult close = matchTrace(net, trace(1.0));
  const MatchResult sparse = matchTrace(net, trace(41.0));
  // THEN 8 roads (and the off-road state) at 1 s, 8 + 40 / 10 = 12 roads at 41 s
  EXPECT_EQ(close.epochs[1].candidates, 9u);
  EXPECT_EQ(sparse.epochs[1].candidates, 13u);
}

namespace {

/// A hairpin: up a street 400 m north, 100 m east, and 400 m back south; nothing joins its two
/// legs at the bottom.
maps::MemoryRoadNetwork hairpin() {
  GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 0, 400);
  g.node(3, 100, 400);
  g.node(4, 100, 0);
  g.road(10, {1, 2});
  g.road(11, {2, 3});
  g.road(12, {3, 4});
  return g.build();
}

std::vector<Observation> fixesAt(const maps::MemoryRoadNetwork& net,
                                 std::initializer_list<std::array<double, 3>> tne) {
  const EastNorth o = net.geometry(*test::edgeOf(net, 10, 1))[0];
  std::vector<Observation> obs;
  for (const auto& [t, e, n] : tne) {
    Observation x;
    x.time_s = t;
    x.position = {o.east_m + e, o.north_m + n};
    obs.push_back(x);
  }
  return obs;
}

}  // namespace

TEST(Matcher,
     GivenSparseFixesRoundAHairpinWhenMatchedThenTheLoopIsRoutedNotBrokenOrTakenForASpike) {
  const maps::MemoryRoadNetwork net = hairpin();
  // GIVEN a fix on each leg, 60 s apart: 100 m apart in a straight line, 900 m by road
  const MatchResult legs = matchTrace(net, fixesAt(net, {{0, 1, 20}, {60, 99, 20}}));
  // THEN one piece (the straight line does not bound a route over a long gap; the time does)
  EXPECT_EQ(legs.breaks, 0u);
  ASSERT_EQ(legs.pieces.size(), 1u);
  EXPECT_EQ(legs.pieces[0].edges.size(), 3u);
  // GIVEN one more fix at the top, 60 s from each: 200 m off its neighbours' midpoint
  const MatchResult top =
      matchTrace(net, fixesAt(net, {{0, 1, 200}, {60, 50, 399}, {120, 99, 200}}));
  // THEN it is matched, not left out as a multipath spike
  EXPECT_EQ(top.spikes, 0u);
  EXPECT_TRUE(top.epochs[1].matched);
  // WHEN the same three fixes come a second apart, the middle one is a spike (no car does that)
  const MatchResult quick =
      matchTrace(net, fixesAt(net, {{0, 1, 200}, {1, 50, 399}, {2, 99, 200}}));
  EXPECT_EQ(quick.spikes, 1u);
}

TEST(Matcher, GivenATimeGapWhenTheCarDroveOnThenTheGapIsBridgedByRouting) {
  GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 400, 0);
  g.node(3, 400, 400);
  g.road(10, {1, 2});
  g.road(11, {2, 3});
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o0 = net.geometry(*test::edgeOf(net, 10, 1))[0];
  std::vector<Observation> obs;
  auto add = [&](double t, double e, double n) {
    Observation o;
    o.time_s = t;
    o.position = {o0.east_m + e, o0.north_m + n};
    obs.push_back(o);
  };
  add(0, 50, 1);
  add(1, 60, 1);
  add(40, 401, 300);  // 40 s later, round the corner
  add(41, 401, 310);
  const MatchResult r = matchTrace(net, obs);
  ASSERT_EQ(r.pieces.size(), 1u);
  EXPECT_EQ(r.pieces[0].edges.size(), 2u);
  const auto nodes = routeNodes(net, r.pieces);
  ASSERT_EQ(nodes.size(), 3u);
  EXPECT_EQ(nodes.back().node.value(), 3);
}

// A GPS jump on a dense grid: a search over the whole distance bound from every candidate, unless
// the link's work budget ends it. GIVEN a 10 x 10 grid of 100-m blocks and fixes 1 s apart that
// jump 600 m along a street, WHEN matched with a budget of 20 settled edges a second THEN the jump
// is a break counted as over budget; with no budget the search links it (the whole bound searched).
TEST(Matcher, GivenAGpsJumpWhenTheLinkRunsOutOfItsWorkBudgetThenItBreaksInsteadOfSearching) {
  GridDrawer g;
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) g.node(100 * r + c + 1, 100.0 * c, 100.0 * r);
  }
  std::int64_t way = 1000;
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) {
      const std::int64_t n = 100 * r + c + 1;
      if (c < 9) g.road(way++, {n, n + 1});
      if (r < 9) g.road(way++, {n, n + 100});
    }
  }
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o0 = net.geometry(*test::edgeOf(net, 1000, 1))[0];
  std::vector<Observation> obs;
  for (const auto& [t, e, n] : std::vector<std::array<double, 3>>{
           {0, 20, 1}, {1, 35, 1}, {2, 50, 1}, {3, 650, 1}, {4, 665, 1}}) {
    Observation o;
    o.time_s = t;
    o.position = {o0.east_m + e, o0.north_m + n};
    obs.push_back(o);
  }
  // The budget on its own: without the speed rule that ends a piece at a jump no car can
  // drive (TransitionConfig::max_jump_speed_mps, tests/mapmatch/stop_and_jump_test.cpp) the
  // 600-m jump in a second is searched for.
  MatchConfig tight;
  tight.transition.max_jump_speed_mps = 0.0;
  tight.transition.max_settled_per_s = 20.0;
  const MatchResult cut = matchTrace(net, obs, tight);
  EXPECT_EQ(cut.over_budget, 1u);
  EXPECT_EQ(cut.breaks, 1u);
  EXPECT_EQ(cut.pieces.size(), 2u);
  MatchConfig unbounded;
  unbounded.transition.max_jump_speed_mps = 0.0;
  unbounded.transition.max_settled_per_s = 0.0;
  const MatchResult searched = matchTrace(net, obs, unbounded);
  EXPECT_EQ(searched.over_budget, 0u);
  EXPECT_EQ(searched.breaks, 0u);
  // the default budget (4,000 a second) is far above what this grid needs; by default the jump
  // ends the piece before any search
  const MatchResult by_default = matchTrace(net, obs);
  EXPECT_EQ(by_default.over_budget, 0u);
  EXPECT_EQ(by_default.breaks, 1u);
}

namespace {

/// A real extract imported as the importer does it.
maps::RoadNetworkData importExtract(const std::string& name) {
  maps::OsmImportStats stats;
  return maps::importOsm(dataPath(name), {}, stats);
}

}  // namespace

TEST(MatcherKubicka,
     GivenTheRealKubickaDriveWhenMatchedAt1sEvery10thAndEvery30thThenRouteAccuracyMeetsTheBars) {
  const maps::RoadNetworkData data = importExtract("kubicka/derived_00000000.osm.pbf");
  const maps::MemoryRoadNetwork net(data);
  const gps::GpsTrace trace = gps::readGpsTrace(dataPath("kubicka/00000000.gpx"));
  const auto truth = readTruthRouteCsv(dataPath("kubicka/gt_route_nodes.csv"));
  const struct {
    std::size_t every;
    double bar;
  } cases[] = {{1, 0.998}, {10, 0.998}, {30, 0.96}};
  for (const auto& c : cases) {
    const MatchResult res = matchTrace(net, observationsOf(trace, net, c.every));
    const RouteScore score =
        scoreRouteOnMap(data, truth, routeSegments(routeNodes(net, res.pieces)));
    std::printf("[kubicka every %zu] route accuracy %.4f (bar %.3f), mismatch %.4f\n", c.every,
                score.accuracy(), c.bar, score.mismatch());
    EXPECT_GE(score.accuracy(), c.bar) << "every " << c.every;
  }
}

// Streaming offline matching (issue 16): the decoder's window, not the trace, holds candidates.
TEST(MatcherKubicka, GivenThe1500FixDriveWhenMatchedThenCandidatesAreHeldForAFewDozenEpochsOnly) {
  const maps::RoadNetworkData data = importExtract("kubicka/derived_00000000.osm.pbf");
  const maps::MemoryRoadNetwork net(data);
  const gps::GpsTrace trace = gps::readGpsTrace(dataPath("kubicka/00000000.gpx"));
  const MatchResult res = matchTrace(net, observationsOf(trace, net));
  ASSERT_GE(res.epochs.size(), 1500u);
  std::printf("[kubicka] %zu fixes, candidates held for at most %zu epochs at once\n",
              res.epochs.size(), res.window_peak_epochs);
  EXPECT_GT(res.window_peak_epochs, 32u);  // decisions are checked every 32 epochs
  EXPECT_LT(res.window_peak_epochs, 150u);
}

TEST(MatcherGraphHopper, GivenTheNoviSadTraceWhenMatchedThenItsThreeStreetsComeInOrder) {
  const maps::RoadNetworkData data = importExtract("graphhopper/issue-70.osm.gz");
  const maps::MemoryRoadNetwork net(data);
  const gps::GpsTrace trace = gps::readGpsTrace(dataPath("graphhopper/issue-70.gpx"));
  const MatchResult res = matchTrace(net, observationsOf(trace, net));
  // Street names of the matched ways, in order.
  std::map<std::int64_t, std::string> name_of;
  for (const auto& r : data.roads) name_of[r.way_id.value()] = r.name;
  std::vector<std::string> seq;
  for (const MatchedEpoch& m : res.epochs) {
    if (!m.matched) continue;
    const std::string& n = name_of[net.edge(m.edge).way_id.value()];
    if (seq.empty() || seq.back() != n) seq.push_back(n);
  }
  const std::vector<std::string> want = {"Милана Видака", "Бранка Радичевића", "Здравка Челара"};
  EXPECT_EQ(seq, want);
}

TEST(MatcherGraphHopper, GivenTheIssue147TraceWhenMatchedThenEveryFixIsOnInterstate90) {
  const maps::RoadNetworkData data = importExtract("graphhopper/bellevue.osm.gz");
  const maps::MemoryRoadNetwork net(data);
  const gps::GpsTrace trace = gps::readGpsTrace(dataPath("graphhopper/issue-147.gpx"));
  const MatchResult res = matchTrace(net, observationsOf(trace, net));
  ASSERT_EQ(res.epochs.size(), 4u);
  EXPECT_EQ(res.pieces.size(), 1u);
  for (const MatchedEpoch& m : res.epochs) {
    ASSERT_TRUE(m.matched);
    EXPECT_EQ(data.roads[net.edge(m.edge).road].name, "I 90");
  }
  // Every edge of the route too.
  for (const RoutePiece& p : res.pieces) {
    for (EdgeIndex e : p.edges) EXPECT_EQ(data.roads[net.edge(e).road].name, "I 90");
  }
}

}  // namespace nav::mapmatch
