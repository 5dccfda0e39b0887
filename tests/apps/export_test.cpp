// GIS exports whole: GPX with a <time> on every point and a track segment per stretch between
// outages and breaks; GeoJSON one geometry type per file, times on the track, no empty geometry,
// each file converted to a Shapefile by ogr2ogr.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

class Export : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = dir_.file("m.gpkg");
    drive_ = dir_.file("d.csv");
    ASSERT_TRUE(monacoMapAndSample(map_, drive_));
  }
  TempDir dir_;
  std::string map_, drive_;
};

TEST_F(Export, GivenAnOutageWhenExportedAsGpxThenEveryPointHasATimeAndTheOutageIsItsOwnSegment) {
  const CommandResult r = runCommand(navigator() + " run --quiet --drive " + drive_ + " --map " +
                                     map_ + " --gps-outage 600:1200 --date 2024-05-18 --out " +
                                     dir_.file("t.csv") + " --gpx " + dir_.file("t.gpx"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string gpx = readFile(dir_.file("t.gpx"));
  const std::size_t points = count(gpx, "<trkpt ");
  EXPECT_GT(points, 1700u);
  EXPECT_EQ(count(gpx, "<time>"), points);
  EXPECT_EQ(count(gpx, "<trkseg>"), 3u);  // before, in and after the outage
  EXPECT_NE(gpx.find("<time>2024-05-18T00:10:00"), std::string::npos) << "the --date's day";
  // GDAL reads it as GPX with the times
  const CommandResult info =
      runCommand("ogrinfo -ro -al -so " + dir_.file("t.gpx") + " track_points");
  EXPECT_NE(info.output.find("time: DateTime"), std::string::npos) << info.output;
  // and it is GPX 1.1 as the published schema has it
  const CommandResult valid = runCommand("(xmllint --noout --schema " + dataPath("gpx/gpx11.xsd") +
                                         " " + dir_.file("t.gpx") + "; echo rc=$?)");
  EXPECT_NE(valid.output.find("validates"), std::string::npos) << valid.output;
  EXPECT_NE(valid.output.find("rc=0"), std::string::npos) << valid.output;
}

TEST_F(Export, GivenAGpxWithoutItsTimesWhenValidatedThenTheSchemaCheckCanFail) {
  // GIVEN the schema check above WHEN a point's <time> is not an xsd:dateTime THEN xmllint refuses
  // it (so the check above is not one that passes whatever it reads)
  ASSERT_EQ(
      runCommand(navigator() + " run --quiet --drive " + drive_ + " --date 2024-05-18 --out " +
                 dir_.file("t.csv") + " --gpx " + dir_.file("t.gpx"))
          .exit_code,
      0);
  std::string gpx = readFile(dir_.file("t.gpx"));
  const auto at = gpx.find("<time>2024");
  ASSERT_NE(at, std::string::npos);
  gpx.replace(at, 10, "<time>yesterday ");
  const CommandResult valid = runCommand("(xmllint --noout --schema " + dataPath("gpx/gpx11.xsd") +
                                         " " + dir_.write("bad.gpx", gpx) + "; echo rc=$?)");
  EXPECT_NE(valid.output.find("fails to validate"), std::string::npos) << valid.output;
}

TEST_F(Export, GivenARunWithTheMapWhenExportedAsGeoJsonThenEachFileBecomesAShapefile) {
  const std::string json = dir_.file("t.json");
  ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + drive_ + " --map " + map_ +
                       " --gps-outage 600:1200 --out " + dir_.file("t.csv") + " --geojson " + json)
                .exit_code,
            0);
  for (const char* f : {"t.json", "t.fixes.json", "t.route.json"}) {
    const CommandResult shp =
        runCommand("ogr2ogr -f 'ESRI Shapefile' " + dir_.file(std::string(f) + ".shp") + " " +
                   dir_.file(f) + "; echo rc=$?");
    EXPECT_NE(shp.output.find("rc=0"), std::string::npos) << f << ": " << shp.output;
    EXPECT_EQ(shp.output.find("ERROR"), std::string::npos) << f << ": " << shp.output;
  }
  const std::string track = readFile(json);
  EXPECT_EQ(count(track, "\"type\":\"LineString\""), 3u);
  EXPECT_EQ(count(track, "\"MultiPoint\""), 0u);
  EXPECT_NE(track.find("\"times\":[\""), std::string::npos);
}

TEST_F(Export, GivenGpsOffWhenExportedAsGeoJsonThenNoEmptyGeometryIsWritten) {
  const std::string json = dir_.file("t.json");
  ASSERT_EQ(runCommand(navigator() + " run --quiet --gps off --start 43.7384,7.4246,0 --drive " +
                       drive_ + " --out " + dir_.file("t.csv") + " --geojson " + json)
                .exit_code,
            0);
  const std::string fixes = readFile(dir_.file("t.fixes.json"));
  EXPECT_EQ(fixes, "{\"type\":\"FeatureCollection\",\"features\":[]}\n");
  EXPECT_EQ(readFile(json).find("\"coordinates\":[]"), std::string::npos);
}

}  // namespace
}  // namespace nav::test
