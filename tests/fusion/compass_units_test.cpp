// The compass's helpers on their own: the learning fit, the calibration lifecycle and the
// disturbance detector.
#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/compass_calibration.hpp"
#include "nav/fusion/compass_disturbance.hpp"
#include "nav/fusion/compass_fit.hpp"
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

TEST(CompassFit, GivenACircleOfReadingsWithBurstsWhenFittedThenCalibrationHeadingAndBiasAreFound) {
  // GIVEN a car that turned a full circle at 10 deg/s and then drove straight, its gyro biased
  // 0.3 deg/s, a compass with offsets (4, -6) and semi-axes 45 and 15 (the paper's body
  // effect), noise 0.3, and one reading in ten 12 units off (a burst)
  const double bias = degToRad(0.3), D = degToRad(-7.4);
  const double theta_now = degToRad(100.0);
  CompassFitProblem p;
  p.declination_rad = D;
  p.noise_sd = 0.3;
  p.priors.mean.segment<4>(kFitOffX) << 0.0, 0.0, 40.0, 40.0;
  p.priors.var.segment<4>(kFitOffX).setConstant(400.0);
  p.priors.var(kFitBias) = std::pow(degToRad(1.0), 2);
  p.priors.var(kFitScale) = 1e-14;
  p.priors.var(kFitBiasRate) = 1e-20;
  p.priors.var.segment<4>(kFitStep0).setConstant(1e-12);
  unsigned seed = 7;
  auto noise = [&seed]() {  // a cheap uniform noise of sd 0.3
    seed = seed * 1103515245u + 12345u;
    return (static_cast<double>((seed >> 8) % 10000) / 10000.0 - 0.5) * 0.3 * std::sqrt(12.0);
  };
  const int n = 120;  // one reading a second, the last one now
  for (int i = 0; i < n; ++i) {
    const double since = n - 1 - i;
    const double turned_since = degToRad(std::max(0.0, 36.0 - i) * 10.0);
    const double psi = theta_now - D - turned_since;
    CompassFitSample& s = p.samples[p.count++];
    s.time_since_s = since;
    s.raw_since_rad = turned_since + bias * since;  // what the biased gyro integrated
    s.z =
        Eigen::Vector2d(45.0 * std::cos(psi) + 4.0 + noise(), 15.0 * std::sin(psi) - 6.0 + noise());
    if (i % 10 == 5) s.z += Eigen::Vector2d(12.0, 0.0);
  }
  // WHEN fitted
  const CompassFit fit = fitCompass(p, CompassFitConfig{});
  // THEN the calibration, the heading and the bias are found, and the bursts are its outliers
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.x(kMagOffX), 4.0, 0.2);
  EXPECT_NEAR(fit.x(kMagOffY), -6.0, 0.2);
  EXPECT_NEAR(fit.x(kMagAmpX), 45.0, 0.3);
  EXPECT_NEAR(fit.x(kMagAmpY), 15.0, 0.3);
  EXPECT_NEAR(radToDeg(wrapPi(fit.x(kTheta) - theta_now)), 0.0, 0.5);
  EXPECT_NEAR(radToDeg(fit.x(kGyroBias)), 0.3, 0.01);
  EXPECT_EQ(fit.outliers, 12u);
  for (int i = 5; i < n; i += 10) EXPECT_TRUE(fit.outlier[i]) << i;
  // and its heading sd covers its error, without being loose: under 0.5 deg
  const double sd_deg = radToDeg(std::sqrt(fit.covariance(kTheta, kTheta)));
  EXPECT_LT(sd_deg, 0.5);
  EXPECT_LT(std::abs(radToDeg(wrapPi(fit.x(kTheta) - theta_now))), 3.0 * sd_deg);
}

TEST(CompassFit, GivenReadingsAtOneHeadingOnlyWhenFittedThenTheHeadingSdSaysItIsUnknown) {
  // GIVEN a minute of driving straight: the readings say nothing of the offsets
  CompassFitProblem p;
  p.noise_sd = 0.3;
  p.priors.mean.segment<4>(kFitOffX) << 0.0, 0.0, 30.0, 30.0;
  p.priors.var.segment<4>(kFitOffX) << 225.0, 225.0, 81.0, 81.0;  // offsets +-15, axes +-9
  p.priors.var(kFitBias) = std::pow(degToRad(1.0), 2);
  p.priors.var(kFitScale) = 1e-14;
  p.priors.var(kFitBiasRate) = 1e-20;
  p.priors.var.segment<4>(kFitStep0).setConstant(1e-12);
  const double psi = degToRad(170.0);
  for (int i = 0; i < 60; ++i) {
    CompassFitSample& s = p.samples[p.count++];
    s.time_since_s = 59 - i;
    s.z = Eigen::Vector2d(30.0 * std::cos(psi) + 4.0, 30.0 * std::sin(psi) - 6.0);
  }
  // WHEN fitted
  const CompassFit fit = fitCompass(p, CompassFitConfig{});
  // THEN its heading is that of the default calibration, and its sd says so (over 15 deg,
  // covering the 12-deg error the offsets make); the offsets stay as unknown as the prior
  ASSERT_TRUE(fit.ok);
  const double err_deg = radToDeg(wrapPi(fit.x(kTheta) - psi));
  const double sd_deg = radToDeg(std::sqrt(fit.covariance(kTheta, kTheta)));
  EXPECT_GT(std::abs(err_deg), 8.0);
  EXPECT_GT(sd_deg, 15.0);
  EXPECT_LT(std::abs(err_deg), 2.0 * sd_deg);
  EXPECT_GT(std::sqrt(fit.covariance(kMagOffX, kMagOffX)), 5.0);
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
