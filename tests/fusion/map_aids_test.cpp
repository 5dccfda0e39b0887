// The map's feedback aids on their own, on a hand-drawn road in metres: each proposes a
// measurement from one matcher epoch, or nothing, and never applies it itself.
#include <gtest/gtest.h>

#include <cmath>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/fusion/across_road_aid.hpp"
#include "nav/fusion/curve_heading_aid.hpp"
#include "nav/fusion/map_epoch.hpp"
#include "nav/fusion/road_heading_aid.hpp"

namespace nav::fusion {
namespace {

/// The proposal of a decision to fuse (none for any other decision).
template <int M>
std::optional<Proposal<M>> proposalOf(const AidDecision<M>& d) {
  if (d.action != AidAction::kFuse) return std::nullopt;
  return d.proposal;  // set for a decision to fuse
}

/// A two-way road due north, 500 m, and a quarter circle of radius 100 m turning east after it.
maps::MemoryRoadNetwork roadAndBend() {
  test::GridDrawer g;
  g.node(1, 0.0, 0.0);
  g.node(2, 0.0, 500.0);
  for (int k = 1; k <= 18; ++k) {
    const double a = degToRad(5.0 * k);
    g.node(100 + k, 100.0 - 100.0 * std::cos(a), 500.0 + 100.0 * std::sin(a));
  }
  g.road(10, {1, 2});
  std::vector<std::int64_t> bend{2};
  for (int k = 1; k <= 18; ++k) bend.push_back(100 + k);
  g.roadFromList(11, bend);
  return g.build();
}

/// A confident epoch on `edge` at `offset_m`, GPS quiet.
MapEpoch epochAt(const maps::RoadNetwork& net, EdgeIndex edge, double offset_m) {
  MapEpoch ep;
  ep.net = &net;
  const maps::EdgeProjection p = maps::pointAlongEdge(net, edge, offset_m);
  ep.match.matched = true;
  ep.match.edge = edge;
  ep.match.offset_m = offset_m;
  ep.match.snapped = p.snapped;
  ep.match.bearing_rad = p.bearing_rad;
  ep.match.confidence = 0.99;
  ep.match.ambiguous = false;
  ep.gps_quiet = true;
  return ep;
}

NavFilter filterAt(double east_m, double north_m, double heading_deg) {
  NavFilter f;
  f.startHeading(degToRad(heading_deg), std::pow(degToRad(2.0), 2));
  f.startPosition(east_m, north_m, 5.0);
  return f;
}

}  // namespace

TEST(AcrossRoadAid, GivenACarThreeMetresRightOfItsLaneWhenProposedThenAnInnovationOfMinusThree) {
  const auto net = roadAndBend();
  const EdgeIndex north = test::forwardEdgeOf(net, 10);
  const MapEpoch ep = epochAt(net, north, 200.0);
  // The lane is 1.75 m right (east) of the centreline; the car is at 4.75 m east.
  const EastNorth at = ep.match.snapped;
  const NavFilter f = filterAt(at.east_m + 4.75, at.north_m, 0.0);
  AcrossRoadAid aid({});
  const auto p = proposalOf(aid.propose(ep, f));
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->measurement.innovation(0), -3.0, 1e-6);
  EXPECT_NEAR(p->measurement.H(0, kEast), 1.0, 1e-4);  // across a road running north: east
  EXPECT_NEAR(p->measurement.H(0, kNorth), 0.0, 1e-4);
  // With GPS fixes coming it stays quiet (GPS is the better reference), and a heading at odds
  // with the road (the match is suspect) holds it back.
  MapEpoch gps = ep;
  gps.gps_quiet = false;
  EXPECT_FALSE(proposalOf(aid.propose(gps, f)).has_value());
  EXPECT_FALSE(proposalOf(aid.propose(ep, filterAt(at.east_m, at.north_m, 40.0))).has_value());
  EXPECT_EQ(aid.heldHeadingGap(), 1u);
}

TEST(CurveHeadingAid, GivenACarFollowingABendWhenProposedThenTheTangentWithTheBendsCurvature) {
  const auto net = roadAndBend();
  const EdgeIndex bend = test::forwardEdgeOf(net, 11);
  MapEpoch ep = epochAt(net, bend, 80.0);
  ep.epoch_distance_m = 10.0;
  ep.epoch_turn_known = true;
  ep.epoch_turn_rad = 10.0 / 100.0;  // the gyro turned as the bend does over 10 m
  // On the circle, 80 m into the bend the tangent has turned 0.8 rad from north; the polyline's
  // segment there is up to half a vertex's 5 deg off it.
  const NavFilter f = filterAt(ep.match.snapped.east_m, ep.match.snapped.north_m, radToDeg(0.8));
  const CurveHeadingAid aid({}, 2.0);
  const auto p = proposalOf(aid.propose(ep, f));
  ASSERT_TRUE(p.has_value());
  // The heading and the along-road position together: dh/dp = -kappa along the road.
  const double kappa = p->measurement.H.block<1, 2>(0, kEast).norm();
  EXPECT_NEAR(kappa, 0.01, 0.001);  // 1 / 100 m
  EXPECT_NEAR(p->measurement.H(0, kTheta), 1.0, 1e-12);
  EXPECT_LT(std::abs(radToDeg(p->measurement.innovation(0))), 0.5);
  // A gyro that did not turn with the road: the car is not on the bend; nothing proposed.
  ep.epoch_turn_rad = 0.0;
  EXPECT_FALSE(proposalOf(aid.propose(ep, f)).has_value());
}

TEST(RoadHeadingAid, GivenAStraightRoadWhenTheCarDrivesItStraightThenTheRoadsBearingIsAHeading) {
  // GIVEN the road due north, 200 m along it, a car heading 3 deg that drove straight
  const auto net = roadAndBend();
  MapEpoch ep = epochAt(net, test::forwardEdgeOf(net, 10), 200.0);
  ep.car_straight = true;
  const NavFilter f = filterAt(ep.match.snapped.east_m, ep.match.snapped.north_m, 3.0);
  RoadHeadingAid aid({});
  // WHEN it proposes THEN the road's bearing, 3 deg left of the filter's heading, on theta alone
  const auto p = proposalOf(aid.propose(ep, f));
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(radToDeg(p->measurement.innovation(0)), -3.0, 1e-3);  // the drawn road: 0.0004 deg
  EXPECT_NEAR(p->measurement.H(0, kTheta), 1.0, 1e-12);
  EXPECT_NEAR(radToDeg(std::sqrt(p->measurement.R(0, 0))), 1.5, 1e-9);  // the map's sd
  // Backing up the road, its bearing turns round (the car points south)
  ep.reverse = true;
  const auto back = proposalOf(
      aid.propose(ep, filterAt(ep.match.snapped.east_m, ep.match.snapped.north_m, 177.0)));
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(radToDeg(back->measurement.innovation(0)), 3.0, 1e-3);
  ep.reverse = false;
  // Not a heading: a car that turned, a point 10 m from the junction, the bend
  MapEpoch turned = ep;
  turned.car_straight = false;
  EXPECT_FALSE(proposalOf(aid.propose(turned, f)).has_value());
  EXPECT_FALSE(
      proposalOf(aid.propose(epochAt(net, test::forwardEdgeOf(net, 10), 10.0), f)).has_value());
  MapEpoch bend = epochAt(net, test::forwardEdgeOf(net, 11), 80.0);
  bend.car_straight = true;
  EXPECT_FALSE(proposalOf(aid.propose(bend, f)).has_value());
}

TEST(RoadHeadingAid,
     GivenThreeRejectionsOnOneSideWhenRecordedThenTheHeadingIsWidenedUnlessVouchedFor) {
  const auto net = roadAndBend();
  MapEpoch ep = epochAt(net, test::forwardEdgeOf(net, 10), 200.0);
  ep.car_straight = true;
  const NavFilter f = filterAt(ep.match.snapped.east_m, ep.match.snapped.north_m, 10.0);
  UpdateResult gated;
  gated.outcome = UpdateOutcome::kRejectedGate;
  RoadHeadingAid aid({});
  const AidDecision<1> offered = aid.propose(ep, f);
  ASSERT_EQ(offered.action, AidAction::kFuse);
  // GIVEN a filter 10 deg off the road, sure of itself: two rejections are not yet enough
  EXPECT_EQ(aid.afterUpdate(gated, ep, f).action, AidAction::kNone);
  EXPECT_EQ(aid.afterUpdate(gated, ep, f).action, AidAction::kNone);
  // WHEN the third comes on the same side THEN widen the heading by the disagreement squared
  // and offer the same road heading again
  const AidDecision<1> widen = aid.afterUpdate(gated, ep, f);
  ASSERT_EQ(widen.action, AidAction::kWiden);
  EXPECT_EQ(widen.widening.kind, Widening::Kind::kState);
  EXPECT_EQ(widen.widening.state, kTheta);
  EXPECT_NEAR(widen.widening.var, std::pow(degToRad(10.0), 2), 1e-5);
  EXPECT_EQ(widen.proposal->measurement.innovation(0), offered.proposal->measurement.innovation(0));
  // A heading another reference vouches for is not widened: the road is the suspect then
  RoadHeadingAid vouched({});
  ep.heading_vouched = true;
  vouched.propose(ep, f);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(vouched.afterUpdate(gated, ep, f).action, AidAction::kNone);
  // A fused road heading ends the run
  ep.heading_vouched = false;
  RoadHeadingAid fused({});
  fused.propose(ep, f);
  UpdateResult ok;
  ok.outcome = UpdateOutcome::kFused;
  fused.afterUpdate(gated, ep, f);
  fused.afterUpdate(gated, ep, f);
  fused.afterUpdate(ok, ep, f);
  EXPECT_EQ(fused.afterUpdate(gated, ep, f).action, AidAction::kNone);
}

}  // namespace nav::fusion
