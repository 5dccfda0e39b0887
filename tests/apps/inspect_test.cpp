// navigator inspect on the real RAV4 log and on broken files.
#include <gtest/gtest.h>

#include <regex>

#include "run_command.hpp"

namespace nav {
namespace {
using test::capturedNumber;
using test::dataPath;
using test::navigator;
using test::runCommand;
using test::TempDir;

double rateOf(const std::string& out, const std::string& sensor) {
  std::smatch m;
  const std::regex re("\\n  " + sensor + " +([0-9]+) samples +([0-9.]+) Hz");
  if (!std::regex_search(out, m, re)) return -1.0;
  return std::stod(m[2]);
}
}  // namespace

TEST(InspectRav4, GivenTheRealRav4LogWhenInspectedThenDurationAndSensorRatesMatchTheSource) {
  const auto r = runCommand(navigator() + " inspect " + dataPath("rav4_i280.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("duration: ([0-9.]+) s")));
  EXPECT_NEAR(std::stod(m[1]), 60.0, 0.5);
  EXPECT_NEAR(rateOf(r.output, "gyro"), 104.0, 1.0);
  EXPECT_NEAR(rateOf(r.output, "compass"), 10.0, 0.3);
  EXPECT_NEAR(rateOf(r.output, "speed"), 83.0, 1.0);
  EXPECT_NEAR(rateOf(r.output, "gps"), 10.0, 0.5);
  EXPECT_NE(r.output.find("anomalies: 0"), std::string::npos);
}

struct CliBad {
  const char* name;
  const char* text;
  int line;
};

class InspectBadFile : public ::testing::TestWithParam<CliBad> {};

TEST_P(InspectBadFile, GivenABrokenDriveLogWhenInspectedThenExit2AndTheLineIsNamed) {
  TempDir dir;
  const std::string path = dir.write("bad.csv", GetParam().text);
  const auto r = runCommand(navigator() + " inspect " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(path + ":" + std::to_string(GetParam().line) + ":"), std::string::npos)
      << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    AllCases, InspectBadFile,
    ::testing::Values(CliBad{"no_time", "# drive-log v1\nspeed_mps\n1\n", 2},
                      CliBad{"not_number", "time_s,speed_mps\n0,1\n1,fast\n", 3},
                      CliBad{"nan", "# x\ntime_s,speed_mps\n0,1\n# y\n1,NaN\n", 5},
                      CliBad{"inf", "time_s,speed_mps\n0,-inf\n", 2},
                      CliBad{"backwards", "time_s,speed_mps\n5,1\n4,1\n", 3},
                      CliBad{"cells", "time_s,speed_mps\n0\n", 2},
                      CliBad{"quoting", "time_s,speed_mps\n0,\"1\"2\n", 2},
                      CliBad{"half_pair", "time_s,gps_lat_deg,gps_lon_deg\n0,1,\n", 2}),
    [](const ::testing::TestParamInfo<CliBad>& i) { return std::string(i.param.name); });

TEST(Inspect, GivenUnknownColumnsWhenInspectedThenReportedAndIgnored) {
  TempDir dir;
  const auto path = dir.write("u.csv", "time_s,wiper,speed_mps\n0,1,2\n1,1,2\n");
  const auto r = runCommand(navigator() + " inspect " + path);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("ignoring unknown columns: wiper"), std::string::npos) << r.output;
}

TEST(Inspect, GivenAGzipCompressedLogWhenInspectedThenTheSameAsPlainAndATruncatedOneFailsNamed) {
  TempDir dir;
  const std::string gz = dir.file("rav4.csv.gz");
  ASSERT_EQ(runCommand("gzip -9 -c " + dataPath("rav4_i280.csv") + " > " + gz).exit_code, 0);
  const auto plain = runCommand(navigator() + " inspect " + dataPath("rav4_i280.csv"));
  const auto packed = runCommand(navigator() + " inspect " + gz);
  ASSERT_EQ(packed.exit_code, 0) << packed.output;
  // Everything after the first line (which names the file) is the same.
  EXPECT_EQ(packed.output.substr(packed.output.find('\n')),
            plain.output.substr(plain.output.find('\n')));
  const std::string cut = dir.file("cut.csv.gz");
  ASSERT_EQ(runCommand("head -c $(( $(stat -c %s " + gz + ") / 2 )) " + gz + " > " + cut).exit_code,
            0);
  const auto r = runCommand(navigator() + " inspect " + cut);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(cut + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
}

TEST(InspectTrace, GivenARealGpxTraceWhenInspectedThenFixesTimeSpanAndDistanceAreGiven) {
  const auto r = runCommand(navigator() + " inspect " + dataPath("kubicka/00000000.gpx"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("gps trace: "), std::string::npos) << r.output;
  EXPECT_EQ(capturedNumber(r.output, "fixes: ([0-9]+)"), 1500.0);
  EXPECT_NEAR(capturedNumber(r.output, "Z, ([0-9.]+) s, mean interval"), 1499.0, 0.01);
  EXPECT_NEAR(capturedNumber(r.output, "distance along the fixes: ([0-9.]+) km"), 37.0, 0.1);
  // GraphHopper's Istanbul trace: every point carries the same time.
  const auto same = runCommand(navigator() + " inspect " + dataPath("graphhopper/issue-13.gpx"));
  EXPECT_NE(same.output.find("all 29 fixes share one timestamp"), std::string::npos) << same.output;
}

TEST(InspectTrace, GivenABrokenGpxWhenInspectedThenExit2WithItsLine) {
  TempDir dir;
  const std::string bad = dir.write("bad.gpx",
                                    "<?xml version=\"1.0\"?>\n<gpx><trk><trkseg>\n"
                                    "<trkpt lat=\"1\" lon=\"2\"></trkseg>\n");
  const auto r = runCommand(navigator() + " inspect " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(bad + ":3:"), std::string::npos) << r.output;
}

}  // namespace nav
