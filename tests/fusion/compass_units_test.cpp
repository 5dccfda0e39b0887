// The compass's helpers on their own: the calibration lifecycle and the disturbance detector.
#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/compass_calibration.hpp"
#include "nav/fusion/compass_disturbance.hpp"
#include "nav/fusion/models/compass_model.hpp"

namespace nav::fusion {
namespace {

/// A calibration state: offsets (4, -6), semi-axes 30, heading `theta_deg`, no declination.
NavVector calibratedState(double theta_deg) {
  NavVector x = NavVector::Zero();
  x(kTheta) = degToRad(theta_deg);
  x(kMagOffX) = 4.0;
  x(kMagOffY) = -6.0;
  x(kMagAmpX) = x(kMagAmpY) = 30.0;
  return x;
}

/// What the disturbance detector knows of a calibrated filter at `x`.
CompassDisturbanceContext contextAt(const NavVector& x) {
  CompassDisturbanceContext c;
  c.state = &x;
  c.noise_sd = 0.3;
  c.amp_sd = 0.1;
  c.heading_sd_rad = degToRad(0.5);
  return c;
}

}  // namespace

TEST(CompassCalibration, GivenANewCompassWhenReadingsComeFromSevenSectorsThenCoverageIsComplete) {
  CompassCalibration cal;
  EXPECT_EQ(cal.state(), CompassCalibrationState::kUnseen);
  cal.startLearning();
  EXPECT_EQ(cal.state(), CompassCalibrationState::kLearning);
  // Six sectors of 30 deg: not yet.
  for (int s = 0; s < 6; ++s) {
    cal.noteFused(s, degToRad(30.0 * s + 15.0), Eigen::Vector2d(30, 0), 0.0, s);
  }
  EXPECT_EQ(cal.sectorsSeen(), 6);
  EXPECT_FALSE(cal.coverageComplete());
  // The same sector again adds nothing; a seventh does.
  cal.noteFused(7.0, degToRad(20.0), Eigen::Vector2d(30, 0), 0.0, 7.0);
  EXPECT_EQ(cal.sectorsSeen(), 6);
  cal.noteFused(8.0, degToRad(200.0), Eigen::Vector2d(30, 0), 0.0, 8.0);
  EXPECT_TRUE(cal.coverageComplete());
  cal.complete(8.0);
  EXPECT_TRUE(cal.calibrated());
  EXPECT_EQ(cal.calibratedAtS(), 8.0);
}

TEST(CompassCalibration, GivenKeptReadingsWhenOutliersAreDroppedThenTheirEmptySectorsAreForgotten) {
  CompassCalibration cal;
  cal.startLearning();
  cal.noteFused(0.0, degToRad(15.0), Eigen::Vector2d(30, 0), 0.0, 0.0);
  cal.noteFused(1.0, degToRad(45.0), Eigen::Vector2d(0, 30), 0.0, 1.0);
  ASSERT_EQ(cal.keptCount(), 2u);
  std::array<bool, CompassCalibration::kSectors * CompassCalibration::kKeptPerSector> drop{};
  for (std::size_t i = 0; i < drop.size(); ++i) {
    drop[i] = cal.kept()[i].used && cal.kept()[i].sector == 1;
  }
  cal.dropKept(drop);
  EXPECT_EQ(cal.keptCount(), 1u);
  EXPECT_EQ(cal.sectorsSeen(), 1);
}

TEST(CompassCalibration, GivenEveryReadingRejectedForAMinuteWhenCalibratedThenItIsLost) {
  CompassCalibration cal;
  cal.restoreCalibrated();
  ASSERT_TRUE(cal.calibrated());
  EXPECT_FALSE(cal.noteRejected(0.0));
  EXPECT_FALSE(cal.noteRejected(59.0));
  EXPECT_TRUE(cal.noteRejected(60.5));
  // An accepted reading restarts the run.
  cal.noteAccepted();
  EXPECT_FALSE(cal.noteRejected(61.0));
  // A second magnetization change within two minutes of the first is too soon.
  cal.noteRelearn(100.0);
  EXPECT_TRUE(cal.relearnTooSoon(150.0));
  EXPECT_FALSE(cal.relearnTooSoon(230.0));
}

TEST(CompassDisturbance, GivenA15uTBurstWhenReadThenDisturbedUntilItEndsAndCleanAfter) {
  CompassDisturbanceDetector d;
  const NavVector x = calibratedState(60.0);
  const CompassDisturbanceContext c = contextAt(x);
  const Eigen::Vector2d clean = models::compassPrediction(x, 0.0);
  using V = CompassDisturbanceDetector::Verdict;
  double t = 0.0;
  for (; t < 5.0; t += 0.1) EXPECT_EQ(d.update(t, clean, 0.0, c), V::kClean) << t;
  // A lorry alongside: 15 uT for 4 s.
  for (; t < 9.0; t += 0.1)
    EXPECT_EQ(d.update(t, clean + Eigen::Vector2d(15, 5), 0.0, c), V::kDisturbed);
  EXPECT_TRUE(d.disturbed());
  V after = V::kDisturbed;
  for (int i = 0; i < 20; ++i, t += 0.1) after = d.update(t, clean, 0.0, c);
  EXPECT_EQ(after, V::kClean);
  EXPECT_FALSE(d.disturbed());
}

TEST(CompassDisturbance, GivenASteadyShiftForLongerThanPersistWhenReadThenAMagnetizationChange) {
  CompassDisturbanceDetector d;
  const NavVector x = calibratedState(60.0);
  const CompassDisturbanceContext c = contextAt(x);
  const Eigen::Vector2d clean = models::compassPrediction(x, 0.0);
  using V = CompassDisturbanceDetector::Verdict;
  double t = 0.0;
  for (; t < 5.0; t += 0.1) d.update(t, clean, 0.0, c);
  // A magnet left on the dashboard: (5, 4) uT from now on.
  V v = V::kClean;
  for (; t < 40.0 && v != V::kMagnetizationChange; t += 0.1) {
    v = d.update(t, clean + Eigen::Vector2d(5, 4), 0.0, c);
  }
  ASSERT_EQ(v, V::kMagnetizationChange);
  // persist_s after the reference the shift was first compared with (window_s before it).
  const CompassDisturbanceConfig cfg;
  EXPECT_GT(t, 5.0 + cfg.persist_s - cfg.window_s - 0.5);
  EXPECT_LT(t, 5.0 + cfg.persist_s + 0.5);
  EXPECT_NEAR(d.persistentShift().x(), 5.0, 0.3);
  EXPECT_NEAR(d.persistentShift().y(), 4.0, 0.3);
}

}  // namespace nav::fusion
