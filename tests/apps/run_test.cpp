// navigator run on the real RAV4 log and on a simulated drive.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "nav/sim/drive_simulator.hpp"
#include "run_command.hpp"

namespace nav {
namespace {
using test::capturedNumber;
using test::dataPath;
using test::navigator;
using test::numberAt;
using test::runCommand;
using test::runJson;
using test::TempDir;

std::size_t lines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  std::string l;
  while (std::getline(in, l)) ++n;
  return n;
}
}  // namespace

TEST(
    RunRav4,
    GivenTheRealRav4LogWithGps20To50sWithheldWhenReplayedThenCompassKeptOutHeadingWithin2DegAndDriftUnder2Percent) {
  TempDir dir;
  const std::string track = dir.file("track.csv");
  const auto r =
      runJson(navigator() + " run --json --drive " + dataPath("rav4_i280.csv") + " --out " + track +
              " --date 2018-08-02 --gps-outage 20:50 --score-after 2");
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  std::printf("[RAV4] %s\n", r.json.dump().c_str());
  // One row per gyro sample (6256) plus the header.
  EXPECT_EQ(lines(track), 6257u);
  // The raw compass (hard iron 7x the field, no turns) is never fused into the heading.
  EXPECT_EQ(numberAt(r.json, "/compass/readings"), 592.0);
  EXPECT_EQ(numberAt(r.json, "/compass/fused"), 0.0);
  EXPECT_TRUE(r.json["compass"]["calibrated_at_s"].is_null());
  EXPECT_LT(numberAt(r.json, "/truth/heading_error_deg/max"), 2.0);
  EXPECT_GT(numberAt(r.json, "/truth/outages/0/distance_m"), 400.0);
  EXPECT_LT(numberAt(r.json, "/truth/outages/0/drift_fraction"), 0.02);
  // CAN speed reads ~0.8 % low: the odometer scale is learned from GPS speed.
  EXPECT_NEAR(numberAt(r.json, "/calibration/odometer_scale"), 1.008, 0.004);
  // Its reported uncertainty holds: errors within 3 sd nearly always.
  EXPECT_GT(numberAt(r.json, "/truth/heading_consistency/within_3sd"), 0.95);
  EXPECT_GT(numberAt(r.json, "/truth/position_consistency/within_3sd"), 0.95);
}

TEST(RunSimulated, GivenASimulatedUrbanDriveWhenReplayedThenHeadingRmsUnder1DegAndTrackComplete) {
  TempDir dir;
  const std::string drive = dir.file("sim.csv");
  sim::SimulatedDriveConfig cfg;
  cfg.duration_s = 900.0;
  cfg.gyro.bias_dps = 0.2;
  cfg.compass.off_x_ut = 4.0;
  cfg.compass.off_y_ut = -6.0;
  cfg.compass.declination_deg = -7.4;
  {
    std::ofstream out(drive);
    sim::writeSimulatedDrive(cfg, out);
  }
  const std::string track = dir.file("track.csv");
  const auto r = runJson(navigator() + " run --json --drive " + drive + " --out " + track +
                         " --declination-deg -7.4 --gps-outage 400:700 --geojson " +
                         dir.file("t.json") + " --gpx " + dir.file("t.gpx"));
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  std::printf("[simulated] %s\n", r.json.dump().c_str());
  EXPECT_EQ(lines(track), 9001u);
  EXPECT_LT(numberAt(r.json, "/truth/heading_error_deg/rms"), 1.0);
  EXPECT_LT(numberAt(r.json, "/truth/outages/0/drift_fraction"), 0.02);
  std::ifstream json(dir.file("t.json"));
  std::string text((std::istreambuf_iterator<char>(json)), {});
  EXPECT_NE(text.find("\"FeatureCollection\""), std::string::npos);
  EXPECT_NE(text.find("\"LineString\""), std::string::npos);
  EXPECT_GT(lines(dir.file("t.gpx")), 800u);
}

TEST(Run, GivenGpsOffAndNoStartWhenReplayedThenHeadingRunsAndPositionColumnsStayEmpty) {
  TempDir dir;
  const std::string track = dir.file("track.csv");
  const auto r = runCommand(navigator() + " run --quiet --gps off --drive " +
                            dataPath("rav4_i280.csv") + " --out " + track);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(track);
  std::string header, row;
  std::getline(in, header);
  for (int i = 0; i < 3000; ++i) std::getline(in, row);
  // time_s,lat_deg,lon_deg,heading_deg,...: lat and lon empty, heading present.
  EXPECT_EQ(row.find(",,,"), row.find(',')) << row;
  EXPECT_NE(r.output.find("declination 0 assumed"), std::string::npos);
}

TEST(Run, GivenAStartPositionAndNoGpsWhenReplayedThenTrackStartsThere) {
  TempDir dir;
  const std::string track = dir.file("track.csv");
  const auto r = runCommand(navigator() + " run --gps off --start 37.721,-122.4723,1.4 --drive " +
                            dataPath("rav4_i280.csv") + " --out " + track);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(track);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(row.find(",37.72100000,-122.47230000,"), std::string::npos) << row;
}

TEST(Run, GivenABrokenDriveWhenReplayedThenExit2AndNoOutputLeft) {
  TempDir dir;
  const std::string drive = dir.write("bad.csv", "time_s,yaw_rate_dps\n0,1\n0.1,2\n0.2,nan\n");
  const std::string track = dir.file("track.csv");
  const auto r = runCommand(navigator() + " run --drive " + drive + " --out " + track);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(drive + ":4:"), std::string::npos) << r.output;
  EXPECT_EQ(runCommand("ls " + dir.path()).output, "bad.csv\n");
}

TEST(Run, GivenBadOptionsWhenRunThenExit2WithTheReason) {
  auto r = runCommand(navigator() + " run --drive x.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--out is required"), std::string::npos);
  r = runCommand(navigator() + " run --drive x.csv --out y.csv --gps-outage 5:2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("A:B"), std::string::npos);
  r = runCommand(navigator() + " run --drive x.csv --out y.csv --compass-axes x,x");
  EXPECT_EQ(r.exit_code, 2);
  TempDir dir;
  const auto cfg = dir.write("c.conf", "gyro_sign = -1\nwobble = 3\n");
  r = runCommand(navigator() + " run --drive " + dataPath("rav4_i280.csv") + " --out " +
                 dir.file("t.csv") + " --config " + cfg);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(cfg + ":2: unknown setting 'wobble'"), std::string::npos) << r.output;
}

TEST(
    RunWarmStart,
    GivenTheStateOfAnEarlierDriveWhenTheNextStartsWithoutGpsThenItStartsFromThatCalibrationAndPosition) {
  TempDir dir;
  const std::string state = dir.file("car.state");
  const std::string base = navigator() + " run --quiet --date 2018-08-02 --drive " +
                           dataPath("rav4_i280.csv") + " --state " + state + " --out ";
  auto r = runCommand(base + dir.file("t1.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no state file"), std::string::npos);  // first drive: cold start
  std::ifstream in(state);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const double bias = capturedNumber(text, "gyro_bias_dps = ([-0-9.]+)");
  const double lat = capturedNumber(text, "lat_deg = ([-0-9.]+)");
  EXPECT_NEAR(bias, -0.03, 0.01);  // the RAV4 gyro's bias (data README: about -0.03 deg/s)
  EXPECT_LT(std::abs(capturedNumber(text, "gyro_scale_error = ([-0-9.]+)")), 0.05);
  r = runCommand(base + dir.file("t2.csv") + " --gps off");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warm start from the state file"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("declination 0 assumed"),
            std::string::npos);  // WMM at the state's position
  std::ifstream t2(dir.file("t2.csv"));
  std::string header, row;
  std::getline(t2, header);
  std::getline(t2, row);
  // time_s, lat_deg, ...: the first row is where the last drive ended, with its bias.
  EXPECT_NEAR(std::stod(row.substr(row.find(',') + 1)), lat, 1e-7) << row;
  EXPECT_NE(row.find(",dr,"), std::string::npos) << row;
  // A corrupt state file: a warning and a cold start, never a failure.
  runCommand("echo garbage > " + state);
  r = runCommand(base + dir.file("t3.csv"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("not a navigator state file"), std::string::npos) << r.output;
}

TEST(EvalTrack, GivenATrackAndItsDriveWhenEvaluatedThenTheScoresAreThoseRunPrinted) {
  TempDir dir;
  const std::string track = dir.file("t.csv");
  const auto r =
      runCommand(navigator() + " run --quiet --date 2018-08-02 --gps-outage 20:50 " +
                 "--score-after 2 --drive " + dataPath("rav4_i280.csv") + " --out " + track);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto e = runCommand(navigator() + " eval --track " + track + " --drive " +
                            dataPath("rav4_i280.csv") + " --outage 20:50 --score-after 2");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  for (const char* pattern : {"heading error: RMS ([0-9.]+)", "position error: RMS ([0-9.]+)",
                              "end error ([0-9.]+) m", "worst ([0-9.]+) m"}) {
    EXPECT_NEAR(capturedNumber(e.output, pattern), capturedNumber(r.output, pattern), 0.01)
        << pattern << '\n'
        << e.output;
  }
  const auto j = runCommand(navigator() + " eval --json --track " + track + " --drive " +
                            dataPath("rav4_i280.csv") + " --outage 20:50");
  ASSERT_EQ(j.exit_code, 0) << j.output;
  EXPECT_NE(j.output.find("\"drift_fraction\": 0.006"), std::string::npos) << j.output;
}

TEST(EvalTrack, GivenNoPairOrABrokenTrackWhenEvaluatedThenExit2WithTheProblem) {
  TempDir dir;
  const auto none = runCommand(navigator() + " eval --json");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.output.find("give --route"), std::string::npos) << none.output;
  const std::string bad =
      dir.write("bad.csv", "time_s,lat_deg,lon_deg,heading_deg\n0,1,2,3\n1,1,2,north\n");
  const auto e =
      runCommand(navigator() + " eval --track " + bad + " --drive " + dataPath("rav4_i280.csv"));
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.output.find(bad + ":3: 'north' is not a finite number"), std::string::npos)
      << e.output;
}

}  // namespace nav
