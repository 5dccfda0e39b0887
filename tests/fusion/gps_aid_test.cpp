// GpsAid (fusion/gps_aid.hpp) on a few hand-made fixes, in the local frame in metres: what it
// proposes and what it starts, never applying a proposal itself.
#include "nav/fusion/gps_aid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {

gps::FixSigma threeMetres() { return {3.0, gps::SigmaSource::kReceiverAccuracy}; }

TEST(GpsAid, GivenNoPositionWhenAFixComesThenThePositionStartsThereAndNothingIsProposed) {
  GpsAid aid({});
  NavFilter f;
  f.startHeading(0.0, std::pow(degToRad(2.0), 2));
  const GpsAid::PositionStep step = aid.proposePosition(0.0, {10.0, 20.0}, threeMetres(), f);
  EXPECT_EQ(step.status, MeasurementStatus::kInitialized);
  EXPECT_FALSE(step.proposal.has_value());
  ASSERT_TRUE(f.positionKnown());
  EXPECT_NEAR(f.state()(kEast), 10.0, 1e-9);
  EXPECT_NEAR(f.state()(kNorth), 20.0, 1e-9);
}

TEST(GpsAid, GivenAKnownPositionWhenAFixFiveMetresEastComesThenItsInnovationIsFiveMetresEast) {
  GpsAid aid({});
  NavFilter f;
  f.startHeading(0.0, std::pow(degToRad(2.0), 2));
  aid.proposePosition(0.0, {0.0, 0.0}, threeMetres(), f);  // starts the position at 0, 0
  const GpsAid::PositionStep step = aid.proposePosition(1.0, {5.0, 0.0}, threeMetres(), f);
  ASSERT_TRUE(step.proposal.has_value());
  const Measurement<2>& m = step.proposal->measurement;
  EXPECT_NEAR(m.innovation(0), 5.0, 1e-6);
  EXPECT_NEAR(m.innovation(1), 0.0, 1e-6);
  EXPECT_NEAR(m.H(0, kEast), 1.0, 1e-12);
  EXPECT_NEAR(m.H(1, kNorth), 1.0, 1e-12);
  // R is the white part of the fix's error (the correlated part is a state of the filter)
  EXPECT_NEAR(m.R(0, 0), aid.lastWhiteVarianceM2(), 1e-9);
  EXPECT_GT(m.R(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(step.proposal->gate_chi2, GpsConfig{}.gate_chi2);
}

TEST(GpsAid, GivenACourseWhenProposedThenAHeadingAboveItsSpeedAndTurnedRoundInReverse) {
  GpsAid aid({});
  NavFilter f;
  f.startHeading(degToRad(80.0), std::pow(degToRad(2.0), 2));
  // below 5 m/s a course says nothing of the heading
  EXPECT_FALSE(aid.proposeCourse(90.0, 3.0, false, f, HeadingSource::kExternal).proposal);
  const GpsAid::CourseStep fwd = aid.proposeCourse(90.0, 10.0, false, f, HeadingSource::kExternal);
  ASSERT_TRUE(fwd.proposal.has_value());
  EXPECT_NEAR(radToDeg(fwd.proposal->measurement.innovation(0)), 10.0, 1e-6);
  // backing up at 6 m/s on a course of 270: the car points to 90
  const GpsAid::CourseStep back = aid.proposeCourse(270.0, 6.0, true, f, HeadingSource::kExternal);
  ASSERT_TRUE(back.proposal.has_value());
  EXPECT_NEAR(radToDeg(back.proposal->measurement.innovation(0)), 10.0, 1e-6);
  // the slower the car, the wider the course (its sd grows as the speed's sd over the speed)
  EXPECT_GT(back.proposal->measurement.R(0, 0), fwd.proposal->measurement.R(0, 0));
}

TEST(GpsAid, GivenAHeadingOnTheCompassAloneWhenACourseContradictsItThenTheHeadingRestartsThere) {
  // GIVEN a heading of 80 deg +- 2 that only the compass steered, and a course of 90 at 10 m/s
  GpsAid aid({});
  NavFilter f;
  f.startHeading(degToRad(80.0), std::pow(degToRad(2.0), 2));
  const GpsAid::CourseStep step = aid.proposeCourse(90.0, 10.0, false, f, HeadingSource::kCompass);
  // THEN the compass calibration is taken to be wrong: the heading starts again from the course
  EXPECT_TRUE(step.heading_restarted);
  EXPECT_FALSE(step.proposal.has_value());
  EXPECT_NEAR(radToDeg(f.state()(kTheta)), 90.0, 1e-9);
  EXPECT_EQ(aid.counters().heading_resets, 1u);
}

}  // namespace
}  // namespace nav::fusion
