// The map in GIS tools: every imported map passes GDAL's GeoPackage validator, and a QGIS-style
// copy (ogr2ogr, lines promoted to MultiLineString) is read back and matches the same; a copy
// that lost the graph tables is refused naming them.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"

namespace nav::test {
namespace {

const char* kValidator = "/usr/lib/python3/dist-packages/osgeo_utils/samples/validate_gpkg.py";

std::string importMap(const TempDir& dir, const std::string& osm, const std::string& name) {
  const std::string map = dir.file(name);
  const CommandResult r =
      runCommand(navigator() + " import --quiet --osm " + dataPath(osm) + " --out " + map);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return map;
}

TEST(GisRoundTrip, GivenEveryImportedTestMapWhenGdalsValidatorChecksItThenItPasses) {
  TempDir dir;
  for (const char* osm : {"osm/monaco.osm.pbf", "osm/north-bayreuth.osm.gz",
                          "kubicka/derived_00000000.osm.pbf", "graphhopper/bellevue.osm.gz"}) {
    const std::string map = importMap(dir, osm, "m.gpkg");
    const CommandResult v = runCommand(std::string("python3 ") + kValidator + " " + map);
    EXPECT_EQ(v.exit_code, 0) << osm << ":\n" << v.output;
    EXPECT_EQ(v.output, "") << osm;  // the validator prints nothing for a valid file
  }
}

TEST(GisRoundTrip, GivenAnOgr2ogrCopyWithMultiLineStringsWhenReadThenItMatchesAsTheOriginal) {
  TempDir dir;
  const std::string map = importMap(dir, "kubicka/derived_00000000.osm.pbf", "k.gpkg");
  const std::string copy = dir.file("copy.gpkg");
  ASSERT_EQ(runCommand("ogr2ogr -f GPKG " + copy + " " + map + " -nlt PROMOTE_TO_MULTI").exit_code,
            0);
  const CommandResult info = runCommand("ogrinfo -ro -so " + copy);
  ASSERT_NE(info.output.find("roads (Multi Line String)"), std::string::npos) << info.output;
  const CommandResult inspect = runCommand(navigator() + " inspect " + copy);
  ASSERT_EQ(inspect.exit_code, 0) << inspect.output;
  EXPECT_NE(inspect.output.find("roads: 9196"), std::string::npos) << inspect.output;
  const std::string gpx = dataPath("kubicka/00000000.gpx");
  ASSERT_EQ(runCommand(navigator() + " match --map " + map + " --gps " + gpx + " --route-out " +
                       dir.file("a.csv"))
                .exit_code,
            0);
  ASSERT_EQ(runCommand(navigator() + " match --map " + copy + " --gps " + gpx + " --route-out " +
                       dir.file("b.csv"))
                .exit_code,
            0);
  EXPECT_GT(readFile(dir.file("a.csv")).size(), 500u);
  EXPECT_EQ(readFile(dir.file("b.csv")), readFile(dir.file("a.csv")));
}

TEST(GisRoundTrip, GivenACopyOfTheRoadsLayerOnlyWhenReadThenExit2NamesTheMissingTables) {
  TempDir dir;
  const std::string map = importMap(dir, "osm/monaco.osm.pbf", "m.gpkg");
  const std::string part = dir.file("part.gpkg");
  ASSERT_EQ(
      runCommand("ogr2ogr -f GPKG " + part + " " + map + " roads navigator_metadata").exit_code, 0);
  const CommandResult r = runCommand(navigator() + " inspect " + part);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no nodes, edges, turn_restrictions"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nav::test
