// Maps read by the drive's area (issue 16): only the roads around the trace or the drive's
// fixes are loaded, through the GeoPackage's R-tree; the match and the track are those of the
// whole map.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

class MapArea : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = dir_.file("m.gpkg");
    ASSERT_TRUE(monacoMapAndSample(map_, drive()));
  }
  std::string drive() const { return dir_.file("d.csv"); }
  TempDir dir_;
  std::string map_;
};

TEST_F(MapArea, GivenATraceWhenMatchedByAreaThenFewerRoadsAreLoadedAndTheRouteIsTheSame) {
  // GIVEN a 2-minute trace in one corner of Monaco (the sample's first fixes as GPX)
  ASSERT_EQ(runCommand("(head -1202 " + drive() + ") > " + dir_.file("short.csv")).exit_code, 0);
  ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + dir_.file("short.csv") + " --out " +
                       dir_.file("t.csv") + " --gpx " + dir_.file("short.gpx"))
                .exit_code,
            0);
  // WHEN it is matched on the whole map and on the area of its fixes
  const auto whole =
      runJson(navigator() + " match --json --map-load whole --map " + map_ + " --gps " +
              dir_.file("short.gpx") + " --route-out " + dir_.file("whole.csv"));
  const auto area =
      runJson(navigator() + " match --json --map-load area --map " + map_ + " --gps " +
              dir_.file("short.gpx") + " --route-out " + dir_.file("area.csv"));
  ASSERT_EQ(whole.exit_code, 0) << whole.errors;
  ASSERT_EQ(area.exit_code, 0) << area.errors;
  // THEN the area holds part of the map only, and the route is the same
  EXPECT_EQ(numberAt(whole.json, "/map_roads"), 2089.0);
  EXPECT_LT(numberAt(area.json, "/map_roads"), 2089.0);
  EXPECT_GT(numberAt(area.json, "/map_roads"), 100.0);
  EXPECT_EQ(readFile(dir_.file("area.csv")), readFile(dir_.file("whole.csv")));
}

TEST_F(MapArea, GivenADriveWhenRunByAreaThenTheTrackMatchesTheWholeMapsRun) {
  const std::string common = navigator() + " run --quiet --drive " + drive() + " --map " + map_;
  ASSERT_EQ(runCommand(common + " --map-load whole --out " + dir_.file("whole.csv") +
                       " --route-out " + dir_.file("whole_route.csv"))
                .exit_code,
            0);
  ASSERT_EQ(runCommand(common + " --map-load area --out " + dir_.file("area.csv") +
                       " --route-out " + dir_.file("area_route.csv"))
                .exit_code,
            0);
  EXPECT_EQ(readFile(dir_.file("area_route.csv")), readFile(dir_.file("whole_route.csv")));
  // the planes differ (each centred on what was loaded): the tracks agree to the digits kept
  const auto ev = runJson(navigator() + " eval --json --track " + dir_.file("area.csv") +
                          " --drive " + drive());
  const auto ew = runJson(navigator() + " eval --json --track " + dir_.file("whole.csv") +
                          " --drive " + drive());
  EXPECT_NEAR(numberAt(ev.json, "/position_error_m/rms"),
              numberAt(ew.json, "/position_error_m/rms"), 0.01);
}

TEST_F(MapArea, GivenATraceOutsideTheMapWhenMatchedByAreaThenExit2SaysTheMapDoesNotCoverIt) {
  const std::string gpx =
      dir_.write("far.gpx",
                 "<?xml version=\"1.0\"?><gpx version=\"1.1\" creator=\"t\" "
                 "xmlns=\"http://www.topografix.com/GPX/1/1\"><trk><trkseg>"
                 "<trkpt lat=\"48.85\" lon=\"2.35\"><time>2024-01-01T00:00:00Z</time></trkpt>"
                 "<trkpt lat=\"48.851\" lon=\"2.35\"><time>2024-01-01T00:00:05Z</time></trkpt>"
                 "</trkseg></trk></gpx>");
  const CommandResult r = runCommand(navigator() + " match --map-load area --map " + map_ +
                                     " --gps " + gpx + " --route-out " + dir_.file("r.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("this map does not cover the drive"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nav::test
