// --json on import, match and inspect: one JSON object on standard output with the figures the
// text summary prints (the same numbers, checked against the text).
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"

namespace nav::test {
namespace {

class JsonSummary : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = dir_.file("k.gpkg");
    const JsonResult r = runJson(navigator() + " import --quiet --json --osm " +
                                 dataPath("kubicka/derived_00000000.osm.pbf") + " --out " + map_);
    ASSERT_EQ(r.exit_code, 0) << r.errors;
    import_ = r.json;
  }
  TempDir dir_;
  std::string map_;
  nlohmann::json import_;
};

TEST_F(JsonSummary, GivenAnImportWhenAskedForJsonThenItHoldsTheTextsCounts) {
  const CommandResult text = runCommand(navigator() + " import --quiet --osm " +
                                        dataPath("kubicka/derived_00000000.osm.pbf") + " --out " +
                                        dir_.file("again.gpkg"));
  EXPECT_EQ(numberAt(import_, "/roads"), capturedNumber(text.output, "roads: ([0-9]+)"));
  EXPECT_EQ(numberAt(import_, "/nodes_read"), capturedNumber(text.output, "read: ([0-9]+) nodes"));
  EXPECT_EQ(numberAt(import_, "/turn_restrictions"), 0.0);
  EXPECT_NEAR(numberAt(import_, "/length_km"), 888.2, 0.1);
}

TEST_F(JsonSummary, GivenAMatchWhenAskedForJsonThenItHoldsTheTextsCounts) {
  const std::string base = navigator() + " match --map " + map_ + " --gps " +
                           dataPath("kubicka/00000000.nmea") + " --route-out ";
  const JsonResult j = runJson(base + dir_.file("a.csv") + " --json");
  ASSERT_EQ(j.exit_code, 0) << j.errors;
  const CommandResult text = runCommand(base + dir_.file("b.csv"));
  EXPECT_EQ(numberAt(j.json, "/matched"), capturedNumber(text.output, "matched ([0-9]+) of"));
  EXPECT_EQ(numberAt(j.json, "/matched"), 1500.0);
  EXPECT_EQ(numberAt(j.json, "/pieces"), capturedNumber(text.output, "fixes in ([0-9]+) pieces?"));
  EXPECT_EQ(j.json["trace"]["format"], "nmea");
  EXPECT_EQ(readFile(dir_.file("a.csv")), readFile(dir_.file("b.csv")));
}

TEST_F(JsonSummary, GivenAMatcherConfigWhenMatchedThenItsKeysApplyAndABadOneIsRefused) {
  const std::string base = navigator() + " match --json --map " + map_ + " --gps " +
                           dataPath("kubicka/00000000.nmea") + " --route-out " +
                           dir_.file("c.csv") + " --config ";
  // GIVEN a config that turns the off-road state off and one that narrows the search to 1 m
  const JsonResult no_off =
      runJson(base + dir_.write("off.cfg", "map.match.off_road.sigmas = 0\n"));
  ASSERT_EQ(no_off.exit_code, 0) << no_off.errors;
  EXPECT_EQ(numberAt(no_off.json, "/off_road"), 0.0);
  EXPECT_EQ(numberAt(no_off.json, "/matched"), 1500.0);
  const JsonResult narrow =
      runJson(base + dir_.write("narrow.cfg", "map.match.candidates.search_radius_m = 1\n"));
  ASSERT_EQ(narrow.exit_code, 0) << narrow.errors;
  // THEN the narrow search leaves most fixes off every road (the fixes are metres off it)
  EXPECT_LT(numberAt(narrow.json, "/matched"), 1000.0);
  // AND an unknown key is exit 2 with the file and the line
  const CommandResult bad =
      runCommand("(" + base + dir_.write("bad.cfg", "# matcher\nmap.match.no_such_key = 1\n") +
                 "; echo rc=$?)");
  EXPECT_NE(bad.output.find("rc=2"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("bad.cfg:2"), std::string::npos) << bad.output;
}

TEST_F(JsonSummary, GivenAMapATraceAndADriveLogWhenInspectedAsJsonThenEachSaysWhatItIs) {
  const JsonResult map = runJson(navigator() + " inspect --json " + map_);
  ASSERT_EQ(map.exit_code, 0) << map.errors;
  EXPECT_EQ(map.json["kind"], "map");
  EXPECT_EQ(numberAt(map.json, "/roads"), numberAt(import_, "/roads"));
  EXPECT_EQ(numberAt(map.json, "/schema_version"), 3.0);

  const JsonResult trace =
      runJson(navigator() + " inspect --json " + dataPath("kubicka/00000000.nmea"));
  ASSERT_EQ(trace.exit_code, 0) << trace.errors;
  EXPECT_EQ(trace.json["kind"], "gps trace");
  EXPECT_EQ(numberAt(trace.json, "/fixes"), 1500.0);
  EXPECT_EQ(numberAt(trace.json, "/nmea/sentences"), 4500.0);
  EXPECT_EQ(numberAt(trace.json, "/with_course"), 1500.0);

  const JsonResult drive = runJson(navigator() + " inspect --json " + dataPath("rav4_i280.csv"));
  ASSERT_EQ(drive.exit_code, 0) << drive.errors;
  EXPECT_EQ(drive.json["kind"], "drive log");
  EXPECT_EQ(numberAt(drive.json, "/rows"), 13516.0);
  EXPECT_EQ(numberAt(drive.json, "/sensors/gyro/samples"), 6256.0);
  EXPECT_NEAR(numberAt(drive.json, "/duration_s"), 60.0301, 1e-9);  // the text rounds: 60.030
}

}  // namespace
}  // namespace nav::test
