// navigator simulate on the real Monaco map.
#include <gtest/gtest.h>

#include <regex>

#include "nav/core/angles.hpp"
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

class SimulateMonaco : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    map_ = dir_->file("monaco.gpkg");
    ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " + dataPath("osm/monaco.osm.pbf") +
                         " --out " + map_)
                  .exit_code,
              0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
  static std::string map_;
};
TempDir* SimulateMonaco::dir_ = nullptr;
std::string SimulateMonaco::map_;
}  // namespace

TEST_F(SimulateMonaco,
       GivenADriveReplayedWithTheMapWhenExportedAsGeoJsonThenGdalReadsTrackFixesAndRouteFiles) {
  const std::string drive = dir_->file("gj.csv"), json = dir_->file("gj.json");
  ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + map_ + " --out " + drive +
                       " --duration 300 --seed 3")
                .exit_code,
            0);
  const auto r = runCommand(navigator() + " run --quiet --map " + map_ + " --drive " + drive +
                            " --out " + dir_->file("gj_t.csv") + " --geojson " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // One geometry type per file: the track here, the fixes and the route beside it.
  const auto info = runCommand("ogrinfo -ro -al " + json);
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_EQ(capturedNumber(info.output, "Feature Count: ([0-9]+)"), 1.0) << info.output;
  EXPECT_NE(info.output.find("Geometry: Line String"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("layer (String) = estimated track"), std::string::npos);
  const auto fixes = runCommand("ogrinfo -ro -al -so " + dir_->file("gj.fixes.json"));
  EXPECT_NE(fixes.output.find("Geometry: Point"), std::string::npos) << fixes.output;
  EXPECT_EQ(capturedNumber(fixes.output, "Feature Count: ([0-9]+)"), 300.0) << fixes.output;
  const auto route = runCommand("ogrinfo -ro -al " + dir_->file("gj.route.json"));
  EXPECT_NE(route.output.find("layer (String) = matched route"), std::string::npos);
  // A 300 s drive is one route piece.
  EXPECT_EQ(capturedNumber(route.output, "Feature Count: ([0-9]+)"), 1.0) << route.output;
}

TEST_F(SimulateMonaco, GivenASeedWhenSimulatedTwiceThenTheDrivesAreIdentical) {
  const std::string a = dir_->file("a.csv"), b = dir_->file("b.csv");
  const std::string base =
      navigator() + " simulate --quiet --map " + map_ + " --duration 300 --seed 11";
  ASSERT_EQ(runCommand(base + " --out " + a).exit_code, 0);
  ASSERT_EQ(runCommand(base + " --out " + b).exit_code, 0);
  EXPECT_EQ(runCommand("cmp " + a + " " + b + " && echo same").output, "same\n");
  const std::string c = dir_->file("c12.csv");
  ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + map_ +
                       " --duration 300 --seed 12 --out " + c)
                .exit_code,
            0);
  EXPECT_EQ(runCommand("cmp -s " + a + " " + c + " || echo differ").output, "differ\n");
}

TEST_F(SimulateMonaco, GivenTheUrbanCanyonScenarioWhenSimulatedThenMultipathIsInTheLog) {
  const auto s =
      runCommand(navigator() + " simulate --quiet --map " + map_ + " --out " + dir_->file("c.csv") +
                 " --duration 600 --seed 2 --scenario urban-canyon");
  ASSERT_EQ(s.exit_code, 0);
  EXPECT_GT(capturedNumber(s.output, "GPS fixes \\(([0-9]+) multipath\\)"), 10.0) << s.output;
  EXPECT_EQ(runCommand(navigator() + " simulate --map " + map_ + " --out x.csv --scenario mars")
                .exit_code,
            2);
}

TEST_F(SimulateMonaco,
       GivenAHighwayDriveWhenReplayedWithTheMapThenEveryEpochIsMatchedAndTheRouteFollowsTheTruth) {
  const std::string drive = dir_->file("hw.csv"), gt = dir_->file("hw_gt.csv");
  ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + map_ + " --out " + drive +
                       " --duration 1800 --seed 6 --scenario highway --truth-route " + gt)
                .exit_code,
            0);
  const std::string route = dir_->file("hw_route.csv"), track = dir_->file("hw_track.csv");
  const auto r = runJson(navigator() + " run --json --quiet --map " + map_ + " --drive " + drive +
                         " --out " + track + " --route-out " + route + " --gps-outage 600:1200");
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  std::printf("[simulated highway, with map] %s\n", r.json["map"].dump().c_str());
  EXPECT_GT(numberAt(r.json, "/map/road_heading_fused"), 100.0);
  EXPECT_GT(numberAt(r.json, "/map/across_fused"), 100.0);
  const auto e = runJson(navigator() + " eval --json --route " + route + " --gt-route " + gt +
                         " --map " + map_);
  const double acc = numberAt(e.json, "/route_accuracy");
  std::printf("[simulated highway, with map] engine route accuracy %.4f\n", acc);
  EXPECT_GE(acc, 0.99);
  // Every track row from 10 s after the first GPS fix on names its road.
  EXPECT_EQ(runCommand("awk -F, 'NR > 1 && $2 != \"\" && !t0 { t0 = $1 } t0 && $1 >= t0 + 10 && "
                       "$15 == \"\"' " +
                       track + " | wc -l")
                .output,
            "0\n");
}

TEST_F(SimulateMonaco, GivenTheBundledSampleDriveWhenReplayedWithTheMapThenTheIssueFiguresHold) {
  const std::string route = dir_->file("sample_route.csv");
  const auto r = runJson(navigator() + " run --json --quiet --date 2026-12-13 --drive " +
                         std::string(NAV_SOURCE_DIR) + "/data/sample/monaco_drive.csv.gz" +
                         " --map " + map_ + " --out " + dir_->file("sample_track.csv") +
                         " --gps-outage 600:1200 --route-out " + route);
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  const auto e = runJson(navigator() + " eval --json --route " + route + " --gt-route " +
                         std::string(NAV_SOURCE_DIR) + "/data/sample/monaco_truth_route.csv" +
                         " --map " + map_);
  ASSERT_EQ(e.exit_code, 0) << e.errors;
  std::printf("[bundled sample, with map] %s\n", r.json["truth"].dump().c_str());
  EXPECT_EQ(numberAt(r.json, "/track_rows"), 18000.0);
  EXPECT_LT(numberAt(r.json, "/truth/heading_error_deg/rms"), 1.0);
  EXPECT_LT(numberAt(r.json, "/truth/outages/0/worst_error_m"), 15.0);
  EXPECT_GT(numberAt(r.json, "/truth/heading_consistency/within_3sd"), 0.95);
  EXPECT_GT(numberAt(r.json, "/truth/position_consistency/within_3sd"), 0.95);
  EXPECT_GE(numberAt(e.json, "/route_accuracy"), 0.99);
}

TEST_F(SimulateMonaco, GivenADriveFarFromTheMapWhenRunWithItThenExit2NamingTheMapAndNoTrack) {
  const std::string track = dir_->file("far.csv");
  const auto r = runCommand(navigator() + " run --quiet --date 2018-08-02 --drive " +
                            dataPath("rav4_i280.csv") + " --map " + map_ + " --out " + track);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(map_ + ": the drive starts at 37.72"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("this map does not cover the drive"), std::string::npos) << r.output;
  EXPECT_EQ(runCommand("test -e " + track + " || echo absent").output, "absent\n");
}

TEST_F(SimulateMonaco,
       GivenTheEmbeddingExampleWhenRunOnTheMapThenItPushesAMinuteAndReadsEstimates) {
  const auto r = runCommand(std::string(NAV_EMBED_EXAMPLE_EXE) + " " + map_ + " 43.7384 7.4246");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("samples: gyro 600, speed 600, gps 60; skipped 0"), std::string::npos)
      << r.output;
  // The car drives north: the heading after a minute is within a degree of 0 (or 360).
  const double heading_deg =
      capturedNumber(r.output, "t  60.0 s  [0-9.]+ [0-9.]+  heading +([0-9.]+) deg");
  EXPECT_LT(std::abs(wrap180Deg(heading_deg)), 1.0) << r.output;
  EXPECT_EQ(runCommand(std::string(NAV_EMBED_EXAMPLE_EXE)).exit_code, 2);
}

}  // namespace nav
