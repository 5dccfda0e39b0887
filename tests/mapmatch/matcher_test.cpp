// The matcher on hand-drawn roads (metres) and on the real traces in tests/data.
#include "nav/mapmatch/matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "run_command.hpp"

namespace nav::mapmatch {
namespace {
using test::dataPath;
using test::GridDrawer;
using test::navigator;
using test::runCommand;
using test::TempDir;

double routeAccuracy(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex("route accuracy: ([0-9.]+)"))) return -1.0;
  return std::stod(m[1]);
}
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

TEST(MatcherKubicka,
     GivenTheRealKubickaDriveWhenMatchedAt1sEvery10thAndEvery30thThenRouteAccuracyMeetsTheBars) {
  TempDir dir;
  const std::string map = dir.file("kubicka.gpkg");
  ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " +
                       dataPath("kubicka/derived_00000000.osm.pbf") + " --out " + map)
                .exit_code,
            0);
  const struct {
    int every;
    double bar;
  } cases[] = {{1, 0.998}, {10, 0.998}, {30, 0.96}};
  for (const auto& c : cases) {
    const std::string route = dir.file("route" + std::to_string(c.every) + ".csv");
    const auto m = runCommand(navigator() + " match --map " + map + " --gps " +
                              dataPath("kubicka/00000000.gpx") + " --route-out " + route +
                              " --every " + std::to_string(c.every));
    ASSERT_EQ(m.exit_code, 0) << m.output;
    const auto e = runCommand(navigator() + " eval --route " + route + " --gt-route " +
                              dataPath("kubicka/gt_route_nodes.csv") + " --map " + map);
    ASSERT_EQ(e.exit_code, 0) << e.output;
    const double acc = routeAccuracy(e.output);
    std::printf("[kubicka every %d] route accuracy %.4f (bar %.3f)\n", c.every, acc, c.bar);
    EXPECT_GE(acc, c.bar) << e.output;
  }
}

TEST(MatcherGraphHopper, GivenTheNoviSadTraceWhenMatchedThenItsThreeStreetsComeInOrder) {
  TempDir dir;
  const std::string map = dir.file("ns.gpkg");
  ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " +
                       dataPath("graphhopper/issue-70.osm.gz") + " --out " + map)
                .exit_code,
            0);
  const std::string points = dir.file("p.csv");
  ASSERT_EQ(runCommand(navigator() + " match --map " + map + " --gps " +
                       dataPath("graphhopper/issue-70.gpx") + " --route-out " + dir.file("r.csv") +
                       " --out " + points)
                .exit_code,
            0);
  // Street names of the matched ways, in order, from the map itself.
  const auto names =
      runCommand("sqlite3 -separator , " + map + " 'SELECT way_id, name FROM roads'").output;
  std::map<std::string, std::string> name_of;
  std::istringstream in(names);
  for (std::string line; std::getline(in, line);) {
    const auto comma = line.find(',');
    name_of[line.substr(0, comma)] = line.substr(comma + 1);
  }
  std::ifstream p(points);
  std::string line;
  std::getline(p, line);
  std::vector<std::string> seq;
  while (std::getline(p, line)) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (cells.size() < 6 || cells[5].empty()) continue;
    const std::string n = name_of[cells[5]];
    if (seq.empty() || seq.back() != n) seq.push_back(n);
  }
  const std::vector<std::string> want = {"Милана Видака", "Бранка Радичевића", "Здравка Челара"};
  EXPECT_EQ(seq, want);
}

TEST(MatcherGraphHopper, GivenTheIssue147TraceWhenMatchedThenEveryFixIsOnInterstate90) {
  TempDir dir;
  const std::string map = dir.file("bel.gpkg");
  ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " +
                       dataPath("graphhopper/bellevue.osm.gz") + " --out " + map)
                .exit_code,
            0);
  const std::string route = dir.file("r.csv");
  const auto r = runCommand(navigator() + " match --map " + map + " --gps " +
                            dataPath("graphhopper/issue-147.gpx") + " --route-out " + route);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("matched 4 of 4 fixes in 1 pieces"), std::string::npos) << r.output;
  // Every matched segment lies on a road named I 90.
  const auto off =
      runCommand("tail -n +2 " + route + " | cut -d, -f1 | while read n; do sqlite3 " + map +
                 " \"SELECT count(*) FROM roads WHERE name='I 90' AND (','||node_ids||',') LIKE "
                 "'%,'||$n||',%'\"; done | grep -c '^0$'");
  EXPECT_EQ(off.output, "0\n");
}

}  // namespace nav::mapmatch
