// Maps a user or a hostile file can hand the navigator: broken vertices, no roads, a failed
// import repeated by an embedder, tunnels, read-only media.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "nav/core/input_error.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/osm_import.hpp"
#include "run_command.hpp"

namespace nav::maps {
namespace {
namespace fs = std::filesystem;
using test::dataPath;
using test::runCommand;
using test::TempDir;

int openDescriptorCount() {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) n += !e.path().empty();
  return n;
}

/// Imports Monaco into `dir` once per test.
std::string monacoMap(const TempDir& dir) {
  const std::string map = dir.file("monaco.gpkg");
  OsmImportStats stats;
  writeGeoPackage(map, importOsm(dataPath("osm/monaco.osm.pbf"), {}, stats, {}), "monaco");
  return map;
}

/// Runs `sql` on the map (the GeoPackage's R-tree triggers dropped first: they call spatial
/// functions plain SQLite lacks).
void editMap(const std::string& map, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(map.c_str(), &db), SQLITE_OK);
  const std::string all =
      "DROP TRIGGER IF EXISTS rtree_roads_geom_insert; DROP TRIGGER IF EXISTS "
      "rtree_roads_geom_update1; DROP TRIGGER IF EXISTS rtree_roads_geom_update2; DROP TRIGGER "
      "IF EXISTS rtree_roads_geom_update3; DROP TRIGGER IF EXISTS rtree_roads_geom_update4; "
      "DROP TRIGGER IF EXISTS rtree_roads_geom_delete; " +
      sql;
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, all.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

/// Overwrites the first vertex's longitude of road `fid` with `value`.
void setFirstLongitude(const std::string& map, int fid, double value) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(map.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(db, "SELECT geom FROM roads WHERE fid = ?", -1, &q, nullptr);
  sqlite3_bind_int(q, 1, fid);
  ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
  std::string blob(static_cast<const char*>(sqlite3_column_blob(q, 0)),
                   static_cast<std::size_t>(sqlite3_column_bytes(q, 0)));
  sqlite3_finalize(q);
  sqlite3_close(db);
  // GeoPackage header (8 bytes + envelope), then WKB: byte order, type, count, x, y.
  static constexpr std::size_t kEnvelope[] = {0, 32, 48, 48, 64};
  const std::size_t x_at = 8 + kEnvelope[(static_cast<unsigned char>(blob[3]) >> 1) & 7] + 9;
  std::memcpy(blob.data() + x_at, &value, sizeof(value));
  std::string hex;
  for (unsigned char c : blob) {
    static const char* kHex = "0123456789ABCDEF";
    hex += kHex[c >> 4];
    hex += kHex[c & 15];
  }
  editMap(map, "UPDATE roads SET geom = X'" + hex + "' WHERE fid = " + std::to_string(fid) + ";");
}

TEST(MapHardening, GivenAVertexThatIsNotANumberWhenTheMapIsReadThenItIsRefusedNamingTheRoad) {
  TempDir dir;
  const std::string map = monacoMap(dir);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 400.0}) {
    setFirstLongitude(map, 7, bad);
    try {
      readGeoPackage(map);
      ADD_FAILURE() << "a map with longitude " << bad << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("road fid 7 (way "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("vertex 0 is not a coordinate"), std::string::npos)
          << e.what();
    }
  }
}

TEST(MapHardening, GivenAMapWithoutRoadsWhenReadThenItIsRefused) {
  TempDir dir;
  const std::string map = monacoMap(dir);
  editMap(map, "DELETE FROM roads;");
  try {
    readGeoPackage(map);
    FAIL() << "a map without roads was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the map has no roads"), std::string::npos) << e.what();
  }
}

TEST(MapHardening, GivenNoRoadsOrABrokenVertexWhenWrittenThenNoMapIsWritten) {
  TempDir dir;
  const std::string map = dir.file("empty.gpkg");
  EXPECT_THROW(writeGeoPackage(map, RoadNetworkData{}, "nothing"), InputError);
  RoadNetworkData one;
  RoadRecord r;
  r.points = {{43.7, 7.4}, {43.7, std::numeric_limits<double>::quiet_NaN()}};
  r.node_ids = {OsmNodeId(1), OsmNodeId(2)};
  one.roads.push_back(r);
  EXPECT_THROW(writeGeoPackage(map, one, "nan"), InputError);
  EXPECT_FALSE(fs::exists(map));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);
}

TEST(MapHardening, GivenMonacoWhenReadThenEveryTunnelOfTheFileIsLoaded) {
  TempDir dir;
  const std::string map = monacoMap(dir);
  const auto r = runCommand("sqlite3 " + map + " 'SELECT count(*) FROM roads WHERE tunnel = 1'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::size_t in_file = std::stoul(r.output);
  MapInfo info;
  const RoadNetworkData data = readGeoPackage(map, &info);
  std::size_t loaded = 0;
  for (const RoadRecord& road : data.roads) loaded += road.tunnel;
  std::printf("[monaco] tunnels: %zu in the file, %zu loaded\n", in_file, loaded);
  EXPECT_GT(in_file, 50u);
  EXPECT_EQ(loaded, in_file);
  EXPECT_EQ(info.tunnels, in_file);
}

TEST(MapHardening, GivenABrokenPbfWhenImportedAHundredTimesThenNoDescriptorIsLeft) {
  TempDir dir;
  const std::string pbf = dir.write("broken.osm.pbf", std::string(4000, '\x7f'));
  const int before = openDescriptorCount();
  int failures = 0;
  for (int i = 0; i < 100; ++i) {
    OsmImportStats stats;
    try {
      importOsm(pbf, {}, stats, {});
    } catch (const InputError&) {
      ++failures;
    }
  }
  EXPECT_EQ(failures, 100);
  EXPECT_EQ(openDescriptorCount(), before);
}

TEST(MapHardening, GivenAPbfWhoseSecondBlobHeaderHasNoTypeWhenImportedThenItIsRefusedWithWhere) {
  // Found by fuzz_osm_pbf: libosmium passed the missing type's null pointer to strncmp.
  try {
    OsmImportStats stats;
    importOsm(dataPath("fuzz/pbf_blob_header_without_type.osm.pbf"), {}, stats, {});
    FAIL() << "the broken PBF was imported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("PBF blob header at byte 92: type '', expected OSMData"),
              std::string::npos)
        << e.what();
  }
}

TEST(MapHardening, GivenAMapInAFolderWhenReadThenNothingIsWrittenBesideIt) {
  TempDir dir;
  const std::string map = monacoMap(dir);
  const auto files = [&dir] {
    return std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator());
  };
  const auto n = files();
  const auto mtime = fs::last_write_time(map);
  readGeoPackage(map);
  inspectGeoPackage(map);
  EXPECT_EQ(files(), n);  // no -journal, -wal or -shm
  EXPECT_EQ(fs::last_write_time(map), mtime);
}

}  // namespace
}  // namespace nav::maps
