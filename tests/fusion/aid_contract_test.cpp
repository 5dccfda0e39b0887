// The aid contract (fusion/aid_decision.hpp): the status record every aid keeps, the state
// starts NavFilter::start applies, and the compass aid's decisions on a few hand-made readings.
#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/core/samples.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/compass_aid.hpp"
#include "nav/fusion/nav_filter.hpp"
#include "nav/fusion/state_starts.hpp"

namespace nav::fusion {
namespace {

Proposal<2> twoDimensional(double y0, double y1, double gate) {
  Proposal<2> p;
  p.measurement.innovation << y0, y1;
  p.gate_chi2 = gate;
  return p;
}

UpdateResult verdict(UpdateOutcome o, double nis, double s0, double s1) {
  UpdateResult r;
  r.outcome = o;
  r.nis = nis;
  r.innovation_variance = {s0, s1, kNaN};
  return r;
}

TEST(AidStatus, GivenAFusedThenAGatedProposalWhenNotedThenTheRecordKeepsTheLastAndCountsBoth) {
  AidStatus s;
  // GIVEN a proposal fused at 10 s (NIS 2 of a gate of 8)
  s.noteUpdate(10.0, twoDimensional(1.0, -2.0, 8.0), verdict(UpdateOutcome::kFused, 2.0, 4.0, 9.0));
  EXPECT_TRUE(s.fused);
  EXPECT_EQ(s.dim, 2);
  EXPECT_DOUBLE_EQ(s.innovation[1], -2.0);
  EXPECT_DOUBLE_EQ(s.innovation_variance[1], 9.0);
  EXPECT_TRUE(std::isnan(s.innovation[2]));
  EXPECT_DOUBLE_EQ(s.test_ratio, 0.25);
  EXPECT_DOUBLE_EQ(s.time_last_fused_s, 10.0);
  // WHEN one at 11 s is refused by the gate (NIS 16)
  s.noteUpdate(11.0, twoDimensional(5.0, 5.0, 8.0),
               verdict(UpdateOutcome::kRejectedGate, 16.0, 4.0, 9.0));
  // THEN the record says so, and the last fusion is still the one at 10 s
  EXPECT_FALSE(s.fused);
  EXPECT_EQ(s.last, MeasurementStatus::kRejectedGate);
  EXPECT_DOUBLE_EQ(s.test_ratio, 2.0);
  EXPECT_DOUBLE_EQ(s.time_last_decision_s, 11.0);
  EXPECT_DOUBLE_EQ(s.time_last_fused_s, 10.0);
  EXPECT_EQ(s.fused_count, 1u);
  EXPECT_EQ(s.refused_count, 1u);
  // AND an aid that then restarts its states from that measurement relabels it: one start,
  // no refusal
  s.relabel(MeasurementStatus::kInitialized);
  EXPECT_EQ(s.refused_count, 0u);
  EXPECT_EQ(s.started_count, 1u);
  EXPECT_EQ(s.fused_count, 1u);
}

TEST(AidStatus, GivenAFusionTakenBackWhenRelabelledThenTheLastFusionTimeIsTheOneBefore) {
  AidStatus s;
  s.noteDecided(3.0, MeasurementStatus::kFused);
  s.noteDecided(4.0, MeasurementStatus::kFused);
  s.relabel(MeasurementStatus::kRejectedGate);
  EXPECT_DOUBLE_EQ(s.time_last_fused_s, 3.0);
  EXPECT_EQ(s.fused_count, 1u);
  EXPECT_EQ(s.refused_count, 1u);
  EXPECT_TRUE(std::isnan(s.test_ratio));  // no proposal was seen
}

TEST(StateStart, GivenAHeadingFromACourseWhenStartedThenTheCourseOffsetKeepsItsCorrelations) {
  // GIVEN a filter whose course offset delta is correlated with the gyro bias
  NavFilter f;
  const double vd = f.covariance()(kCourseOffset, kCourseOffset);
  ASSERT_GT(vd, 0.0);
  StateStart link = StateStart::of<2>({kCourseOffset, kGyroBias}, Eigen::Vector2d(0.0, 0.0),
                                      Eigen::Matrix2d::Identity());
  link.covariance(0, 0) = vd;
  link.covariance(1, 1) = f.covariance()(kGyroBias, kGyroBias);
  link.covariance(0, 1) = link.covariance(1, 0) = 1e-7;
  f.start(link);
  // WHEN the heading starts from a course of 30 deg +- 2
  const double var = std::pow(degToRad(2.0), 2);
  f.start(headingFromCourse(f, degToRad(30.0), var));
  // THEN theta = course, its variance the course's plus delta's, -var(delta) with delta, and
  // delta's other correlations untouched (it is context, not started)
  EXPECT_TRUE(f.headingKnown());
  EXPECT_NEAR(radToDeg(f.state()(kTheta)), 30.0, 1e-12);
  EXPECT_NEAR(f.covariance()(kTheta, kTheta), var + vd, 1e-15);
  EXPECT_NEAR(f.covariance()(kTheta, kCourseOffset), -vd, 1e-15);
  EXPECT_NEAR(f.covariance()(kCourseOffset, kGyroBias), 1e-7, 1e-20);
  EXPECT_NEAR(f.covariance()(kCourseOffset, kCourseOffset), vd, 1e-20);
  EXPECT_EQ(f.covariance()(kTheta, kGyroBias), 0.0);
}

TEST(StateStart, GivenAPositionFromAFixWhenStartedThenItsErrorSharesTheReceiversCorrelatedPart) {
  NavFilter f;
  f.start(positionFromFix({100.0, -50.0}, 4.0, 9.0));
  EXPECT_TRUE(f.positionKnown());
  EXPECT_DOUBLE_EQ(f.state()(kEast), 100.0);
  EXPECT_NEAR(f.covariance()(kEast, kEast), 13.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.covariance()(kGpsBiasNorth, kGpsBiasNorth), 9.0);
  EXPECT_DOUBLE_EQ(f.covariance()(kNorth, kGpsBiasNorth), -9.0);
  EXPECT_EQ(f.covariance()(kEast, kGpsBiasNorth), 0.0);
}

TEST(Widening, GivenABiasHistoryWideningWhenAppliedThenBiasAndHeadingWidenTogether) {
  NavFilter f;
  f.startHeading(0.0, 1e-6);
  const NavMatrix before = f.covariance();
  Widening w;
  w.kind = Widening::Kind::kBiasHistory;
  w.var = 1e-8;
  w.span_s = 60.0;
  f.widen(w);
  EXPECT_NEAR(f.covariance()(kGyroBias, kGyroBias) - before(kGyroBias, kGyroBias), 1e-8, 1e-20);
  EXPECT_NEAR(f.covariance()(kTheta, kTheta) - before(kTheta, kTheta), 1e-8 * 3600.0 / 3.0, 1e-15);
  EXPECT_NEAR(f.covariance()(kTheta, kGyroBias), -1e-8 * 30.0, 1e-15);
}

// --- the compass aid ---

constexpr double kField = 20.0;  // uT

/// A reading of a clean compass (no body magnetization, a circle of radius 20) at magnetic
/// heading `psi_deg` (eq. 3: the reading's angle).
Eigen::Vector2d readingAt(double psi_deg) {
  return kField * Eigen::Vector2d(std::cos(degToRad(psi_deg)), std::sin(degToRad(psi_deg)));
}

TEST(CompassAid, GivenNoHeadingWhenTheFirstReadingComesThenItStartsTheHeadingAtItsAngle) {
  // GIVEN a compass with a declination of 4 deg and a filter with no heading
  CompassAid aid({}, 4.0);
  NavFilter f;
  // WHEN the first reading says 60 deg magnetic
  const AidDecision<2> d = aid.propose(0.0, readingAt(60.0), f, false);
  // THEN the aid decided it itself: the heading starts at 64 deg true, as unsure as the
  // default calibration leaves it, and nothing is proposed to fuse
  EXPECT_EQ(d.action, AidAction::kNone);
  EXPECT_EQ(d.status, MeasurementStatus::kInitialized);
  ASSERT_TRUE(f.headingKnown());
  EXPECT_TRUE(f.compassActive());
  EXPECT_NEAR(radToDeg(f.state()(kTheta)), 64.0, 1e-9);
  EXPECT_GT(radToDeg(f.headingSdRad()), 5.0);
  EXPECT_EQ(aid.calibration().state(), CompassCalibrationState::kLearning);
}

TEST(CompassAid, GivenAHeadingFromElsewhereWhenTheFirstReadingComesThenItOnlyStartsCalibration) {
  CompassAid aid({}, 0.0);
  NavFilter f;
  f.startHeading(degToRad(10.0), 1e-4);
  const AidDecision<2> d = aid.propose(0.0, readingAt(60.0), f, true);
  EXPECT_EQ(d.action, AidAction::kNone);
  EXPECT_EQ(d.status, MeasurementStatus::kCalibrationOnly);
  EXPECT_NEAR(radToDeg(f.state()(kTheta)), 10.0, 1e-12);  // the heading is not the compass's
  EXPECT_TRUE(f.compassActive());
}

TEST(CompassAid, GivenAReadingThatIsNotANumberOrZeroWhenProposedThenItIsRefusedAsInvalid) {
  CompassAid aid({}, 0.0);
  NavFilter f;
  EXPECT_EQ(aid.propose(0.0, Eigen::Vector2d(kNaN, 1.0), f, false).action, AidAction::kRefuse);
  const AidDecision<2> zero = aid.propose(0.1, Eigen::Vector2d::Zero(), f, false);
  EXPECT_EQ(zero.action, AidAction::kRefuse);
  EXPECT_EQ(zero.status, MeasurementStatus::kRejectedInvalid);
  EXPECT_FALSE(f.headingKnown());
}

TEST(CompassAid, GivenACalibratedCompassWhenReadingsComeThenItProposesThemAndRefusesAFieldStep) {
  // GIVEN a calibration from an earlier drive and a heading of 60 deg
  CompassAid aid({}, 0.0);
  NavFilter f;
  f.startHeading(degToRad(60.0), std::pow(degToRad(1.0), 2));
  aid.restore(f, Eigen::Vector4d(0.0, 0.0, kField, kField), 0.2, 0.2);
  ASSERT_TRUE(aid.calibrated());
  // WHEN a reading at 62 deg comes THEN a 2-dof proposal, innovation along the circle
  const AidDecision<2> d = aid.propose(0.0, readingAt(62.0), f, false);
  ASSERT_EQ(d.action, AidAction::kFuse);
  EXPECT_DOUBLE_EQ(d.proposal->gate_chi2, CompassConfig{}.gate_chi2);
  const Eigen::Vector2d along =
      kField * degToRad(2.0) * Eigen::Vector2d(-std::sin(degToRad(61.0)), std::cos(degToRad(61.0)));
  EXPECT_NEAR(d.proposal->measurement.innovation(0), along.x(), 0.02);
  EXPECT_NEAR(d.proposal->measurement.innovation(1), along.y(), 0.02);
  // AND a reading suddenly twice as strong (a magnet passing) is refused before the filter sees
  // it: the disturbance detector sees the step first
  const AidDecision<2> strong = aid.propose(0.1, 2.0 * readingAt(62.0), f, false);
  EXPECT_EQ(strong.action, AidAction::kRefuse);
  EXPECT_EQ(strong.status, MeasurementStatus::kRejectedDisturbance);
}

TEST(CompassAid, GivenAFusedProposalWhenTheVerdictIsToldThenTheAidCountsItAndKnowsWhen) {
  CompassAid aid({}, 0.0);
  NavFilter f;
  f.startHeading(degToRad(60.0), std::pow(degToRad(1.0), 2));
  aid.restore(f, Eigen::Vector4d(0.0, 0.0, kField, kField), 0.2, 0.2);
  const AidDecision<2> d = aid.propose(5.0, readingAt(60.5), f, false);
  ASSERT_EQ(d.action, AidAction::kFuse);
  const UpdateResult r = f.apply(d.proposal->measurement, d.proposal->gate_chi2);
  ASSERT_TRUE(r.fused());
  const AidDecision<2> after = aid.afterUpdate(5.0, r, f);
  EXPECT_EQ(after.action, AidAction::kNone);
  EXPECT_EQ(after.status, MeasurementStatus::kFused);
  EXPECT_EQ(aid.counters().fused, 1u);
  ASSERT_TRUE(aid.lastFusedS().has_value());
  EXPECT_DOUBLE_EQ(*aid.lastFusedS(), 5.0);
}

}  // namespace
}  // namespace nav::fusion
