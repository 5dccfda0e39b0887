// The turn detector on paths drawn in metres: a junction turn, a bend, a roundabout.
#include "nav/fusion/turn_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {

/// Drives a path of straight and circular pieces in 0.1 m steps; returns the events.
struct PathDriver {
  TurnDetector detector;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  // east, north
  double heading_rad = 0.0;                     // north
  std::vector<TurnEvent> events;
  std::vector<Eigen::Vector2d> positions;

  void step(double ds, double dtheta) {
    heading_rad += dtheta;
    p += ds * Eigen::Vector2d(std::sin(heading_rad), std::cos(heading_rad));
    positions.push_back(p);
    if (auto ev = detector.add(ds, heading_rad, p, Eigen::Vector2d::Zero())) events.push_back(*ev);
  }
  void straight(double length_m) {
    for (double s = 0.0; s < length_m; s += 0.1) step(0.1, 0.0);
  }
  /// An arc turning by `turn_deg` (positive right) over `length_m`.
  void arc(double turn_deg, double length_m) {
    const int n = static_cast<int>(length_m / 0.1);
    for (int i = 0; i < n; ++i) step(0.1, degToRad(turn_deg) / n);
  }
};

TEST(TurnDetector, GivenAStraightARightAngleTurnAndAStraightWhenDrivenThenOneTurnAtItsMiddle) {
  PathDriver d;
  d.straight(30.0);
  d.arc(90.0, 12.0);  // a junction corner, radius 7.6 m
  const Eigen::Vector2d middle = d.positions[d.positions.size() - 60];
  d.straight(30.0);
  ASSERT_EQ(d.events.size(), 1u);
  const TurnEvent& ev = d.events[0];
  EXPECT_NEAR(radToDeg(ev.turn_rad), 90.0, 1.0);
  EXPECT_NEAR(radToDeg(ev.heading_before_rad), 0.0, 1.0);
  EXPECT_LT((ev.position_at_half - middle).norm(), 1.0);
  EXPECT_GT(ev.distance_since_half_m, 8.0);  // reported once straight again
  EXPECT_LT(ev.distance_since_half_m, 16.0);
}

TEST(TurnDetector, GivenABendOf40DegreesWhenDrivenThenNoTurn) {
  PathDriver d;
  d.straight(30.0);
  d.arc(-40.0, 20.0);
  d.straight(40.0);
  EXPECT_TRUE(d.events.empty());
}

TEST(TurnDetector, GivenALongSweepingCurveWhenDrivenThenNoTurnBecauseItTakesTooLong) {
  PathDriver d;
  d.straight(30.0);
  d.arc(90.0, 120.0);  // a motorway curve: 90 degrees over 120 m
  d.straight(40.0);
  EXPECT_TRUE(d.events.empty());
}

TEST(TurnDetector, GivenTwoLeftTurnsABlockApartWhenDrivenThenTwoTurns) {
  PathDriver d;
  d.straight(30.0);
  d.arc(-90.0, 10.0);
  d.straight(60.0);
  d.arc(-90.0, 10.0);
  d.straight(30.0);
  ASSERT_EQ(d.events.size(), 2u);
  EXPECT_NEAR(radToDeg(d.events[0].turn_rad), -90.0, 1.0);
  EXPECT_NEAR(radToDeg(d.events[1].heading_before_rad), -90.0, 1.0);
}

}  // namespace
}  // namespace nav::fusion
