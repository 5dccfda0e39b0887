// OpenStreetMap import into a GeoPackage, on the real extracts in tests/data.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <regex>

#include "nav/core/input_error.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav/maps/osm_import.hpp"
#include "nav/maps/router.hpp"
#include "run_command.hpp"

namespace nav::maps {
namespace {
using test::dataPath;
using test::navigator;
using test::runCommand;
using test::TempDir;

const char* kDrivable =
    "w/highway=motorway,trunk,primary,secondary,tertiary,unclassified,residential,living_street,"
    "motorway_link,trunk_link,primary_link,secondary_link,tertiary_link";

/// Number of drivable OSM ways, as osmium-tool counts them.
long osmiumDrivableWays(const std::string& osm, const TempDir& dir) {
  const std::string out = dir.file("filtered.osm.pbf");
  runCommand("osmium tags-filter -R -O -o " + out + " " + osm + " " + kDrivable);
  const auto r = runCommand("osmium fileinfo -e " + out);
  std::smatch m;
  if (!std::regex_search(r.output, m, std::regex("Number of ways: ([0-9]+)"))) return -1;
  return std::stol(m[1]);
}

std::vector<const RoadRecord*> roadsOfWay(const RoadNetworkData& d, std::int64_t way) {
  std::vector<const RoadRecord*> out;
  for (const auto& r : d.roads) {
    if (r.way_id.value() == way) out.push_back(&r);
  }
  return out;
}
}  // namespace

class ImportEveryExtract : public ::testing::TestWithParam<const char*> {};

TEST_P(ImportEveryExtract,
       GivenARealExtractWhenImportedThenRoadsCoverEveryDrivableWayAndOgrinfoOpensIt) {
  TempDir dir;
  const std::string osm = dataPath(GetParam());
  const std::string map = dir.file("map.gpkg");
  const auto r = runCommand(navigator() + " import --quiet --osm " + osm + " --out " + map);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const MapInfo info = inspectGeoPackage(map);
  const long ways = osmiumDrivableWays(osm, dir);
  std::printf("[%s] %zu roads from %ld drivable OSM ways; %zu restrictions\n", GetParam(),
              info.roads, ways, info.restrictions);
  ASSERT_GT(ways, 0);
  EXPECT_GE(static_cast<long>(info.roads), ways);
  EXPECT_EQ(info.schema_version, kMapSchemaVersion);
  const auto ogr = runCommand("ogrinfo -ro -so " + map + " roads");
  ASSERT_EQ(ogr.exit_code, 0) << ogr.output;
  EXPECT_NE(ogr.output.find("Geometry: Line String"), std::string::npos) << ogr.output;
  EXPECT_NE(ogr.output.find("Feature Count: " + std::to_string(info.roads)), std::string::npos);
  EXPECT_EQ(runCommand("ls " + dir.path() + " | grep -c tmp").output, "0\n");
}

INSTANTIATE_TEST_SUITE_P(RealData, ImportEveryExtract,
                         ::testing::Values("osm/monaco.osm.pbf", "osm/north-bayreuth.osm.gz",
                                           "graphhopper/andorra.osm.pbf",
                                           "graphhopper/issue-70.osm.gz",
                                           "graphhopper/map-issue13.osm.gz",
                                           "graphhopper/bellevue.osm.gz",
                                           "kubicka/derived_00000000.osm.pbf"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(OsmImport, GivenMonacoWhenImportedThenOneWayRulesHoldOnRealWays) {
  OsmImportStats stats;
  const RoadNetworkData d = importOsm(dataPath("osm/monaco.osm.pbf"), {}, stats);
  // Way 4229900, Avenue Albert II: a closed roundabout with no oneway tag, split at its exits.
  const auto roundabout = roadsOfWay(d, 4229900);
  ASSERT_GE(roundabout.size(), 2u);
  for (const RoadRecord* r : roundabout) EXPECT_EQ(r->oneway, Oneway::kForward);
  // Way 33292846: motorway, one-way implied.
  const auto motorway = roadsOfWay(d, 33292846);
  ASSERT_FALSE(motorway.empty());
  EXPECT_EQ(motorway.front()->road_class, RoadClass::kMotorway);
  EXPECT_EQ(motorway.front()->oneway, Oneway::kForward);
  // Way 24672730: oneway=-1, driven against its node order.
  const auto backward = roadsOfWay(d, 24672730);
  ASSERT_FALSE(backward.empty());
  EXPECT_EQ(backward.front()->oneway, Oneway::kBackward);
  // Pieces keep every OSM node and their ends are shared with the next piece.
  EXPECT_EQ(roundabout.front()->node_ids.size(), roundabout.front()->points.size());
  EXPECT_GT(stats.restrictions, 0u);

  // The loaded graph honours it: no edge drives way 24672730 forward.
  const MemoryRoadNetwork net(d);
  std::size_t backward_edges = 0, forward_edges = 0;
  for (std::uint32_t e = 0; e < net.edgeCount(); ++e) {
    const EdgeInfo& info = net.edge(EdgeIndex(e));
    if (info.way_id.value() == 24672730) {
      EXPECT_FALSE(info.forward);
      ++backward_edges;
    }
    if (info.way_id.value() == 4229900) {
      EXPECT_TRUE(info.forward);
      ++forward_edges;
    }
  }
  // ... and the graph has edges of both ways (else the loop above asserts nothing)
  EXPECT_GT(backward_edges, 0u);
  EXPECT_GT(forward_edges, 0u);
}

TEST(OsmImport,
     GivenTheMonacoMapWhenLoadedThenARouteAcrossTownIsFoundAndNoShorterThanTheCrowFlies) {
  OsmImportStats stats;
  const MemoryRoadNetwork net(importOsm(dataPath("osm/monaco.osm.pbf"), {}, stats));
  // Place du Casino, and Avenue des Castelans by the Stade Louis II, 1.6 km apart.
  std::vector<EdgeProjection> a, b;
  const EastNorth pa = net.frame().forward({43.7393, 7.4275});
  const EastNorth pb = net.frame().forward({43.7276, 7.4156});
  net.nearestEdges(pa, 50.0, a);
  net.nearestEdges(pb, 150.0, b);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  Router router(net);
  RouteResult r;
  const double crow = std::hypot(pa.east_m - pb.east_m, pa.north_m - pb.north_m);
  ASSERT_TRUE(router.route({a[0].edge, a[0].offset_m}, {b[0].edge, b[0].offset_m}, {10000.0}, r));
  std::printf("route %.0f m for %.0f m as the crow flies, %zu edges\n", r.distance_m, crow,
              r.edges.size());
  EXPECT_GT(r.distance_m, crow - 100.0);
  EXPECT_LT(r.distance_m, 3.0 * crow);
  for (std::size_t i = 1; i < r.edges.size(); ++i) {
    EXPECT_EQ(net.edge(r.edges[i - 1]).to, net.edge(r.edges[i]).from);
  }
}

TEST(OsmImport, GivenTheSameMapAsOsmXmlAndBzip2WhenImportedThenTheSameRoadsComeOut) {
  TempDir dir;
  runCommand("gzip -dc " + dataPath("graphhopper/issue-70.osm.gz") + " > " + dir.file("m.osm"));
  runCommand("bzip2 -kc " + dir.file("m.osm") + " > " + dir.file("m.osm.bz2"));
  OsmImportStats a, b, c;
  const auto gz = importOsm(dataPath("graphhopper/issue-70.osm.gz"), {}, a);
  const auto xml = importOsm(dir.file("m.osm"), {}, b);
  const auto bz2 = importOsm(dir.file("m.osm.bz2"), {}, c);
  ASSERT_EQ(gz.roads.size(), 69u);
  EXPECT_EQ(xml.roads.size(), gz.roads.size());
  EXPECT_EQ(bz2.roads.size(), gz.roads.size());
  EXPECT_EQ(bz2.roads.back().node_ids, gz.roads.back().node_ids);
}

TEST(OsmImport, GivenIncludeServiceWhenImportingMonacoThenServiceRoadsAreAdded) {
  OsmImportStats plain, with;
  const auto a = importOsm(dataPath("osm/monaco.osm.pbf"), {}, plain);
  OsmImportOptions opt;
  opt.include_service = true;
  const auto b = importOsm(dataPath("osm/monaco.osm.pbf"), opt, with);
  std::size_t service = 0;
  for (const auto& r : b.roads) service += r.road_class == RoadClass::kService ? 1 : 0;
  for (const auto& r : a.roads) EXPECT_NE(r.road_class, RoadClass::kService);
  std::printf("service roads: %zu\n", service);
  EXPECT_GT(service, 100u);
  EXPECT_GT(b.roads.size(), a.roads.size() + service / 2);
}

TEST(GeoPackage, GivenAnImportedMapWhenReadBackThenEveryRoadIsIdentical) {
  TempDir dir;
  OsmImportStats stats;
  const RoadNetworkData d = importOsm(dataPath("graphhopper/issue-70.osm.gz"), {}, stats);
  writeGeoPackage(dir.file("m.gpkg"), d, "issue-70.osm.gz");
  MapInfo info;
  const RoadNetworkData back = readGeoPackage(dir.file("m.gpkg"), &info);
  ASSERT_EQ(back.roads.size(), d.roads.size());
  for (std::size_t i = 0; i < d.roads.size(); ++i) {
    EXPECT_EQ(back.roads[i].way_id, d.roads[i].way_id);
    EXPECT_EQ(back.roads[i].node_ids, d.roads[i].node_ids);
    EXPECT_EQ(back.roads[i].oneway, d.roads[i].oneway);
    EXPECT_EQ(back.roads[i].name, d.roads[i].name);
    EXPECT_DOUBLE_EQ(back.roads[i].length_m, d.roads[i].length_m);
    EXPECT_DOUBLE_EQ(back.roads[i].points.back().lat_deg, d.roads[i].points.back().lat_deg);
  }
  EXPECT_EQ(info.source, "issue-70.osm.gz");
  EXPECT_NE(info.attribution.find("OpenStreetMap contributors"), std::string::npos);
}

TEST(OsmImport, GivenWaysTaggedWithLanesWhenImportedThenTheMapKeepsTheCountAndGdalSeesIt) {
  // GIVEN four ways: lanes=3 (one-way), lanes=2;3 (a list: its first), lanes=wide (not a
  // count), and none
  TempDir dir;
  std::string xml = "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n";
  for (int i = 0; i < 8; ++i) {
    xml += "<node id='" + std::to_string(i + 1) + "' lat='43.7' lon='" +
           std::to_string(7.4 + 0.001 * i) + "' version='1'/>\n";
  }
  const char* lanes[] = {"<tag k='lanes' v='3'/><tag k='oneway' v='yes'/>",
                         "<tag k='lanes' v='2;3'/>", "<tag k='lanes' v='wide'/>", ""};
  for (int w = 0; w < 4; ++w) {
    xml += "<way id='" + std::to_string(10 + w) + "' version='1'><nd ref='" +
           std::to_string(2 * w + 1) + "'/><nd ref='" + std::to_string(2 * w + 2) +
           "'/><tag k='highway' v='primary'/>" + lanes[w] + "</way>\n";
  }
  const std::string osm = dir.write("lanes.osm", xml + "</osm>\n");
  // WHEN imported and read back
  const std::string map = dir.file("lanes.gpkg");
  ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " + osm + " --out " + map).exit_code,
            0);
  const RoadNetworkData back = readGeoPackage(map);
  ASSERT_EQ(back.roads.size(), 4u);
  // THEN the counts are 3, 2, unknown, unknown; the edges carry them; GDAL reads the column
  EXPECT_EQ(back.roads[0].lanes, 3);
  EXPECT_EQ(back.roads[1].lanes, 2);
  EXPECT_EQ(back.roads[2].lanes, 0);
  EXPECT_EQ(back.roads[3].lanes, 0);
  const MemoryRoadNetwork net(back);
  EXPECT_EQ(net.edge(EdgeIndex(0)).lanes, 3);
  const auto ogr = runCommand("ogrinfo -ro -al -q -where \"way_id = 10\" " + map + " roads");
  EXPECT_NE(ogr.output.find("lanes (Integer64) = 3"), std::string::npos) << ogr.output;
}

TEST(OsmImport, GivenATruncatedFileWhenImportedThenExit2AndNothingIsLeftBehind) {
  TempDir dir;
  const std::string cut = dir.file("cut.osm.pbf");
  runCommand("head -c 700000 " + dataPath("osm/monaco.osm.pbf") + " > " + cut);
  const std::string map = dir.file("map.gpkg");
  const auto r = runCommand(navigator() + " import --quiet --osm " + cut + " --out " + map);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(cut), std::string::npos) << r.output;
  EXPECT_EQ(runCommand("ls " + dir.path()).output, "cut.osm.pbf\n");
  const std::string gz = dir.file("cut.osm.gz");
  runCommand("head -c 300000 " + dataPath("osm/north-bayreuth.osm.gz") + " > " + gz);
  EXPECT_EQ(runCommand(navigator() + " import --quiet --osm " + gz + " --out " + map).exit_code, 2);
  EXPECT_EQ(runCommand("ls " + dir.path() + " | grep -c gpkg").output, "0\n");
}

TEST(GeoPackage, GivenFilesThatAreNotNavigatorMapsWhenOpenedThenRefusedWithTheReason) {
  TempDir dir;
  EXPECT_THROW(readGeoPackage(dir.file("missing.gpkg")), InputError);
  runCommand("sqlite3 " + dir.file("plain.db") + " 'CREATE TABLE t(x)'");
  try {
    readGeoPackage(dir.file("plain.db"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a GeoPackage"), std::string::npos) << e.what();
  }
  OsmImportStats stats;
  writeGeoPackage(dir.file("m.gpkg"), importOsm(dataPath("graphhopper/issue-70.osm.gz"), {}, stats),
                  "x");
  runCommand("sqlite3 " + dir.file("m.gpkg") +
             " \"UPDATE navigator_metadata SET value='99' WHERE key='schema_version'\"");
  const auto r = runCommand(navigator() + " inspect " + dir.file("m.gpkg"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("schema version 99"), std::string::npos) << r.output;
}

TEST(InspectMap, GivenTheMonacoMapWhenInspectedThenCountsLengthsAndExtentArePrinted) {
  TempDir dir;
  const std::string map = dir.file("monaco.gpkg");
  ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " + dataPath("osm/monaco.osm.pbf") +
                       " --out " + map)
                .exit_code,
            0);
  const auto r = runCommand(navigator() + " inspect " + map);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("schema version: 3"), std::string::npos);
  EXPECT_NE(r.output.find("motorway"), std::string::npos);
  EXPECT_NE(r.output.find("extent: lat 43.7"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("OpenStreetMap contributors"), std::string::npos);
}

}  // namespace nav::maps
