// Faults a car really has, on the bundled 30-minute Monaco sample drive with GPS on: a stuck
// speed sensor, a stuck odometer, a gyro that stops for 30 s, a GPS receiver 500 m off for
// 10 s, an odometer that jumps 2.5 km (issue 15).
#include <gtest/gtest.h>

#include <fstream>

#include "drive_faults.hpp"
#include "run_command.hpp"

namespace nav {
namespace {
using test::Fault;
using test::navigator;
using test::numberAt;
using test::runJson;
using test::TempDir;

std::string sampleDrive() {
  return std::string(NAV_SOURCE_DIR) + "/data/sample/monaco_drive.csv.gz";
}

struct FaultRun {
  nlohmann::json json;
  double heading_rms_deg = 0.0, position_max_m = 0.0;
};

class Faults : public ::testing::Test {
 protected:
  FaultRun replay(const std::string& drive, const char* name) {
    const auto r =
        runJson(navigator() + " run --quiet --json --drive " + drive + " --out " + track());
    EXPECT_EQ(r.exit_code, 0) << r.errors;
    FaultRun f;
    f.json = r.json;
    f.heading_rms_deg = numberAt(r.json, "/truth/heading_error_deg/rms");
    f.position_max_m = numberAt(r.json, "/truth/position_error_m/max");
    std::printf("[monaco sample, %s] heading RMS %.3f deg, position max %.2f m\n", name,
                f.heading_rms_deg, f.position_max_m);
    return f;
  }
  FaultRun withFault(Fault fault, double from_s, double to_s, const char* name) {
    const std::string drive = dir_.file("faulty.csv");
    test::injectFault(sampleDrive(), drive, fault, from_s, to_s);
    return replay(drive, name);
  }
  std::string track() const { return dir_.file("track.csv"); }
  TempDir dir_;
};

TEST_F(Faults, GivenTheUnalteredSampleWhenReplayedThenTheBaselineHolds) {
  const FaultRun f = replay(sampleDrive(), "no fault");
  EXPECT_LE(f.heading_rms_deg, 0.2);
  EXPECT_LE(f.position_max_m, 10.0);
}

TEST_F(Faults, GivenTheSpeedSensorStuckAtZeroForFiveMinutesWhenReplayedThenHeadingAndPositionHold) {
  const FaultRun f = withFault(Fault::kSpeedStuckAtZero, 600.0, 900.0, "speed stuck at 0");
  EXPECT_LE(f.heading_rms_deg, 2.0);
  EXPECT_LE(f.position_max_m, 30.0);
}

TEST_F(Faults, GivenSpeedAndOdometerStuckForFiveMinutesWhenReplayedThenTheDistanceComesFromGps) {
  const FaultRun f =
      withFault(Fault::kDistanceStuckAtZero, 600.0, 900.0, "speed and odometer stuck");
  EXPECT_LE(f.heading_rms_deg, 2.0);
  EXPECT_LE(f.position_max_m, 30.0);
  EXPECT_EQ(numberAt(f.json, "/distance/sensor_stuck"), 1.0);
  EXPECT_GT(numberAt(f.json, "/distance/from_gps_s"), 280.0);
  EXPECT_LE(numberAt(f.json, "/distance/from_gps_s"), 300.0);
}

TEST_F(Faults, GivenAThirtySecondGyroGapWhenReplayedThenRowsKeepComingAndThePositionHolds) {
  const FaultRun f = withFault(Fault::kGyroGap, 600.0, 630.0, "30-s gyro gap");
  EXPECT_LE(f.position_max_m, 20.0);
  EXPECT_LE(f.heading_rms_deg, 2.0);
  EXPECT_EQ(numberAt(f.json, "/samples/gyro_gaps_bridged"), 1.0);
  // Every drive-log row from the gyro's first missed sample on has a track row.
  std::ifstream in(track());
  std::string line;
  int in_gap = 0;
  while (std::getline(in, line)) {
    const double t = std::atof(line.c_str());
    in_gap += t >= 600.05 && t < 630.0;
  }
  EXPECT_EQ(in_gap, 299);
  EXPECT_EQ(numberAt(f.json, "/track_rows"), 17999.0);  // of 18000 rows: all but the gap's first
}

TEST_F(Faults, GivenAFiveHundredMetreGpsJumpForTenSecondsWhenReplayedThenItIsRejectedThroughout) {
  const FaultRun f = withFault(Fault::kGpsJump, 600.0, 610.0, "500-m GPS jump for 10 s");
  EXPECT_LE(f.position_max_m, 15.0);
  EXPECT_EQ(numberAt(f.json, "/gps/resets"), 0.0);
  // Refused by the consensus of the fixes (a step from the dead-reckoned path and back), or,
  // past it, held off by the filter's own jump rule: 10 s of fixes at 1 Hz.
  EXPECT_GE(numberAt(f.json, "/gps/refused_inconsistent") + numberAt(f.json, "/gps/rejected_jump"),
            9.0);
}

TEST_F(Faults, GivenAnOdometerJumpOfTwoAndAHalfKilometresWhenReplayedThenTheStepIsRefused) {
  const FaultRun f = withFault(Fault::kOdometerJump, 600.0, 1e9, "odometer jumps 2.5 km");
  EXPECT_LE(f.position_max_m, 15.0);
  EXPECT_EQ(numberAt(f.json, "/samples/skipped"), 1.0);
}

}  // namespace
}  // namespace nav
