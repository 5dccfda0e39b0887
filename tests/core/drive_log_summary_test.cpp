#include "nav/core/drive_log_summary.hpp"

#include <gtest/gtest.h>

namespace nav {

TEST(DriveLogSummary, GivenA10HzGyroWithOneGapWhenSummarisedThenRateAndGapReported) {
  DriveLogSummary s(1.0);
  DriveLogRow row;
  for (int i = 0; i <= 100; ++i) {
    if (i > 40 && i < 60) continue;  // a 2 s gap after 4.0 s
    row.clearAll();
    row.set(DriveColumn::kTime, 0.1 * i);
    row.set(DriveColumn::kYawRate, i == 70 ? 5000.0 : 1.0);
    if (i % 10 == 0) {
      row.set(DriveColumn::kGpsLat, 0.0);
      row.set(DriveColumn::kGpsLon, 0.0);
    }
    s.add(row);
  }
  const SensorStats& g = s.sensor(DriveSensor::kGyro);
  EXPECT_EQ(g.count, 82u);
  EXPECT_NEAR(s.durationS(), 10.0, 1e-9);
  EXPECT_EQ(g.gaps, 1u);
  EXPECT_NEAR(g.longest_gap_s, 2.0, 1e-9);
  EXPECT_NEAR(g.first_gaps.at(0).start_s, 4.0, 1e-9);
  EXPECT_NEAR(g.meanRateHz(), 8.1, 1e-9);
  EXPECT_EQ(s.anomalies().yaw_rate, 1u);
  EXPECT_EQ(s.anomalies().gps, s.sensor(DriveSensor::kGps).count);  // all at 0,0
  EXPECT_EQ(s.sensor(DriveSensor::kCompass).count, 0u);
}

}  // namespace nav
