// navigator run on real drives where dead reckoning matters: Berlin Potsdamer Platz (a real car's
// yaw rate and speed, urban-canyon GPS with a median error of 28 m, no compass, no GPS course),
// the same drive and the bundled sample with the yaw rate negated (the sign check), and a
// simulated drive reduced to positions only (no course, no speed from the receiver).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "nav/core/local_frame.hpp"
#include "run_command.hpp"

namespace nav {
namespace {
using test::dataPath;
using test::navigator;
using test::numberAt;
using test::runCommand;
using test::runJson;
using test::TempDir;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string join(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s;
}

/// Copies a drive log (plain or gzip), dropping the columns named in `drop` and negating the
/// one named `negate` (if any). Comment lines are kept.
void rewriteDrive(const std::string& in_path, const std::string& out_path,
                  const std::set<std::string>& drop, const std::string& negate = "") {
  const std::string text = runCommand("zcat -f '" + in_path + "'").output;
  std::istringstream in(text);
  std::ofstream out(out_path);
  std::string line;
  std::vector<bool> keep;
  int negate_col = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out << line << '\n';
      continue;
    }
    std::vector<std::string> f = split(line);
    if (keep.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        keep.push_back(drop.count(f[i]) == 0);
        if (f[i] == negate) negate_col = static_cast<int>(i);
      }
    } else if (negate_col >= 0 && !f[static_cast<std::size_t>(negate_col)].empty()) {
      auto& v = f[static_cast<std::size_t>(negate_col)];
      v = std::to_string(-std::stod(v));
    }
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < f.size() && i < keep.size(); ++i) {
      if (keep[i]) kept.push_back(f[i]);
    }
    out << join(kept) << '\n';
  }
}

/// The raw GPS fixes' horizontal RMS error against the drive's truth columns, metres.
double rawGpsRmsM(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> h = split(line);
  const auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (h[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t lat = col("gps_lat_deg"), lon = col("gps_lon_deg");
  const std::size_t tlat = col("true_lat_deg"), tlon = col("true_lon_deg");
  double sum = 0.0;
  std::size_t n = 0;
  std::optional<LocalFrame> frame;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    if (f.size() <= std::max({lat, lon, tlat, tlon}) || f[lat].empty() || f[tlat].empty()) continue;
    const LatLon truth{std::stod(f[tlat]), std::stod(f[tlon])};
    if (!frame) frame.emplace(truth);
    const EastNorth e = frame->forward({std::stod(f[lat]), std::stod(f[lon])});
    const EastNorth t = frame->forward(truth);
    sum += std::pow(e.east_m - t.east_m, 2) + std::pow(e.north_m - t.north_m, 2);
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : std::nan("");
}

/// Rows of a TRACK.csv with a position (lat_deg not empty), and all rows.
std::pair<std::size_t, std::size_t> rowsWithPosition(const std::string& track) {
  std::ifstream in(track);
  std::string line;
  std::getline(in, line);
  std::size_t with = 0, all = 0;
  while (std::getline(in, line)) {
    ++all;
    const std::vector<std::string> f = split(line);
    if (f.size() > 1 && !f[1].empty()) ++with;
  }
  return {with, all};
}

std::string berlin() { return dataPath("berlin/berlin_potsdamer_platz.csv"); }

void printFigures(const char* what, const nlohmann::json& j) {
  std::printf(
      "[Berlin Potsdamer Platz, real, %s] heading RMS %.2f deg (>= 2 m/s), position RMS %.1f m; "
      "within 1/2/3 sd: heading %.1f/%.1f/%.1f %%, position %.1f/%.1f/%.1f %%; heading from "
      "%s at %.1f s\n",
      what, numberAt(j, "/truth/heading_error_deg/rms"), numberAt(j, "/truth/position_error_m/rms"),
      100 * numberAt(j, "/truth/heading_consistency/within_1sd"),
      100 * numberAt(j, "/truth/heading_consistency/within_2sd"),
      100 * numberAt(j, "/truth/heading_consistency/within_3sd"),
      100 * numberAt(j, "/truth/position_consistency/within_1sd"),
      100 * numberAt(j, "/truth/position_consistency/within_2sd"),
      100 * numberAt(j, "/truth/position_consistency/within_3sd"),
      j["heading"]["origin"].dump().c_str(), numberAt(j, "/heading/started_at_s"));
}

}  // namespace

TEST(RunBerlin,
     GivenTheRealBerlinDriveWithNoCompassNoCourseWhenReplayedThenHeadingFromGpsMotionBeatsRawGps) {
  TempDir dir;
  const std::string track = dir.file("track.csv");
  const auto r = runJson(navigator() + " run --quiet --json --drive " + berlin() + " --out " +
                         track + " --min-speed-mps 2 --score-after 60");
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  printFigures("forward filter", r.json);
  const double raw_m = rawGpsRmsM(berlin());
  std::printf("[Berlin Potsdamer Platz, real] raw GPS RMS %.1f m\n", raw_m);
  EXPECT_NEAR(raw_m, 34.5, 0.5);  // the data's README
  // The heading starts from the GPS motion (no compass, no course), early in the drive.
  EXPECT_EQ(r.json["heading"]["origin"], "GPS motion");
  EXPECT_LT(numberAt(r.json, "/heading/started_at_s"), 30.0);
  EXPECT_LE(numberAt(r.json, "/truth/heading_error_deg/rms"), 8.0);
  const auto [with_position, rows] = rowsWithPosition(track);
  EXPECT_GE(with_position * 100, rows * 95) << with_position << " of " << rows;
  EXPECT_LT(numberAt(r.json, "/truth/position_error_m/rms"), raw_m);
  // Honest uncertainty on a real drive: errors within 3 sd for >= 95 % of the samples.
  EXPECT_GE(numberAt(r.json, "/truth/heading_consistency/within_3sd"), 0.95);
  EXPECT_GE(numberAt(r.json, "/truth/position_consistency/within_3sd"), 0.95);
  // The gyro's sign is confirmed against the GPS motion, not flipped.
  EXPECT_EQ(r.json["sign_check"]["gyro"], "confirmed");
}

TEST(RunBerlin, GivenTheRealBerlinDriveWhenSmoothedThenHeadingUnder5DegAndPositionUnder08xRawGps) {
  TempDir dir;
  const auto r = runJson(navigator() + " run --quiet --json --smooth --drive " + berlin() +
                         " --out " + dir.file("track.csv") + " --min-speed-mps 2 --score-after 30");
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  printFigures("smoothed", r.json);
  EXPECT_EQ(r.json["smoothed"], true);
  EXPECT_LE(numberAt(r.json, "/truth/heading_error_deg/rms"), 5.0);
  EXPECT_LE(numberAt(r.json, "/truth/position_error_m/rms"), 0.8 * rawGpsRmsM(berlin()));
  EXPECT_GE(numberAt(r.json, "/truth/position_consistency/within_3sd"), 0.95);
}

// A log whose yaw rate counts left turns positive is caught against the GPS motion within the
// first minute of driving, and the warning names the flag.
TEST(RunSignCheck, GivenTheBerlinDriveAndTheSampleWithTheYawRateNegatedWhenReplayedThenWarned) {
  TempDir dir;
  const std::string sample = std::string(NAV_SOURCE_DIR) + "/data/sample/monaco_drive.csv.gz";
  for (const std::string& src : {berlin(), sample}) {
    const std::string flipped = dir.file("flipped.csv");
    rewriteDrive(src, flipped, {}, "yaw_rate_dps");
    const auto r = runJson(navigator() + " run --quiet --json --date 2026-12-13 --drive " +
                           flipped + " --out " + dir.file("t.csv"));
    ASSERT_EQ(r.exit_code, 0) << r.errors;
    std::printf("[%s, yaw rate negated] sign check: %s\n", src.c_str(),
                r.json["sign_check"].dump().c_str());
    EXPECT_EQ(r.json["sign_check"]["gyro"], "flipped") << src;
    EXPECT_LE(numberAt(r.json, "/sign_check/gyro_decided_at_s"), 60.0) << src;
    EXPECT_NE(r.errors.find("give --gyro-sign -1"), std::string::npos) << r.errors;
    // The compass (the sample has one) is not blamed for the gyro's sign.
    EXPECT_EQ(r.errors.find("--compass-axes"), std::string::npos) << r.errors;
  }
}

TEST(RunSignCheck, GivenTheSampleWithTheCompassYAxisNegatedWhenReplayedThenTheCompassIsNamed) {
  TempDir dir;
  const std::string flipped = dir.file("flipped.csv");
  rewriteDrive(std::string(NAV_SOURCE_DIR) + "/data/sample/monaco_drive.csv.gz", flipped, {},
               "mag_y");
  const auto r = runJson(navigator() + " run --quiet --json --date 2026-12-13 --drive " + flipped +
                         " --out " + dir.file("t.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  EXPECT_EQ(r.json["sign_check"]["gyro"], "confirmed");
  EXPECT_EQ(r.json["sign_check"]["compass_axes"], "flipped");
  EXPECT_NE(r.errors.find("give --compass-axes x,-y"), std::string::npos) << r.errors;
  EXPECT_EQ(r.errors.find("--gyro-sign"), std::string::npos) << r.errors;
}

// Positions only (a GPX trace, a pseudorange solution, a CAN log): no course, no receiver speed.
// The heading comes from the GPS motion and holds a 10-minute outage without a map.
class PositionsOnly : public ::testing::TestWithParam<int> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " + dataPath("osm/monaco.osm.pbf") +
                         " --out " + dir_->file("monaco.gpkg"))
                  .exit_code,
              0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* PositionsOnly::dir_ = nullptr;

TEST_P(PositionsOnly,
       GivenAGyroOnlyDriveWithPositionsOnlyWhenReplayedThenHeadingWithin30sAndOutageDriftUnder2) {
  const int seed = GetParam();
  const std::string full = dir_->file("full.csv"), drive = dir_->file("positions.csv");
  ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + dir_->file("monaco.gpkg") +
                       " --scenario gyro-only --duration 1800 --seed " + std::to_string(seed) +
                       " --out " + full)
                .exit_code,
            0);
  rewriteDrive(full, drive, {"gps_course_deg", "gps_speed_mps"});
  const auto r = runJson(navigator() + " run --quiet --json --drive " + drive + " --out " +
                         dir_->file("t.csv") + " --gps-outage 120:720 --config " +
                         std::string(NAV_SOURCE_DIR) + "/data/config/mems-gyro.conf");
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  std::printf(
      "[simulated Monaco gyro-only seed %d, positions only] heading from %s at %.1f s, heading "
      "RMS %.2f deg, 10-min outage drift %.2f %% of %.0f m; within 3 sd: heading %.1f %%, "
      "position %.1f %%\n",
      seed, r.json["heading"]["origin"].dump().c_str(), numberAt(r.json, "/heading/started_at_s"),
      numberAt(r.json, "/truth/heading_error_deg/rms"),
      100 * numberAt(r.json, "/truth/outages/0/drift_fraction"),
      numberAt(r.json, "/truth/outages/0/distance_m"),
      100 * numberAt(r.json, "/truth/heading_consistency/within_3sd"),
      100 * numberAt(r.json, "/truth/position_consistency/within_3sd"));
  EXPECT_EQ(r.json["gps"]["course_fused"], 0);
  EXPECT_EQ(r.json["heading"]["origin"], "GPS motion");
  EXPECT_LE(numberAt(r.json, "/heading/started_at_s"), 30.0);
  EXPECT_LE(numberAt(r.json, "/truth/outages/0/drift_fraction"), 0.02);
  EXPECT_GE(numberAt(r.json, "/truth/heading_consistency/within_3sd"), 0.99);
}

// The real RAV4 as a phone on a dashboard would log it without the GPS course: CAN speed, yaw
// rate, GPS positions (and its receiver's speed dropped too, and the compass, which is raw).
TEST(RunRav4PositionsOnly,
     GivenTheRav4LogWithoutCourseCompassOrGpsSpeedWhenReplayedThenHeadingFromMotionAndDriftUnder2) {
  TempDir dir;
  const std::string drive = dir.file("rav4_positions.csv");
  rewriteDrive(dataPath("rav4_i280.csv"), drive,
               {"gps_course_deg", "gps_speed_mps", "mag_x", "mag_y"});
  const auto r = runJson(navigator() + " run --quiet --json --date 2018-08-02 --drive " + drive +
                         " --out " + dir.file("t.csv") + " --gps-outage 20:50 --score-after 2");
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  std::printf(
      "[RAV4, real, positions only] heading from %s at %.1f s, max %.2f deg, 30-s "
      "outage drift %.2f %%\n",
      r.json["heading"]["origin"].dump().c_str(), numberAt(r.json, "/heading/started_at_s"),
      numberAt(r.json, "/truth/heading_error_deg/max"),
      100 * numberAt(r.json, "/truth/outages/0/drift_fraction"));
  EXPECT_EQ(r.json["heading"]["origin"], "GPS motion");
  EXPECT_LT(numberAt(r.json, "/heading/started_at_s"), 10.0);
  EXPECT_LT(numberAt(r.json, "/truth/heading_error_deg/max"), 2.0);
  EXPECT_LT(numberAt(r.json, "/truth/outages/0/drift_fraction"), 0.02);
  EXPECT_GE(numberAt(r.json, "/truth/heading_consistency/within_3sd"), 0.95);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PositionsOnly, ::testing::Values(5, 6, 7));

}  // namespace nav
