// GpsAid (fusion/gps_aid.hpp) on a few hand-made fixes, in the local frame in metres: what it
// decides (aid_decision.hpp: refuse, start, fuse), never changing the filter itself; the tests
// apply a start as the engine does (NavFilter::start).
#include "nav/fusion/gps_aid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {

gps::FixSigma threeMetres() { return {3.0, gps::SigmaSource::kReceiverAccuracy}; }

/// proposePosition with the receiver's error level handed to the filter, as the engine does.
AidDecision<2> propose(GpsAid& aid, double time_s, const EastNorth& fix, NavFilter& f) {
  double bias_var = 0.0;
  const AidDecision<2> d = aid.proposePosition(time_s, fix, threeMetres(), f, bias_var);
  f.setGpsBiasVariance(bias_var);
  return d;
}

TEST(GpsAid, GivenNoPositionWhenAFixComesThenThePositionStartsThereAndNothingIsProposed) {
  GpsAid aid({});
  NavFilter f;
  f.startHeading(0.0, std::pow(degToRad(2.0), 2));
  const AidDecision<2> d = propose(aid, 0.0, {10.0, 20.0}, f);
  ASSERT_EQ(d.action, AidAction::kStart);
  EXPECT_EQ(d.status, MeasurementStatus::kInitialized);
  EXPECT_FALSE(f.positionKnown());  // the aid only decides
  f.start(*d.start);
  ASSERT_TRUE(f.positionKnown());
  // its error is the white noise and the receiver's correlated error c, less c's part in it
  EXPECT_NEAR(f.covariance()(kEast, kEast), aid.lastWhiteVarianceM2() + f.gpsBiasVariance(), 1e-9);
  EXPECT_NEAR(f.covariance()(kEast, kGpsBiasEast), -f.gpsBiasVariance(), 1e-12);
  EXPECT_NEAR(f.state()(kEast), 10.0, 1e-9);
  EXPECT_NEAR(f.state()(kNorth), 20.0, 1e-9);
}

TEST(GpsAid, GivenAKnownPositionWhenAFixFiveMetresEastComesThenItsInnovationIsFiveMetresEast) {
  GpsAid aid({});
  NavFilter f;
  f.startHeading(0.0, std::pow(degToRad(2.0), 2));
  f.start(*propose(aid, 0.0, {0.0, 0.0}, f).start);  // starts the position at 0, 0
  const AidDecision<2> d = propose(aid, 1.0, {5.0, 0.0}, f);
  ASSERT_EQ(d.action, AidAction::kFuse);
  const Measurement<2>& m = d.proposal->measurement;
  EXPECT_NEAR(m.innovation(0), 5.0, 1e-6);
  EXPECT_NEAR(m.innovation(1), 0.0, 1e-6);
  EXPECT_NEAR(m.H(0, kEast), 1.0, 1e-12);
  EXPECT_NEAR(m.H(1, kNorth), 1.0, 1e-12);
  // R is the white part of the fix's error (the correlated part is a state of the filter)
  EXPECT_NEAR(m.R(0, 0), aid.lastWhiteVarianceM2(), 1e-9);
  EXPECT_GT(m.R(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(d.proposal->gate_chi2, GpsConfig{}.gate_chi2);
}

TEST(GpsAid, GivenACourseWhenProposedThenAHeadingAboveItsSpeedAndTurnedRoundInReverse) {
  GpsAid aid({});
  NavFilter f;
  f.startHeading(degToRad(80.0), std::pow(degToRad(2.0), 2));
  // below 5 m/s a course says nothing of the heading
  EXPECT_EQ(aid.proposeCourse(90.0, 3.0, false, f, HeadingSource::kExternal).action,
            AidAction::kNone);
  const AidDecision<1> fwd = aid.proposeCourse(90.0, 10.0, false, f, HeadingSource::kExternal);
  ASSERT_EQ(fwd.action, AidAction::kFuse);
  EXPECT_NEAR(radToDeg(fwd.proposal->measurement.innovation(0)), 10.0, 1e-6);
  // backing up at 6 m/s on a course of 270: the car points to 90
  const AidDecision<1> back = aid.proposeCourse(270.0, 6.0, true, f, HeadingSource::kExternal);
  ASSERT_EQ(back.action, AidAction::kFuse);
  EXPECT_NEAR(radToDeg(back.proposal->measurement.innovation(0)), 10.0, 1e-6);
  // the slower the car, the wider the course (its sd grows as the speed's sd over the speed)
  EXPECT_GT(back.proposal->measurement.R(0, 0), fwd.proposal->measurement.R(0, 0));
}

TEST(GpsAid, GivenAHeadingOnTheCompassAloneWhenACourseContradictsItThenTheHeadingRestartsThere) {
  // GIVEN a heading of 80 deg +- 2 that only the compass steered, and a course of 90 at 10 m/s
  GpsAid aid({});
  NavFilter f;
  f.startHeading(degToRad(80.0), std::pow(degToRad(2.0), 2));
  const AidDecision<1> d = aid.proposeCourse(90.0, 10.0, false, f, HeadingSource::kCompass);
  // THEN the compass calibration is taken to be wrong: the heading starts again from the course
  ASSERT_EQ(d.action, AidAction::kStart);
  f.start(*d.start);
  EXPECT_NEAR(radToDeg(f.state()(kTheta)), 90.0, 1e-9);
  // correlated with the course offset delta (the course is theta + delta)
  EXPECT_LT(f.covariance()(kTheta, kCourseOffset), 0.0);
  EXPECT_EQ(aid.counters().heading_resets, 1u);
}

TEST(GpsAid, GivenTenFixesRefusedByTheGateWhenNoJumpBeganThemThenThePositionStartsAtTheTenth) {
  // GIVEN a position at 0, 0 and fixes that keep coming 40 m east (the dead reckoning was wrong)
  GpsAid aid({});
  NavFilter f;
  f.startHeading(0.0, std::pow(degToRad(2.0), 2));
  f.start(*propose(aid, 0.0, {0.0, 0.0}, f).start);
  UpdateResult gated;
  gated.outcome = UpdateOutcome::kRejectedGate;
  gated.nis = 100.0;
  AidDecision<2> last;
  for (int i = 1; i <= GpsConfig{}.reset_after_rejections; ++i) {
    ASSERT_EQ(propose(aid, i, {40.0, 0.0}, f).action, AidAction::kFuse);
    last = aid.afterPositionUpdate(i, gated, f);
    // WHEN fewer than ten came THEN nothing more than the refusal
    if (i < GpsConfig{}.reset_after_rejections) {
      ASSERT_EQ(last.action, AidAction::kNone) << i;
    }
  }
  // THEN the tenth starts the position at its fix
  ASSERT_EQ(last.action, AidAction::kStart);
  f.start(*last.start);
  EXPECT_NEAR(f.state()(kEast), 40.0, 1e-9);
  EXPECT_EQ(aid.counters().resets, 1u);
  EXPECT_EQ(aid.counters().rejected_outlier, 10u);
}

}  // namespace
}  // namespace nav::fusion
