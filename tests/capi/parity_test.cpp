// One drive session behind every way in (issue 24): the same drive log through `navigator run`,
// `navigator live --sensors`, the C ABI and Python gives the same track and the same route, for
// a log with a gyro and for a GPS-only log; a GPS-only client of the C ABI follows the car.
#include "navigator/navigator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"
#include "test_inputs.hpp"
#include "track_compare.hpp"

namespace nav::test {
namespace {

/// Rows of the C program's (or Python's) full-precision track equal TRACK.csv's rounded ones:
/// count and each value within half the last digit TRACK.csv writes.
void expectSameTrack(const Rows& full, const Rows& track, const char* who) {
  ASSERT_EQ(full.size(), track.size()) << who;
  for (std::size_t i = 0; i < track.size(); ++i) {
    for (int k = 0; k < 7; ++k) expectSameAsTrack(full[i][k], track[i][k], who, i);
    if (::testing::Test::HasFailure()) return;
  }
}

/// The RAV4 log's fixes (and truth) only: what a phone or a gpsd-only head unit has.
std::string gpsOnlyLog(const std::string& path) {
  const Rows rows = csvRows(dataPath("rav4_i280.csv"), true);
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < rows[0].size(); ++k) col[rows[0][k]] = k;
  const std::vector<std::string> keep = {"time_s",        "gps_lat_deg",    "gps_lon_deg",
                                         "gps_speed_mps", "gps_course_deg", "gps_alt_m",
                                         "true_lat_deg",  "true_lon_deg",   "true_heading_deg"};
  std::ofstream out(path);
  out << "# drive-log v1\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const std::size_t c = col.at(keep[k]);
      out << (k ? "," : "") << (c < rows[i].size() ? rows[i][c] : "");
    }
    out << '\n';
  }
  return path;
}

class Parity : public ::testing::Test {
 protected:
  /// `run --causal` (live has no hindsight: it writes each row once) and `live --sensors` on
  /// `drive` with `cfg`, into run.csv and live.csv; their TRACK lines, which must be the same.
  void runAndLive(const std::string& drive, const std::string& cfg) {
    const CommandResult run = runCommand(navigator() + " run --quiet --causal --drive " + drive +
                                         " --config " + cfg + " --out " + dir_.file("run.csv"));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const CommandResult live = runCommand(navigator() + " live --quiet --sensors " + drive +
                                          " --config " + cfg + " --out " + dir_.file("live.csv"));
    ASSERT_EQ(live.exit_code, 0) << live.output;
  }
  TempDir dir_;
};

/// A TRACK.csv's lines (the header first).
std::vector<std::string> trackLines(const std::string& path) {
  std::istringstream in(readFile(path));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

CommandResult cReplay(const std::string& drive, const std::string& out, const std::string& cfg) {
  return runCommand(std::string(NAV_CAPI_REPLAY_EXE) + " " + drive + " " + out + " - " + cfg);
}

CommandResult pyReplay(const std::string& drive, const std::string& out, const std::string& cfg) {
  return runCommand("(" NAV_PYTHON_ENV "NAVIGATOR_LIBRARY=" + std::string(NAV_LIBNAVIGATOR) +
                    " PYTHONPATH=" NAV_PYTHON_DIR " python3 " NAV_PYTHON_DIR
                    "/examples/replay_drive.py " +
                    drive + " " + out + " --config " + cfg + ")");
}

TEST_F(Parity, GivenTheRav4LogWithAGyroWhenRunAndLiveReplayItThenTheirTracksAreTheSameText) {
  // GIVEN the real RAV4 log (gyro, compass, speed, GPS) and one config for both
  const std::string drive = dataPath("rav4_i280.csv");
  const std::string cfg = dir_.write("rav4.conf", "declination_deg = 12.81\n");
  // WHEN `run --causal` and `live --sensors` replay it
  ASSERT_NO_FATAL_FAILURE(runAndLive(drive, cfg));
  // THEN row for row the same TRACK text (the C ABI's and Python's: capi_test.cpp)
  const auto run = trackLines(dir_.file("run.csv")), lv = trackLines(dir_.file("live.csv"));
  ASSERT_EQ(run.size(), 6257u);
  ASSERT_EQ(lv.size(), run.size());
  for (std::size_t i = 0; i < run.size(); ++i) ASSERT_EQ(lv[i], run[i]) << "row " << i;
}

TEST_F(Parity, GivenAGpsOnlyLogWhenRunLiveTheCAbiAndPythonReplayItThenOneTrackAndItFollowsTheCar) {
  // GIVEN the RAV4 drive's fixes alone (no gyro, compass or speed sensor)
  const std::string drive = gpsOnlyLog(dir_.file("gps_only.csv"));
  const std::string cfg = dir_.write("g.conf", "declination_deg = 12.81\n");
  // WHEN run, live, the C program and Python replay it
  ASSERT_NO_FATAL_FAILURE(runAndLive(drive, cfg));
  const CommandResult c = cReplay(drive, dir_.file("c.csv"), cfg);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const CommandResult py = pyReplay(drive, dir_.file("py.csv"), cfg);
  ASSERT_EQ(py.exit_code, 0) << py.output;
  // THEN live writes the run's TRACK text, and the C ABI's and Python's values are its rows
  const auto run_lines = trackLines(dir_.file("run.csv"));
  const auto live_lines = trackLines(dir_.file("live.csv"));
  ASSERT_GT(run_lines.size(), 300u);  // a row per fix
  ASSERT_EQ(live_lines.size(), run_lines.size());
  for (std::size_t i = 0; i < run_lines.size(); ++i) {
    ASSERT_EQ(live_lines[i], run_lines[i]) << "row " << i;
  }
  const Rows run = csvRows(dir_.file("run.csv"));
  expectSameTrack(csvRows(dir_.file("c.csv")), run, "C ABI");
  EXPECT_EQ(readFile(dir_.file("py.csv")), readFile(dir_.file("c.csv")));
  // AND the C ABI's estimate follows the car: within 10 m and 5 deg of the truth after 10 s
  // (truth: the log's reference rows, the nearest in time; metres by an equirectangular
  // projection, exact to far below a metre over these distances)
  const Rows truth_rows = csvRows(dataPath("rav4_i280.csv"));
  std::vector<std::array<double, 4>> truth;  // t, lat, lon, heading
  for (std::size_t i = 0; i < truth_rows.size(); ++i) {
    const auto& r = truth_rows[i];
    if (r.size() > 12 && !r[10].empty())
      truth.push_back({num(r[0]), num(r[10]), num(r[11]), num(r[12])});
  }
  ASSERT_GT(truth.size(), 1000u);
  const Rows capi = csvRows(dir_.file("c.csv"));
  double worst_m = 0.0, worst_deg = 0.0;
  std::size_t compared = 0, k = 0;
  for (std::size_t i = 0; i < capi.size(); ++i) {
    const double t = num(capi[i][0]);
    if (t < 10.0) continue;
    while (k + 1 < truth.size() && std::abs(truth[k + 1][0] - t) <= std::abs(truth[k][0] - t)) ++k;
    if (std::abs(truth[k][0] - t) > 0.1) continue;
    const double lat = num(capi[i][1]), lon = num(capi[i][2]), hdg = num(capi[i][3]);
    ASSERT_TRUE(std::isfinite(lat) && std::isfinite(hdg)) << "t " << t;
    const double north = (lat - truth[k][1]) * 111132.0;
    const double east = (lon - truth[k][2]) * 111320.0 * std::cos(truth[k][1] * M_PI / 180.0);
    worst_m = std::max(worst_m, std::hypot(north, east));
    const double dh = std::remainder(hdg - truth[k][3], 360.0);
    worst_deg = std::max(worst_deg, std::abs(dh));
    ++compared;
  }
  std::printf("GPS-only C ABI vs truth after 10 s: %zu rows, worst %.2f m, %.2f deg\n", compared,
              worst_m, worst_deg);
  EXPECT_GT(compared, 450u);  // 483 fixes after 10 s have a reference row within 0.1 s
  EXPECT_LT(worst_m, 10.0);
  EXPECT_LT(worst_deg, 5.0);
}

TEST_F(Parity, GivenTheMonacoSampleAndMapWhenRunAndLiveReplayItThenTheRouteIsTheSame) {
  // GIVEN the bundled Monaco sample and its map
  const std::string map = dir_.file("monaco.gpkg"), drive = dir_.file("monaco.csv");
  ASSERT_TRUE(monacoMapAndSample(map, drive));
  const std::string cfg = dir_.write("m.conf", "declination_deg = 1.5\n");
  // WHEN run and live replay it with the map and write their routes
  ASSERT_EQ(runCommand(navigator() + " run --quiet --causal --drive " + drive + " --map " + map +
                       " --config " + cfg + " --out " + dir_.file("run.csv") + " --route-out " +
                       dir_.file("run_route.csv"))
                .exit_code,
            0);
  const CommandResult live = runCommand(
      navigator() + " live --quiet --sensors " + drive + " --map " + map + " --config " + cfg +
      " --out " + dir_.file("live.csv") + " --route-out " + dir_.file("live_route.csv"));
  ASSERT_EQ(live.exit_code, 0) << live.output;
  // THEN the same route and the same track
  const std::string route = readFile(dir_.file("run_route.csv"));
  EXPECT_GT(std::count(route.begin(), route.end(), '\n'), 20);
  EXPECT_EQ(readFile(dir_.file("live_route.csv")), route);
  EXPECT_EQ(readFile(dir_.file("live.csv")), readFile(dir_.file("run.csv")));
}

}  // namespace
}  // namespace nav::test
