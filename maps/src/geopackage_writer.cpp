#include <sqlite3.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>

#include "nav/core/input_error.hpp"
#include "nav/core/output_file.hpp"
#include "nav/maps/geopackage.hpp"
#include "sqlite_util.hpp"

namespace nav::maps {
namespace {

constexpr const char* kSchema = R"SQL(
PRAGMA application_id = 1196444487;
PRAGMA user_version = 10300;
CREATE TABLE gpkg_spatial_ref_sys (
  srs_name TEXT NOT NULL, srs_id INTEGER NOT NULL PRIMARY KEY, organization TEXT NOT NULL,
  organization_coordsys_id INTEGER NOT NULL, definition TEXT NOT NULL, description TEXT);
INSERT INTO gpkg_spatial_ref_sys VALUES
 ('Undefined cartesian SRS', -1, 'NONE', -1, 'undefined', 'undefined cartesian coordinate reference system'),
 ('Undefined geographic SRS', 0, 'NONE', 0, 'undefined', 'undefined geographic coordinate reference system'),
 ('WGS 84 geodetic', 4326, 'EPSG', 4326,
  'GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563,AUTHORITY["EPSG","7030"]],AUTHORITY["EPSG","6326"]],PRIMEM["Greenwich",0,AUTHORITY["EPSG","8901"]],UNIT["degree",0.0174532925199433,AUTHORITY["EPSG","9122"]],AXIS["Latitude",NORTH],AXIS["Longitude",EAST],AUTHORITY["EPSG","4326"]]',
  'longitude/latitude coordinates in decimal degrees on the WGS 84 spheroid');
CREATE TABLE gpkg_contents (
  table_name TEXT NOT NULL PRIMARY KEY, data_type TEXT NOT NULL, identifier TEXT UNIQUE,
  description TEXT DEFAULT '', last_change DATETIME NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
  min_x DOUBLE, min_y DOUBLE, max_x DOUBLE, max_y DOUBLE, srs_id INTEGER,
  CONSTRAINT fk_gc_r_srs_id FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys(srs_id));
CREATE TABLE gpkg_geometry_columns (
  table_name TEXT NOT NULL, column_name TEXT NOT NULL, geometry_type_name TEXT NOT NULL,
  srs_id INTEGER NOT NULL, z TINYINT NOT NULL, m TINYINT NOT NULL,
  CONSTRAINT pk_geom_cols PRIMARY KEY (table_name, column_name),
  CONSTRAINT uk_gc_table_name UNIQUE (table_name),
  CONSTRAINT fk_gc_tn FOREIGN KEY (table_name) REFERENCES gpkg_contents(table_name),
  CONSTRAINT fk_gc_srs FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys (srs_id));
CREATE TABLE gpkg_extensions (
  table_name TEXT, column_name TEXT, extension_name TEXT NOT NULL, definition TEXT NOT NULL,
  scope TEXT NOT NULL, CONSTRAINT ge_tce UNIQUE (table_name, column_name, extension_name));
CREATE TABLE roads (
  fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom LINESTRING,
  way_id INTEGER NOT NULL, node_ids TEXT NOT NULL, length_m REAL NOT NULL,
  oneway INTEGER NOT NULL, road_class TEXT NOT NULL, name TEXT, maxspeed_kph REAL,
  from_node INTEGER NOT NULL, to_node INTEGER NOT NULL, tunnel INTEGER NOT NULL, lanes INTEGER);
CREATE TABLE nodes (node_id INTEGER PRIMARY KEY NOT NULL, lat REAL NOT NULL, lon REAL NOT NULL);
CREATE TABLE edges (
  edge_id INTEGER PRIMARY KEY NOT NULL, road_fid INTEGER NOT NULL, forward INTEGER NOT NULL,
  from_node INTEGER NOT NULL, to_node INTEGER NOT NULL, length_m REAL NOT NULL);
CREATE INDEX edges_from ON edges(from_node);
CREATE TABLE turn_restrictions (
  id INTEGER PRIMARY KEY NOT NULL, from_way INTEGER NOT NULL, via_node INTEGER NOT NULL,
  to_way INTEGER NOT NULL, kind TEXT NOT NULL);
CREATE TABLE navigator_metadata (
  id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, key TEXT UNIQUE NOT NULL, value TEXT NOT NULL);
)SQL";

constexpr const char* kRtree = R"SQL(
CREATE VIRTUAL TABLE rtree_roads_geom USING rtree(id, minx, maxx, miny, maxy);
INSERT INTO gpkg_extensions VALUES ('roads', 'geom', 'gpkg_rtree_index',
  'http://www.geopackage.org/spec120/#extension_rtree', 'write-only');
)SQL";

// The spec's triggers keep the index right when QGIS or GDAL edit the layer (they provide the
// ST_* functions). Created after the bulk load; the navigator itself only reads.
constexpr const char* kRtreeTriggers = R"SQL(
CREATE TRIGGER rtree_roads_geom_insert AFTER INSERT ON roads
WHEN (new.geom NOT NULL AND NOT ST_IsEmpty(NEW.geom)) BEGIN
  INSERT OR REPLACE INTO rtree_roads_geom VALUES (NEW.fid, ST_MinX(NEW.geom), ST_MaxX(NEW.geom), ST_MinY(NEW.geom), ST_MaxY(NEW.geom));
END;
CREATE TRIGGER rtree_roads_geom_update1 AFTER UPDATE OF geom ON roads
WHEN OLD.fid = NEW.fid AND (NEW.geom NOTNULL AND NOT ST_IsEmpty(NEW.geom)) BEGIN
  INSERT OR REPLACE INTO rtree_roads_geom VALUES (NEW.fid, ST_MinX(NEW.geom), ST_MaxX(NEW.geom), ST_MinY(NEW.geom), ST_MaxY(NEW.geom));
END;
CREATE TRIGGER rtree_roads_geom_update2 AFTER UPDATE OF geom ON roads
WHEN OLD.fid = NEW.fid AND (NEW.geom ISNULL OR ST_IsEmpty(NEW.geom)) BEGIN
  DELETE FROM rtree_roads_geom WHERE id = OLD.fid;
END;
CREATE TRIGGER rtree_roads_geom_update3 AFTER UPDATE ON roads
WHEN OLD.fid != NEW.fid AND (NEW.geom NOTNULL AND NOT ST_IsEmpty(NEW.geom)) BEGIN
  DELETE FROM rtree_roads_geom WHERE id = OLD.fid;
  INSERT OR REPLACE INTO rtree_roads_geom VALUES (NEW.fid, ST_MinX(NEW.geom), ST_MaxX(NEW.geom), ST_MinY(NEW.geom), ST_MaxY(NEW.geom));
END;
CREATE TRIGGER rtree_roads_geom_update4 AFTER UPDATE ON roads
WHEN OLD.fid != NEW.fid AND (NEW.geom ISNULL OR ST_IsEmpty(NEW.geom)) BEGIN
  DELETE FROM rtree_roads_geom WHERE id IN (OLD.fid, NEW.fid);
END;
CREATE TRIGGER rtree_roads_geom_delete AFTER DELETE ON roads WHEN old.geom NOT NULL BEGIN
  DELETE FROM rtree_roads_geom WHERE id = OLD.fid;
END;
)SQL";

template <typename T>
void put(std::string& b, T v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  b.append(raw, sizeof(T));  // little-endian hosts only (x86-64, arm64)
}

/// GeoPackage binary: "GP", version 0, flags (little endian, xy envelope), srs id, envelope,
/// then a little-endian WKB LineString of (lon, lat).
std::string gpkgLineString(const std::vector<LatLon>& pts, double env[4]) {
  env[0] = env[2] = std::numeric_limits<double>::infinity();
  env[1] = env[3] = -std::numeric_limits<double>::infinity();
  for (const LatLon& p : pts) {
    env[0] = std::min(env[0], p.lon_deg);
    env[1] = std::max(env[1], p.lon_deg);
    env[2] = std::min(env[2], p.lat_deg);
    env[3] = std::max(env[3], p.lat_deg);
  }
  std::string b;
  b.reserve(8 + 32 + 9 + 16 * pts.size());
  b.push_back('G');
  b.push_back('P');
  b.push_back(0);
  b.push_back(0x03);  // envelope [minx, maxx, miny, maxy], little endian
  put<std::int32_t>(b, 4326);
  for (int i = 0; i < 4; ++i) put<double>(b, env[i]);
  b.push_back(1);            // WKB little endian
  put<std::uint32_t>(b, 2);  // LineString
  put<std::uint32_t>(b, static_cast<std::uint32_t>(pts.size()));
  for (const LatLon& p : pts) {
    put<double>(b, p.lon_deg);
    put<double>(b, p.lat_deg);
  }
  return b;
}

std::string nowIso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string joinIds(const std::vector<OsmNodeId>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i) s.push_back(',');
    s += std::to_string(ids[i].value());
  }
  return s;
}

/// The bounding box of the roads, degrees.
struct Extent {
  double min_lon = 180.0, max_lon = -180.0, min_lat = 90.0, max_lat = -90.0;
  void add(const double env[4]) {
    min_lon = std::min(min_lon, env[0]);
    max_lon = std::max(max_lon, env[1]);
    min_lat = std::min(min_lat, env[2]);
    max_lat = std::max(max_lat, env[3]);
  }
};

constexpr const char* kAttribution = "(c) OpenStreetMap contributors, ODbL 1.0";

/// Writes the tables of a navigator map into an open, empty database (schema already made).
class MapTables {
 public:
  explicit MapTables(Db& db)
      : db_(db),
        road_(db,
              "INSERT INTO roads (fid, geom, way_id, node_ids, length_m, oneway, road_class, "
              "name, maxspeed_kph, from_node, to_node, tunnel, lanes) VALUES "
              "(?,?,?,?,?,?,?,?,?,?,?,?,?)"),
        rtree_(db, "INSERT INTO rtree_roads_geom VALUES (?,?,?,?,?)"),
        edge_(db, "INSERT INTO edges VALUES (?,?,?,?,?,?)"),
        node_(db, "INSERT OR IGNORE INTO nodes VALUES (?,?,?)") {}

  /// One road: its feature, its R-tree entry, its directed edges and its end nodes.
  void road(const RoadRecord& r) {
    ++fid_;
    double env[4];
    const std::string blob = gpkgLineString(r.points, env);
    extent_.add(env);
    road_.bind(1, fid_).bindBlob(2, blob).bind(3, r.way_id.value()).bind(4, joinIds(r.node_ids));
    road_.bind(5, r.length_m).bind(6, static_cast<std::int64_t>(r.oneway));
    road_.bind(7, std::string(roadClassName(r.road_class))).bind(8, r.name);
    if (r.maxspeed_kph > 0.0) {
      road_.bind(9, r.maxspeed_kph);
    } else {
      road_.bindNull(9);
    }
    road_.bind(10, r.node_ids.front().value()).bind(11, r.node_ids.back().value());
    road_.bind(12, static_cast<std::int64_t>(r.tunnel));
    if (r.lanes > 0) {
      road_.bind(13, static_cast<std::int64_t>(r.lanes));
    } else {
      road_.bindNull(13);
    }
    road_.step();
    rtree_.bind(1, fid_).bind(2, env[0]).bind(3, env[1]).bind(4, env[2]).bind(5, env[3]).step();
    edges(r);
    for (std::size_t end : {std::size_t{0}, r.points.size() - 1}) {
      node_.bind(1, r.node_ids[end].value())
          .bind(2, r.points[end].lat_deg)
          .bind(3, r.points[end].lon_deg)
          .step();
    }
  }

  void restrictions(const std::vector<TurnRestriction>& list) {
    Stmt rest(db_, "INSERT INTO turn_restrictions VALUES (?,?,?,?,?)");
    std::int64_t rid = 0;
    for (const TurnRestriction& t : list) {
      rest.bind(1, ++rid).bind(2, t.from_way.value()).bind(3, t.via_node.value());
      rest.bind(4, t.to_way.value()).bind(5, std::string(t.only ? "only" : "no")).step();
    }
  }

  /// The GeoPackage's table of contents and geometry column.
  void contents() {
    const Extent e = fid_ > 0 ? extent_ : Extent{0.0, 0.0, 0.0, 0.0};
    Stmt c(db_,
           "INSERT INTO gpkg_contents (table_name, data_type, identifier, description, "
           "min_x, min_y, max_x, max_y, srs_id) VALUES (?,?,?,?,?,?,?,?,?)");
    c.bind(1, std::string("roads")).bind(2, std::string("features")).bind(3, std::string("roads"));
    c.bind(4, std::string("Drivable roads split at intersections. ") + kAttribution);
    c.bind(5, e.min_lon).bind(6, e.min_lat).bind(7, e.max_lon).bind(8, e.max_lat);
    c.bind(9, std::int64_t{4326}).step();
    for (const char* t : {"nodes", "edges", "turn_restrictions", "navigator_metadata"}) {
      c.bind(1, std::string(t)).bind(2, std::string("attributes")).bind(3, std::string(t));
      c.bind(4, std::string("navigator road graph")).bindNull(5).bindNull(6).bindNull(7);
      c.bindNull(8).bindNull(9).step();
    }
    db_.exec(
        "INSERT INTO gpkg_geometry_columns VALUES ('roads', 'geom', 'LINESTRING', 4326, 0, 0)");
  }

  /// The navigator's own metadata: schema version, source, extent and counts.
  void metadata(const std::string& source, const RoadNetworkData& data) {
    const Extent e = fid_ > 0 ? extent_ : Extent{0.0, 0.0, 0.0, 0.0};
    Stmt meta(db_, "INSERT INTO navigator_metadata (key, value) VALUES (?,?)");
    const auto kv = [&](const std::string& k, const std::string& v) {
      meta.bind(1, k).bind(2, v).step();
    };
    kv("schema_version", std::to_string(kMapSchemaVersion));
    kv("source", source);
    kv("import_time", nowIso());
    kv("attribution", kAttribution);
    char extent[128];
    std::snprintf(extent, sizeof(extent), "%.7f,%.7f,%.7f,%.7f", e.min_lat, e.min_lon, e.max_lat,
                  e.max_lon);
    kv("extent_lat_lon", extent);
    kv("roads", std::to_string(data.roads.size()));
    kv("edges", std::to_string(edge_id_));
    kv("restrictions", std::to_string(data.restrictions.size()));
  }

 private:
  /// The road's directed edges: both ways unless it is one-way.
  void edges(const RoadRecord& r) {
    for (int dir : {1, -1}) {
      if ((dir == 1 && r.oneway == Oneway::kBackward) ||
          (dir == -1 && r.oneway == Oneway::kForward)) {
        continue;
      }
      const OsmNodeId a = dir == 1 ? r.node_ids.front() : r.node_ids.back();
      const OsmNodeId b = dir == 1 ? r.node_ids.back() : r.node_ids.front();
      edge_.bind(1, ++edge_id_).bind(2, fid_).bind(3, static_cast<std::int64_t>(dir == 1));
      edge_.bind(4, a.value()).bind(5, b.value()).bind(6, r.length_m).step();
    }
  }

  Db& db_;
  Stmt road_, rtree_, edge_, node_;
  Extent extent_;
  std::int64_t fid_ = 0, edge_id_ = 0;
};

}  // namespace

void writeGeoPackage(const std::string& path, const RoadNetworkData& data,
                     const std::string& source, const std::function<bool()>& stop) {
  if (data.roads.empty()) throw InputError(path, 0, "no roads to write: no map written");
  for (const RoadRecord& r : data.roads) {
    for (const LatLon& p : r.points) {
      if (!std::isfinite(p.lat_deg) || !std::isfinite(p.lon_deg) || std::abs(p.lat_deg) > 90.0 ||
          std::abs(p.lon_deg) > 180.0) {
        throw InputError(path, 0,
                         "way " + std::to_string(r.way_id.value()) +
                             " has a vertex that is not a coordinate: no map written");
      }
    }
  }
  OutputFile file(path);
  file.closeStream();  // SQLite writes the temporary file by name
  try {
    Db db(file.tempPath(), SQLITE_OPEN_READWRITE);
    db.exec("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;");
    db.exec(kSchema);
    db.exec(kRtree);
    db.exec("BEGIN");
    {
      MapTables tables(db);
      std::size_t n = 0;
      for (const RoadRecord& r : data.roads) {
        if (stop && (++n & 1023) == 0 && stop()) throw WriteStopped{};  // `file` cleans up
        tables.road(r);
      }
      tables.restrictions(data.restrictions);
      tables.contents();
      tables.metadata(source, data);
    }
    db.exec("COMMIT");
    db.exec(kRtreeTriggers);
  } catch (const InputError& e) {
    throw InputError(path, 0, e.problem());  // `file` removes the temporary file
  }
  file.commit();
}

}  // namespace nav::maps
