// JunctionTurnAid (fusion/junction_turn_aid.hpp) on a hand-drawn junction in metres: a car
// drives north on a one-way road and turns right at its end; the aid proposes where the turn
// was half done against the junction's corner, or nothing.
#include "nav/fusion/junction_turn_aid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {

constexpr double kCornerRadiusM = 12.0 / (kPi / 2.0);  // a 90-deg arc of 12 m

/// One-way roads: 10 north from (0,0) to (0,200), 11 east from there to (200,200), 12 west from
/// there to (-200,200).
maps::MemoryRoadNetwork junction() {
  test::GridDrawer g;
  g.node(1, 0.0, 0.0);
  g.node(2, 0.0, 200.0);
  g.node(3, 200.0, 200.0);
  g.node(4, -200.0, 200.0);
  g.road(10, {1, 2}, maps::Oneway::kForward);
  g.road(11, {2, 3}, maps::Oneway::kForward);
  g.road(12, {2, 4}, maps::Oneway::kForward);
  return g.build();
}

/// The car's estimate drives road 10 to its end and turns right onto 11 (or left: -90), 30 m
/// after; the estimate is `behind_m` behind the truth along the first road (an odometer error).
/// Positions in the network's frame (its origin is not the drawing's).
void drive(const maps::RoadNetwork& net, JunctionTurnAid& aid, double turn_deg, double behind_m) {
  const EastNorth start = maps::pointAlongEdge(net, test::forwardEdgeOf(net, 10), 0.0).snapped;
  Eigen::Vector2d p(start.east_m, start.north_m - behind_m);
  double heading = 0.0;
  auto step = [&](double ds, double dtheta) {
    heading += dtheta;
    p += ds * Eigen::Vector2d(std::sin(heading), std::cos(heading));
    aid.addMotion(ds, heading, {p.x(), p.y()});
  };
  for (double s = 0.0; s < 200.0 - kCornerRadiusM; s += 0.1) step(0.1, 0.0);
  for (int i = 0; i < 120; ++i) step(0.1, degToRad(turn_deg) / 120.0);
  for (double s = 0.0; s < 30.0; s += 0.1) step(0.1, 0.0);
}

/// A confident epoch 30 m along `out`, having come in on road 10; GPS quiet.
MapEpoch epochAfter(const maps::RoadNetwork& net, std::int64_t out) {
  MapEpoch ep;
  ep.net = &net;
  ep.match.matched = true;
  ep.match.edge = test::forwardEdgeOf(net, out);
  ep.match.offset_m = 30.0;
  ep.match.confidence = 0.99;
  ep.gps_quiet = true;
  ep.history.note(test::forwardEdgeOf(net, 10));
  ep.history.note(test::forwardEdgeOf(net, out));
  return ep;
}

TEST(JunctionTurnAid, GivenARightTurnWhenMatchedOntoTheRoadToTheRightThenTheCornerCorrectsAlong) {
  const auto net = junction();
  const NavFilter f;
  // GIVEN an estimate 20 m behind the truth as the car turns right at the junction
  JunctionTurnAid aid({}, 0.0, false);
  drive(net, aid, 90.0, 20.0);
  EXPECT_EQ(aid.turnsDetected(), 1u);
  // WHEN the match has turned right too
  aid.onEpoch();
  const AidDecision<2> d = aid.propose(epochAfter(net, 11), f);
  // THEN the half-done turn is moved to the junction's corner: 20 m north (the odometer error)
  // and the corner's own offset from the arc's middle (r (1 - cos 45) each way)
  ASSERT_EQ(d.action, AidAction::kFuse);
  const double in_corner = kCornerRadiusM * (1.0 - std::cos(kPi / 4.0));
  EXPECT_NEAR(d.proposal->measurement.innovation(0), -in_corner, 1.0);
  EXPECT_NEAR(d.proposal->measurement.innovation(1), 20.0 + in_corner, 1.0);
  EXPECT_DOUBLE_EQ(d.proposal->gate_chi2, JunctionTurnConfig{}.gate_chi2);
  EXPECT_NEAR(d.proposal->measurement.R(0, 0), std::pow(JunctionTurnConfig{}.point_sd_m, 2), 1e-12);
  // AND once fused the turn is done with
  UpdateResult fused;
  fused.outcome = UpdateOutcome::kFused;
  aid.afterUpdate(fused);
  EXPECT_EQ(aid.propose(epochAfter(net, 11), f).action, AidAction::kNone);
}

TEST(JunctionTurnAid, GivenARightTurnWhenTheMatchTurnedLeftThenNothingIsProposed) {
  const auto net = junction();
  JunctionTurnAid aid({}, 0.0, false);
  drive(net, aid, 90.0, 0.0);
  EXPECT_EQ(aid.propose(epochAfter(net, 12), NavFilter{}).action, AidAction::kNone);
}

TEST(JunctionTurnAid, GivenATurnWhenNoConfidentMatchComesInTimeThenItIsForgotten) {
  const auto net = junction();
  JunctionTurnAid aid({}, 0.0, false);
  drive(net, aid, 90.0, 0.0);
  for (int i = 0; i <= JunctionTurnConfig{}.wait_epochs; ++i) aid.onEpoch();
  EXPECT_EQ(aid.propose(epochAfter(net, 11), NavFilter{}).action, AidAction::kNone);
}

TEST(JunctionTurnAid, GivenTheAcrossRoadAidOnWhenATurnIsMatchedThenItIsLeftToThatAid) {
  // The across-road aid observes the same along-track error on the road after the turn.
  const auto net = junction();
  JunctionTurnAid aid({}, 0.0, true);
  drive(net, aid, 90.0, 20.0);
  EXPECT_EQ(aid.propose(epochAfter(net, 11), NavFilter{}).action, AidAction::kNone);
  JunctionTurnConfig both;
  both.with_across_road = true;
  JunctionTurnAid with_both(both, 0.0, true);
  drive(net, with_both, 90.0, 20.0);
  EXPECT_EQ(with_both.propose(epochAfter(net, 11), NavFilter{}).action, AidAction::kFuse);
}

TEST(JunctionTurnAid, GivenGpsWhenATurnIsMatchedThenNothingIsProposed) {
  const auto net = junction();
  JunctionTurnAid aid({}, 0.0, false);
  drive(net, aid, 90.0, 20.0);
  MapEpoch ep = epochAfter(net, 11);
  ep.gps_quiet = false;
  EXPECT_EQ(aid.propose(ep, NavFilter{}).action, AidAction::kNone);
}

}  // namespace
}  // namespace nav::fusion
