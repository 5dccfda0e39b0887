// Small parts of the engine on their own: the motion history, the heading alignment from the
// GPS motion, the sign check, the state file and the filter's start and widening.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include "nav/core/angles.hpp"
#include "nav/fusion/distance_check.hpp"
#include "nav/fusion/engine_state.hpp"
#include "nav/fusion/heading_alignment.hpp"
#include "nav/fusion/motion_history.hpp"
#include "nav/fusion/nav_filter.hpp"
#include "nav/fusion/sign_check.hpp"
#include "run_command.hpp"

namespace nav::fusion {
namespace {

/// A car driving 10 m/s for `seconds`: straight north for 20 s, a 90-degree right turn over
/// 10 s, straight east for 10 s, a 90-degree left turn over 10 s, north again. Feeds the motion at
/// 10 Hz and a fix each second (noise `sigma_m`) to `feed(time, turn_rad, distance_m, fix or
/// nullptr)`.
template <class Feed>
void driveLShape(double seconds, double sigma_m, std::uint64_t seed, Feed feed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  double e = 0.0, n = 0.0, h = 0.0;
  for (int i = 1; i <= static_cast<int>(seconds * 10.0); ++i) {
    const double t = 0.1 * i;
    const double rate = t > 20.0 && t <= 30.0   ? degToRad(9.0)
                        : t > 40.0 && t <= 50.0 ? degToRad(-9.0)
                                                : 0.0;
    const double turn = rate * 0.1;
    const double hm = h + 0.5 * turn;
    e += 1.0 * std::sin(hm);
    n += 1.0 * std::cos(hm);
    h += turn;
    if (i % 10 == 0) {
      const EastNorth fix{e + noise(rng), n + noise(rng)};
      feed(t, turn, 1.0, &fix);
    } else {
      feed(t, turn, 1.0, nullptr);
    }
  }
}

}  // namespace

TEST(MotionHistory, GivenPositionsAtTenHertzWhenAskedBetweenThemThenInterpolated) {
  MotionHistory h;
  for (int i = 0; i <= 10; ++i) h.push(0.1 * i, Eigen::Vector2d(i, 2.0 * i), degToRad(10.0 * i));
  const auto mid = h.at(0.55);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->position.x(), 5.5, 1e-9);
  EXPECT_NEAR(mid->position.y(), 11.0, 1e-9);
  EXPECT_NEAR(radToDeg(mid->heading_rad), 55.0, 1e-9);
  EXPECT_FALSE(h.at(1.5).has_value());   // newer than the last entry
  EXPECT_FALSE(h.at(-1.0).has_value());  // older than the ring reaches
  h.shift(100.0, -50.0);
  EXPECT_NEAR(h.at(0.55)->position.x(), 105.5, 1e-9);
}

TEST(HeadingAlignment, GivenAnLShapedDriveWithThreeMetreFixesWhenFittedThenHeadingAndSdKnown) {
  HeadingAlignment a;
  driveLShape(40.0, 3.0, 1, [&](double t, double turn, double d, const EastNorth* fix) {
    a.addMotion(t, turn, d);
    if (fix) a.addFix(t, *fix, 3.0, degToRad(0.5));
  });
  const auto s = a.solve();
  ASSERT_TRUE(s.has_value());
  // Heading east (90 deg) after the turn, within three of its reported sd.
  const double sd_deg = radToDeg(std::sqrt(s->covariance(0, 0)));
  EXPECT_LT(sd_deg, 3.0);
  EXPECT_LT(std::abs(wrap180Deg(radToDeg(s->heading_rad) - 90.0)), 3.0 * sd_deg + 0.5);
  EXPECT_NEAR(s->scale, 1.0, 0.05);
  EXPECT_NEAR(s->position.east_m, 10.0 * 10.0 / (0.5 * kPi) + 100.0, 10.0);
}

TEST(HeadingAlignment, GivenOnlyAShortStretchWhenFittedThenNoSolutionYet) {
  HeadingAlignment a;
  driveLShape(2.0, 3.0, 2, [&](double t, double turn, double d, const EastNorth* fix) {
    a.addMotion(t, turn, d);
    if (fix) a.addFix(t, *fix, 3.0, degToRad(0.5));
  });
  EXPECT_FALSE(a.solve().has_value());  // 20 m and 2 fixes: below min_distance_m and min_fixes
}

TEST(SignCheck, GivenTheRightSignAndTheWrongSignWhenTheCarTurnsThenEachIsTold) {
  for (const double sign : {1.0, -1.0}) {
    SignCheck check;
    driveLShape(60.0, 3.0, 3, [&](double t, double turn, double d, const EastNorth* fix) {
      check.addMotion(t, sign * turn, d);
      if (fix) check.addFix(t, *fix, 3.0, degToRad(0.5));
    });
    EXPECT_EQ(check.gyro(), sign > 0 ? SignVerdict::kConfirmed : SignVerdict::kFlipped) << sign;
    ASSERT_TRUE(check.gyroDecidedAtS().has_value());
    EXPECT_LT(*check.gyroDecidedAtS(), 45.0);
  }
}

TEST(SignCheck, GivenNoTurnWhenDrivingStraightThenNoVerdict) {
  SignCheck check;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int i = 1; i <= 600; ++i) {
    check.addMotion(0.1 * i, 0.0, 1.0);
    if (i % 10 == 0) check.addFix(0.1 * i, {noise(rng), 0.1 * i * 10.0 + noise(rng)}, 3.0, 0.01);
  }
  EXPECT_EQ(check.gyro(), SignVerdict::kUnknown);
}

TEST(EngineStateFile, GivenAStateWhenWrittenAndReadThenTheSameValues) {
  test::TempDir dir;
  EngineState s;
  s.gyro_bias_dps = -0.031;
  s.odo_scale = 1.0083;
  s.gyro_scale_error = 0.004;
  s.compass_calibrated = true;
  s.mag_off_x = 4.1;
  s.mag_off_y = -5.9;
  s.mag_amp_x = 30.2;
  s.mag_amp_y = 29.7;
  s.has_position = true;
  s.lat_deg = 37.72101234;
  s.lon_deg = -122.47231234;
  s.has_heading = true;
  s.heading_deg = 123.4;
  writeEngineState(dir.file("car.state"), s);
  std::string why;
  const auto r = readEngineState(dir.file("car.state"), why);
  ASSERT_TRUE(r.has_value()) << why;
  EXPECT_NEAR(r->gyro_bias_dps, -0.031, 1e-6);
  EXPECT_NEAR(r->odo_scale, 1.0083, 1e-6);
  EXPECT_NEAR(r->gyro_scale_error, 0.004, 1e-6);
  EXPECT_TRUE(r->compass_calibrated);
  EXPECT_NEAR(r->mag_amp_y, 29.7, 1e-6);
  EXPECT_NEAR(r->lat_deg, 37.72101234, 1e-8);
  EXPECT_NEAR(r->heading_deg, 123.4, 1e-4);
}

TEST(EngineStateFile, GivenAStateWithAValuePastItsRangeWhenWrittenThenItReadsBackWithoutIt) {
  // A finding of fuzz_capi: a compass semi-axis fitted past 1e6 units was saved as it was, and
  // the whole file was then refused (a cold start). Now the state reads back, the compass
  // calibration dropped, the rest kept.
  test::TempDir dir;
  EngineState s;
  s.gyro_bias_dps = 0.12;
  s.compass_calibrated = true;
  s.mag_amp_x = 1e6 + 1.0;
  s.mag_amp_y = 30.0;
  s.has_heading = true;
  s.heading_deg = 45.0;
  writeEngineState(dir.file("car.state"), s);
  std::string why;
  const auto r = readEngineState(dir.file("car.state"), why);
  ASSERT_TRUE(r.has_value()) << why;
  EXPECT_FALSE(r->compass_calibrated);
  EXPECT_NEAR(r->gyro_bias_dps, 0.12, 1e-6);
  EXPECT_NEAR(r->heading_deg, 45.0, 1e-4);
}

TEST(EngineStateFile, GivenAVersion1FileWithTheScaleCorrectionKWhenReadThenItBecomesEqs4E) {
  test::TempDir dir;
  // Version 1 saved k (true rate = (measured - b)(1 + k)); eq. 4's e = -k / (1 + k).
  const std::string path = dir.write("v1.state",
                                     "# navigator state v1\ngyro_bias_dps = 0.1\nodo_scale = 1.0\n"
                                     "compass_calibrated = 0\ngyro_scale_error = -0.02\n");
  std::string why;
  const auto r = readEngineState(path, why);
  ASSERT_TRUE(r.has_value()) << why;
  EXPECT_NEAR(r->gyro_scale_error, 0.02 / 0.98, 1e-9);
  EXPECT_FALSE(r->compass_calibrated);
  EXPECT_FALSE(r->has_position);
}

TEST(EngineStateFile, GivenBrokenFilesWhenReadThenNothingAndTheReason) {
  test::TempDir dir;
  std::string why;
  EXPECT_FALSE(readEngineState(dir.file("none.state"), why).has_value());
  EXPECT_NE(why.find("no state file"), std::string::npos) << why;
  EXPECT_FALSE(readEngineState(dir.write("g.state", "garbage\n"), why).has_value());
  EXPECT_NE(why.find("not a navigator state file"), std::string::npos) << why;
  const std::string bad = dir.write("b.state", "# navigator state v2\ngyro_bias_dps = fast\n");
  EXPECT_FALSE(readEngineState(bad, why).has_value());
  EXPECT_NE(why.find(bad + ":2: not 'key = number'"), std::string::npos) << why;
  const std::string odd =
      dir.write("o.state", "# navigator state v2\ngyro_bias_dps = 0\nodo_scale = 7\n");
  EXPECT_FALSE(readEngineState(odd, why).has_value());
  EXPECT_NE(why.find("odo_scale = 7 is outside [0.5, 1.5]"), std::string::npos) << why;
}

TEST(NavFilter, GivenAHeadingStartedWhenTheCarDrivesThenThePositionSdGrowsWithTheHeadingSd) {
  NavFilter f;
  EXPECT_FALSE(f.headingKnown());
  f.startHeading(0.0, std::pow(degToRad(2.0), 2));
  f.startPosition(0.0, 0.0, 1.0);
  ASSERT_TRUE(f.headingKnown() && f.positionKnown());
  MotionStep step;
  step.dt_s = 0.1;
  step.distance_m = 1.0;
  for (int i = 0; i < 1000; ++i) f.predict(step);  // 1 km north
  EXPECT_NEAR(f.state()(kNorth), 1000.0, 1e-6);
  // A 2-degree heading sd over 1 km is 35 m across the track.
  EXPECT_GT(f.positionSdM(), 30.0);
  EXPECT_GT(radToDeg(f.headingSdRad()), 2.0);
  const double before = f.covariance()(kTheta, kTheta);
  f.widen(kTheta, 0.01);
  EXPECT_NEAR(f.covariance()(kTheta, kTheta), before + 0.01, 1e-12);
  f.shiftPosition(-1000.0, 0.0);
  EXPECT_NEAR(f.state()(kEast), -1000.0, 1e-9);
}

/// A filter with heading, position and calibration started, driven straight for 10 s.
NavFilter drivingFilter() {
  NavFilter f;
  f.startHeading(0.3, std::pow(degToRad(2.0), 2));
  f.startPosition(100.0, 200.0, 3.0);
  MotionStep step;
  step.dt_s = 0.1;
  step.distance_m = 1.0;
  for (int i = 0; i < 100; ++i) f.predict(step);
  return f;
}

TEST(NavFilterHealth, GivenAHealthyFilterWhenItDrivesAnHourThenItNeverRecovers) {
  NavFilter f = drivingFilter();
  MotionStep step;
  step.dt_s = 0.1;
  step.distance_m = 1.0;
  step.yaw_rate_rad_s = 0.01;
  for (int i = 0; i < 36000; ++i) f.predict(step);
  EXPECT_EQ(f.recoveries(), 0u);
  EXPECT_TRUE(f.covarianceHealthy());
}

TEST(NavFilterHealth,
     GivenAnInfiniteHeadingVarianceWhenPredictedThenTheHeadingRestartsAndAllIsFinite) {
  NavFilter f = drivingFilter();
  f.widen(kTheta, std::numeric_limits<double>::infinity());
  MotionStep step;  // standing: the heading's variance does not reach the position's
  step.dt_s = 0.1;
  f.predict(step);
  EXPECT_EQ(f.recoveries(), 1u);
  EXPECT_FALSE(f.headingKnown());  // restarts from the next heading measurement
  EXPECT_TRUE(f.positionKnown());  // the position was a number: kept
  EXPECT_TRUE(f.state().allFinite());
  EXPECT_TRUE(f.covariance().allFinite());
  EXPECT_TRUE(f.covarianceHealthy());
  EXPECT_NEAR(f.state()(kEast), 100.0 + 100.0 * std::sin(0.3), 1e-6);  // 100 m driven
  // Driving on, the variance would have reached the position: it restarts too.
  NavFilter g = drivingFilter();
  g.widen(kTheta, std::numeric_limits<double>::infinity());
  step.distance_m = 1.0;
  g.predict(step);
  EXPECT_FALSE(g.headingKnown() || g.positionKnown());
  EXPECT_TRUE(g.covarianceHealthy());
}

TEST(NavFilterHealth, GivenANegativeBiasVarianceWhenPredictedThenItIsReopenedAtItsPrior) {
  NavFilter f = drivingFilter();
  f.start(StateStart::of<1>({kGyroBias}, Eigen::Matrix<double, 1, 1>(f.state()(kGyroBias)),
                            Eigen::Matrix<double, 1, 1>(-1.0)));
  MotionStep step;
  step.dt_s = 0.1;
  f.predict(step);
  EXPECT_EQ(f.recoveries(), 1u);
  EXPECT_TRUE(f.headingKnown());
  EXPECT_NEAR(std::sqrt(f.covariance()(kGyroBias, kGyroBias)),
              degToRad(GyroConfig{}.initial_bias_sd_dps), 1e-6);
  EXPECT_TRUE(f.covarianceHealthy());
}

TEST(NavFilterHealth, GivenACovarianceThatIsNotPositiveDefiniteWhenTheFullCheckRunsThenItRecovers) {
  NavFilter f = drivingFilter();
  // Correlation beyond 1 between heading and bias: every variance positive, P not SPD.
  NavFilter g = f;
  const double cross =
      2.0 * std::sqrt(f.covariance()(kTheta, kTheta) * f.covariance()(kGyroBias, kGyroBias));
  // Built through NavFilter::start, which takes any covariance block.
  Eigen::Matrix2d bad;
  bad << f.covariance()(kTheta, kTheta), cross, cross, f.covariance()(kGyroBias, kGyroBias);
  g.start(StateStart::of<2>({kTheta, kGyroBias}, Eigen::Vector2d(g.state()(kTheta), 0.0), bad));
  EXPECT_FALSE(g.covarianceHealthy());
  MotionStep step;
  step.dt_s = 0.1;
  for (std::size_t i = 0; i < NavFilter::kFullCheckInterval; ++i) g.predict(step);
  EXPECT_GE(g.recoveries(), 1u);
  EXPECT_TRUE(g.covarianceHealthy());
}

TEST(DistanceCheck, GivenGpsMovingAndTheSensorStillForTwoSecondsThenStuckUntilItReadsAgain) {
  DistanceCheck c;
  c.addGpsSpeed(0.0, 10.0);
  c.addSensorDistance(10.0);
  c.addGpsSpeed(1.0, 10.0);  // both move
  EXPECT_FALSE(c.stuck());
  c.addGpsSpeed(2.0, 10.0);  // the sensor said nothing for a second
  EXPECT_FALSE(c.stuck());
  c.addGpsSpeed(3.0, 10.0);  // two seconds
  EXPECT_TRUE(c.stuck());
  EXPECT_EQ(c.episodes(), 1u);
  EXPECT_NEAR(c.distanceFromGps(3.5, 0.1), 1.0, 1e-12);
  EXPECT_EQ(c.distanceFromGps(6.0, 0.1), 0.0);  // the GPS speed is too old
  EXPECT_EQ(c.gpsSpeedWhileStuck(3.5), 10.0);
  c.addSensorDistance(9.0);
  c.addGpsSpeed(4.0, 10.0);
  EXPECT_FALSE(c.stuck());
  EXPECT_NEAR(c.stuckSeconds(), 1.0, 1e-12);
}

TEST(DistanceCheck, GivenACarStandingAtALightThenTheSensorIsNotStuck) {
  DistanceCheck c;
  for (int i = 0; i < 30; ++i) c.addGpsSpeed(i, 0.2);  // GPS noise at a standstill
  EXPECT_FALSE(c.stuck());
  c.addGpsSpeed(31.0, std::numeric_limits<double>::quiet_NaN());  // a fix without speed
  EXPECT_FALSE(c.stuck());
}

}  // namespace nav::fusion
