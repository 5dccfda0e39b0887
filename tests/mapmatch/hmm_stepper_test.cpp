// The HMM step both matchers share (mapmatch/src/hmm.hpp), on a hand-drawn grid in metres:
// which candidates a fix has and in what order, and how two epochs are linked.
#include "../../mapmatch/src/hmm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"

namespace nav::mapmatch::detail {
namespace {

/// Road 10 due north, two-way, 1 km; road 20 parallel 40 m east.
maps::MemoryRoadNetwork parallelRoads() {
  test::GridDrawer g;
  g.node(1, 0.0, 0.0);
  g.node(2, 0.0, 1000.0);
  g.node(3, 40.0, 0.0);
  g.node(4, 40.0, 1000.0);
  g.road(10, {1, 2});
  g.road(20, {3, 4});
  return g.build();
}

/// A fix `east_m` right of road 10 at `north_m` along it (the network's frame), heading north.
Observation fixBeside(const maps::RoadNetwork& net, double east_m, double north_m, double t) {
  const EdgeIndex e = test::forwardEdgeOf(net, 10);
  const EastNorth on = maps::pointAlongEdge(net, e, north_m).snapped;
  Observation o;
  o.time_s = t;
  o.position = {on.east_m + east_m, on.north_m};
  o.sigma_m = 5.0;
  o.heading_rad = 0.0;
  o.heading_sd_rad = degToRad(10.0);
  return o;
}

TEST(HmmStepper, GivenAFixBesideARoadWhenCandidatesAreFoundThenItsRoadFirstAndTheOffRoadStateLast) {
  const auto net = parallelRoads();
  const MatchConfig cfg;
  HmmStepper hmm(net, cfg);
  std::vector<Candidate> c;
  // GIVEN a fix 3 m right of road 10, heading north
  hmm.findCandidates(fixBeside(net, 3.0, 500.0, 0.0), 1.0, c);
  // THEN road 10 northbound is the best candidate, its southbound edge (the heading against
  // it) and road 20 (37 m away) come after, and the off-road state closes the list
  ASSERT_GE(c.size(), 3u);
  EXPECT_EQ(net.edge(c[0].proj.edge).way_id.value(), 10);
  EXPECT_TRUE(net.edge(c[0].proj.edge).forward);
  EXPECT_NEAR(c[0].proj.distance_m, 3.0, 0.5);
  for (std::size_t i = 1; i + 1 < c.size(); ++i) EXPECT_LE(c[i].emission, c[i - 1].emission);
  EXPECT_TRUE(c.back().offroad);
  EXPECT_LT(c.back().emission, c[0].emission);
  EXPECT_LE(c.size(), hmm.maxCandidates());
}

TEST(HmmStepper, GivenAFixFarFromEveryRoadWhenCandidatesAreFoundThenOnlyTheOffRoadState) {
  const auto net = parallelRoads();
  const MatchConfig cfg;
  HmmStepper hmm(net, cfg);
  std::vector<Candidate> c;
  hmm.findCandidates(fixBeside(net, -400.0, 500.0, 0.0), 1.0, c);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].offroad);
}

TEST(HmmStepper, GivenTwoFixesTenMetresApartWhenLinkedThenForwardAlongTheRoadTheCarDrives) {
  const auto net = parallelRoads();
  const MatchConfig cfg;
  HmmStepper hmm(net, cfg);
  const Observation a = fixBeside(net, 2.0, 500.0, 0.0);
  const Observation b = fixBeside(net, 2.0, 510.0, 1.0);
  std::vector<Candidate> prev, cur;
  hmm.findCandidates(a, 1.0, prev);
  HmmStepper::start(prev);
  HmmStepper::normalise(prev);
  // the best score is 0 after normalising, the forward probabilities sum to one
  double best = kNegInf, total = kNegInf;
  for (const Candidate& p : prev) {
    best = std::max(best, p.score);
    total = logSumExp(total, p.forward);
  }
  EXPECT_NEAR(best, 0.0, 1e-12);
  EXPECT_NEAR(total, 0.0, 1e-9);
  // WHEN the next fix is linked with 10 m of odometer and no turn
  hmm.findCandidates(b, 1.0, cur);
  const Link link = hmm.link(a, b, 10.0, true, 0.0, prev, cur);
  // THEN forward, and the best candidate now is road 10 northbound, reached from the same edge
  EXPECT_EQ(link, Link::kForward);
  std::size_t best_i = 0;
  for (std::size_t i = 1; i < cur.size(); ++i) {
    if (cur[i].score > cur[best_i].score) best_i = i;
  }
  const Candidate& top = cur[best_i];
  ASSERT_FALSE(top.offroad);
  EXPECT_EQ(net.edge(top.proj.edge).way_id.value(), 10);
  EXPECT_TRUE(net.edge(top.proj.edge).forward);
  ASSERT_GE(top.back, 0);
  EXPECT_EQ(prev[static_cast<std::size_t>(top.back)].proj.edge, top.proj.edge);
  EXPECT_FALSE(hmm.lastLinkOverBudget());
}

}  // namespace
}  // namespace nav::mapmatch::detail
