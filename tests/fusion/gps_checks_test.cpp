// The GPS fixes' own checks on their own: the speed and course against the fixes' motion, and
// the consensus of the fixes against the dead reckoning (a jump and its return, a bad start,
// a receiver's wander), on fixes drawn by hand in metres.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nav/core/local_frame.hpp"
#include "nav/fusion/fix_consensus.hpp"
#include "nav/fusion/gps_motion_check.hpp"
#include "nav/fusion/speed_from_fixes.hpp"

namespace nav::fusion {
namespace {

/// Fixes of a car driving north at `speed_mps` from 56.25 N 54.96 E, one a second.
GpsFix fixNorth(double t_s, double speed_mps, double reported_speed, double reported_course) {
  const LocalFrame frame({56.25, 54.96});
  const LatLon p = frame.reverse({0.0, speed_mps * t_s});
  GpsFix f;
  f.time_s = t_s;
  f.lat_deg = p.lat_deg;
  f.lon_deg = p.lon_deg;
  f.acc_m = 3.0;
  f.speed_mps = reported_speed;
  f.course_deg = reported_course;
  return f;
}

/// Offsets of fixes from a dead-reckoned path (metres), one a second, with a small wander.
std::vector<Eigen::Vector2d> wander(int n, double amplitude_m) {
  std::vector<Eigen::Vector2d> o;
  for (int i = 0; i < n; ++i) {
    o.emplace_back(amplitude_m * std::sin(0.31 * i), amplitude_m * std::cos(0.17 * i));
  }
  return o;
}

struct Votes {
  std::vector<bool> first;  ///< each fix's verdict when it came
  std::vector<FixVerdictSpan> hindsight;
  std::size_t revised = 0;
};

Votes vote(const std::vector<Eigen::Vector2d>& offsets, double sd_m) {
  FixConsensus c;
  Votes v;
  c.setHindsightLog(&v.hindsight);
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    v.first.push_back(c.add(static_cast<double>(i), offsets[i], sd_m, 1.5).trusted);
  }
  c.finish();
  v.revised = c.revisedFixes();
  return v;
}

bool trustedWithHindsight(const Votes& v, double t) {
  for (const FixVerdictSpan& s : v.hindsight) {
    if (s.first_s <= t && t <= s.last_s) return s.trusted;
  }
  ADD_FAILURE() << "no verdict for " << t;
  return false;
}

}  // namespace

TEST(GpsMotionCheck, GivenFixesMovingAt18MpsWhenTheReceiverSaysZeroThenSpeedAndCourseRefused) {
  // GIVEN a receiver whose RMC says 0.00 knots and 0.00 deg (NMEA made from a GPX), and one
  // that says what the car does
  GpsMotionCheck zero, honest;
  GpsMotionCheck::Verdict vz, vh;
  for (int t = 0; t <= 10; ++t) {
    vz = zero.check(fixNorth(t, 18.0, 0.0, 0.0), 3.0);
    vh = honest.check(fixNorth(t, 18.0, 18.2, 0.5), 3.0);
  }
  // THEN the zeros are contradicted by the fixes' motion (18 m/s), the honest ones are not
  EXPECT_TRUE(vz.speed_contradicted);
  EXPECT_TRUE(vz.course_contradicted);
  ASSERT_TRUE(vz.motion_speed_mps.has_value());
  EXPECT_NEAR(*vz.motion_speed_mps, 18.0, 0.01);
  EXPECT_FALSE(vh.speed_contradicted);
  EXPECT_FALSE(vh.course_contradicted);
}

TEST(GpsMotionCheck, GivenASpeedThreeTimesTheMotionOrACourseBackwardsThenEachIsRefused) {
  GpsMotionCheck fast, backwards, parked;
  GpsMotionCheck::Verdict vf, vb, vp;
  for (int t = 0; t <= 10; ++t) {
    vf = fast.check(fixNorth(t, 10.0, 45.0, 0.0), 3.0);
    vb = backwards.check(fixNorth(t, 10.0, 10.0, 180.0), 3.0);
    vp = parked.check(fixNorth(t, 0.0, 0.0, 123.0), 3.0);  // standing: any course
  }
  EXPECT_TRUE(vf.speed_contradicted);
  EXPECT_FALSE(vb.speed_contradicted);
  EXPECT_TRUE(vb.course_contradicted);
  EXPECT_FALSE(vp.speed_contradicted);
  EXPECT_FALSE(vp.course_contradicted);
}

TEST(SpeedFromFixes, GivenZeroSpeedsFromAReceiverThatMovesWhenAskedThenTheFixesMotionStandsIn) {
  SpeedFromFixes s;
  std::optional<double> v;
  for (int t = 0; t <= 10; ++t) v = s.at(fixNorth(t, 18.0, 0.0, 0.0));
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(*v, 18.0, 0.01);
  EXPECT_GE(s.contradicted(), 8u);
}

TEST(FixConsensus, GivenAJumpOf75MFor20SAndItsReturnWhenVotedThenTheJumpAloneIsRefused) {
  // GIVEN 100 s of fixes that wander 2 m about the dead reckoning, 75 m off from 40 to 60 s
  std::vector<Eigen::Vector2d> o = wander(100, 2.0);
  for (int i = 40; i < 60; ++i) o[static_cast<std::size_t>(i)] += Eigen::Vector2d(45.0, 60.0);
  // WHEN the consensus votes fix by fix
  const Votes v = vote(o, 2.0);
  // THEN every jumped fix is refused as it comes (the level before covers more time), every
  // other is trusted, and hindsight agrees: nothing to revise
  for (int i = 0; i < 100; ++i) {
    const bool jumped = i >= 40 && i < 60;
    EXPECT_EQ(v.first[static_cast<std::size_t>(i)], !jumped) << "fix " << i;
    EXPECT_EQ(trustedWithHindsight(v, i), !jumped) << "fix " << i;
  }
}

TEST(FixConsensus, GivenFirstFixes32MOffFor15SWhenVotedThenTheyAreRefusedWithHindsight) {
  // GIVEN a cold start: the first 15 fixes 32 m off, then 45 good ones
  std::vector<Eigen::Vector2d> o = wander(60, 1.0);
  for (int i = 0; i < 15; ++i) o[static_cast<std::size_t>(i)] += Eigen::Vector2d(20.0, 25.0);
  // WHEN the consensus votes fix by fix
  const Votes v = vote(o, 1.0);
  // THEN the good fixes are refused only while they are younger than the bad start (plus the
  // switching margin), trusted from then on; with hindsight the bad start is refused and every
  // good fix trusted
  EXPECT_FALSE(v.first[20]);
  for (int i = 33; i < 60; ++i) EXPECT_TRUE(v.first[static_cast<std::size_t>(i)]) << "fix " << i;
  for (int i = 0; i < 15; ++i) EXPECT_FALSE(trustedWithHindsight(v, i)) << "fix " << i;
  for (int i = 15; i < 60; ++i) EXPECT_TRUE(trustedWithHindsight(v, i)) << "fix " << i;
  EXPECT_GE(v.revised, 15u);
}

TEST(FixConsensus, GivenAReceiverThatStepsAndStaysWithinTwoStepsWhenVotedThenNothingIsRefused) {
  // GIVEN fixes whose fix-to-fix changes reach 6 m (a step is then 12 m), and a one-sided change
  // of 18 m at 50 s that stays: a city receiver's solution moving, not a jump and its return
  std::vector<Eigen::Vector2d> o;
  for (int i = 0; i < 120; ++i) {
    o.emplace_back(3.0 * std::sin(1.7 * i) + (i >= 50 ? 18.0 : 0.0), 3.0 * std::cos(2.3 * i));
  }
  const Votes v = vote(o, 3.0);
  // THEN no fix is refused, as it comes or with hindsight
  for (int i = 0; i < 120; ++i) {
    EXPECT_TRUE(v.first[static_cast<std::size_t>(i)]) << "fix " << i;
    EXPECT_TRUE(trustedWithHindsight(v, i)) << "fix " << i;
  }
}

}  // namespace nav::fusion
