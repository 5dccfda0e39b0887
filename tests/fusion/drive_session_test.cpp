// DriveSession (fusion/drive_session.hpp): how the engine is driven, on hand-made samples. A car
// drives north at 10 m/s from 48.0 N, 11.0 E; fixes once a second, the gyro at 10 Hz.
#include "nav/fusion/drive_session.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace nav::fusion {
namespace {

constexpr double kLat0 = 48.0, kLon0 = 11.0, kSpeed = 10.0;

GpsFix fixAt(double t) {
  GpsFix f;
  f.time_s = t;
  f.lat_deg = kLat0 + kSpeed * t / 111200.0;
  f.lon_deg = kLon0;
  f.acc_m = 3.0;
  return f;
}

DriveInstant fixInstant(double t) {
  DriveInstant in;
  in.time_s = t;
  in.fix = fixAt(t);
  return in;
}

DriveInstant gyroInstant(double t) {
  DriveInstant in;
  in.time_s = t;
  in.gyro = GyroSample{t, 0.0};
  return in;
}

DriveSessionSettings known(double declination_deg = 0.0) {
  DriveSessionSettings s;
  s.declination_deg = declination_deg;
  return s;
}

TEST(DriveSession, GivenFixesAloneWhenPushedThenEachIsARowAndTheCarMovesByTheirSpeed) {
  // GIVEN a session that does not know its inputs (as the C ABI's)
  DriveSession session({}, nullptr, known());
  // WHEN 30 fixes come, nothing else
  std::size_t rows = 0;
  for (int i = 0; i < 30; ++i) rows += session.push(fixInstant(i)) ? 1 : 0;
  // THEN it steps without a gyro: a row per fix, the fixes' motion as speed and heading
  EXPECT_FALSE(session.withGyro());
  EXPECT_EQ(rows, 30u);
  EXPECT_EQ(session.counts().fixes, 30u);
  const Estimate e = session.engine().estimate();
  EXPECT_NEAR(e.speed_mps, kSpeed, 1.0);
  EXPECT_LT(std::abs(std::remainder(e.heading_deg, 360.0)), 3.0) << e.heading_deg;
  EXPECT_NEAR(e.lat_deg, fixAt(29).lat_deg, 5.0 / 111200.0);
}

TEST(DriveSession, GivenAGyroSampleWhenItComesThenRowsArePerGyroSampleAndAFixAloneMakesNone) {
  DriveSession session({}, nullptr, known());
  EXPECT_FALSE(session.withGyro());
  EXPECT_TRUE(session.push(gyroInstant(0.0)));
  EXPECT_TRUE(session.withGyro());
  std::size_t gyro_rows = 0, fix_rows = 0;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.1 * k;
    gyro_rows += session.push(gyroInstant(t)) ? 1 : 0;
    if (k % 10 == 0) fix_rows += session.push(fixInstant(t)) ? 1 : 0;
  }
  EXPECT_EQ(gyro_rows, 100u);
  EXPECT_EQ(fix_rows, 0u) << "a fix between gyro samples is no gap to bridge";
}

TEST(DriveSession, GivenAGyroThatStopsWhenFixesGoOnThenTheyBridgeTheGapAndMakeRows) {
  DriveSession session({}, nullptr, known());
  for (int k = 0; k <= 50; ++k) session.push(gyroInstant(0.1 * k));
  // the gyro stops at 5 s; fixes at 6..10 s bridge the gap, each a row
  std::size_t rows = 0;
  for (int t = 6; t <= 10; ++t) rows += session.push(fixInstant(t)) ? 1 : 0;
  EXPECT_EQ(rows, 5u);
  EXPECT_EQ(session.engine().diagnostics().samples.gyro_gaps_bridged, 1u);
}

TEST(DriveSession, GivenAnOutageWhenFixesComeInItThenTheyAreWithheldCountedAndSaidInTheRow) {
  DriveSessionSettings s = known();
  s.gps_outages = {{5.0, 10.0}};
  DriveSession session({}, nullptr, s);
  for (int i = 0; i < 5; ++i) session.push(fixInstant(i));
  (void)session.takeRowStatus();
  EXPECT_TRUE(session.push(fixInstant(5)));  // a row still: the car moved on
  EXPECT_EQ(session.takeRowStatus().gps, "withheld");
  for (int i = 6; i < 15; ++i) session.push(fixInstant(i));
  EXPECT_EQ(session.counts().fixes_withheld, 5u);
  EXPECT_EQ(session.counts().fixes, 10u);
}

TEST(DriveSession, GivenAnInstantWithoutASampleWhenPushedWithoutAGyroThenItIsNoStep) {
  DriveSession session({}, nullptr, known());
  session.push(fixInstant(0));
  const std::size_t steps = session.engine().diagnostics().samples.steps_without_gyro;
  DriveInstant empty;
  empty.time_s = 0.5;  // a drive-log row of truth only
  EXPECT_FALSE(session.push(empty));
  EXPECT_EQ(session.engine().diagnostics().samples.steps_without_gyro, steps);
}

TEST(DriveSession, GivenADriveLogWithADistanceSensorWhenKnownThenTheFixesSpeedIsNotUsed) {
  // GIVEN inputs known to have an odometer that reads nothing yet (the car stands)
  DriveSession session({}, nullptr, known());
  session.setInputs({false, true});
  for (int i = 0; i < 20; ++i) session.push(fixInstant(i));
  // THEN the fixes' speed moved nothing: the dead reckoning has no distance
  const EastNorth dr = session.engine().deadReckoned();
  EXPECT_LT(std::hypot(dr.east_m, dr.north_m), 1.0);
}

}  // namespace
}  // namespace nav::fusion
