#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

#include "nav/core/input_error.hpp"
#include "nav/maps/geopackage.hpp"
#include "sqlite_util.hpp"

namespace nav::maps {
namespace {

template <typename T>
T get(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

/// Reads the points of a little-endian WKB LineString at `pos`; false if it is not one.
bool parseWkbLineString(std::string_view b, std::size_t pos, std::vector<LatLon>& out) {
  if (b.size() < pos + 9 || b[pos] != 1) return false;  // little-endian WKB only
  if (get<std::uint32_t>(b.data() + pos + 1) != 2) return false;
  const auto n = get<std::uint32_t>(b.data() + pos + 5);
  pos += 9;
  if (b.size() < pos + 16ull * n) return false;
  out.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i, pos += 16) {
    out.push_back({get<double>(b.data() + pos + 8), get<double>(b.data() + pos)});
  }
  return true;
}

/// Parses a GeoPackage-binary LineString, or a MultiLineString of one part (what GIS tools
/// write after promoting lines to multi, e.g. `ogr2ogr -nlt PROMOTE_TO_MULTI`), into points;
/// false if it is neither.
bool parseLineString(std::string_view b, std::vector<LatLon>& out) {
  out.clear();
  if (b.size() < 8 || b[0] != 'G' || b[1] != 'P') return false;
  const auto flags = static_cast<unsigned char>(b[3]);
  const int env = (flags >> 1) & 0x7;
  static constexpr std::size_t kEnvSize[] = {0, 32, 48, 48, 64};
  if (env > 4) return false;
  const std::size_t pos = 8 + kEnvSize[env];
  if (b.size() < pos + 9 || b[pos] != 1) return false;
  const auto type = get<std::uint32_t>(b.data() + pos + 1);
  if (type == 2) return parseWkbLineString(b, pos, out);
  if (type != 5 || get<std::uint32_t>(b.data() + pos + 5) != 1) return false;
  return parseWkbLineString(b, pos + 9, out);
}

/// A navigator map has these tables (a GIS tool's copy of only some layers loses the graph):
/// exit 2 naming the missing ones.
void requireNavigatorTables(Db& db, const std::string& path) {
  static const char* const kTables[] = {
      "gpkg_contents", "roads", "nodes", "edges", "turn_restrictions", "navigator_metadata"};
  std::string missing;
  for (const char* table : kTables) {
    Stmt t(db, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name=?");
    t.bind(1, std::string(table));
    if (t.row() && t.int64(0) == 1) continue;
    missing += missing.empty() ? table : std::string(", ") + table;
  }
  if (!missing.empty()) {
    throw InputError(
        path, 0,
        "not a whole navigator map: no " + missing +
            " (a copy of some layers only? copy every table: ogr2ogr -f GPKG NEW MAP)");
  }
  // Stored columns only: a generated (computed) column runs the file's own expressions as the
  // map is read, and can make a value of any size (memory) or take any time.
  for (const char* table : {"roads", "nodes", "edges", "turn_restrictions"}) {
    Stmt c(db, "SELECT count(*) FROM pragma_table_xinfo(?) WHERE hidden IN (2, 3)");
    c.bind(1, std::string(table));
    if (c.row() && c.int64(0) > 0) {
      throw InputError(path, 0,
                       std::string("table ") + table +
                           " has a generated column: not a map navigator import wrote");
    }
  }
}

bool parseIds(std::string_view s, std::vector<OsmNodeId>& out) {
  out.clear();
  const char* p = s.data();
  const char* end = p + s.size();
  while (p < end) {
    std::int64_t v = 0;
    const auto r = std::from_chars(p, end, v);
    if (r.ec != std::errc()) return false;
    out.emplace_back(v);
    p = r.ptr;
    if (p < end && *p == ',') ++p;
  }
  return true;
}

std::optional<RoadClass> classFromName(std::string_view s) {
  for (std::size_t i = 0; i < kRoadClassCount; ++i) {
    if (roadClassName(static_cast<RoadClass>(i)) == s) return static_cast<RoadClass>(i);
  }
  return std::nullopt;
}

/// `path` as an SQLite URI (file:...?...), its special characters escaped.
std::string fileUri(const std::string& path, const char* query) {
  static const char* kHex = "0123456789ABCDEF";
  std::string uri = "file:";
  for (const unsigned char c : std::filesystem::absolute(path).string()) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~') {
      uri.push_back(static_cast<char>(c));
    } else {
      uri += {'%', kHex[c >> 4], kHex[c & 15]};
    }
  }
  return uri + "?" + query;
}

/// The URI that opens a map for reading without writing beside it: immutable (no journal, no
/// lock files; works from read-only media), unless a write-ahead log with content lies beside
/// it (a map edited in WAL mode, by QGIS say), which only a plain read-only open reads.
std::string readOnlyUri(const std::string& path) {
  std::error_code ec;
  const auto wal_size = std::filesystem::file_size(path + "-wal", ec);
  const bool pending_wal = !ec && wal_size > 0;
  return fileUri(path, pending_wal ? "mode=ro" : "mode=ro&immutable=1");
}

/// The road's coordinates, length and speed limit are numbers a map can hold: finite, on the
/// globe. Throws InputError naming the road.
void checkRoadNumbers(const std::string& path, const RoadRecord& r) {
  const auto bad = [&](const std::string& what) {
    return InputError(path, 0,
                      "road fid " + std::to_string(r.fid) + " (way " +
                          std::to_string(r.way_id.value()) + "): " + what);
  };
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const LatLon& p = r.points[i];
    if (!std::isfinite(p.lat_deg) || !std::isfinite(p.lon_deg) || std::abs(p.lat_deg) > 90.0 ||
        std::abs(p.lon_deg) > 180.0) {
      throw bad("vertex " + std::to_string(i) + " is not a coordinate (" +
                std::to_string(p.lat_deg) + ", " + std::to_string(p.lon_deg) + ")");
    }
  }
  if (!std::isfinite(r.length_m) || r.length_m < 0.0) throw bad("length_m is not a length");
  if (!std::isfinite(r.maxspeed_kph) || r.maxspeed_kph < 0.0 || r.maxspeed_kph > 1000.0) {
    throw bad("maxspeed_kph is not a speed limit");
  }
  if (r.lanes < 0 || r.lanes > kMaxLanes)
    throw bad("lanes is not a lane count (0.." + std::to_string(kMaxLanes) + ")");
}

/// Opens read-only and checks that this is a navigator map of our schema version.
void checkMap(Db& db, MapInfo& info) {
  const std::string& path = db.path();
  try {
    Stmt app(db, "PRAGMA application_id");
    if (!app.row() || app.int64(0) != 1196444487) {
      throw InputError(path, 0, "not a GeoPackage (application_id is not 'GPKG')");
    }
  } catch (const InputError& e) {
    if (std::string(e.problem()).find("GeoPackage") != std::string::npos) throw;
    throw InputError(path, 0, "not a GeoPackage: " + e.problem());
  }
  requireNavigatorTables(db, path);
  Stmt m(db, "SELECT key, value FROM navigator_metadata");
  while (m.row()) {
    const std::string k(m.text(0)), v(m.text(1));
    if (k == "schema_version")
      info.schema_version = std::atoi(v.c_str());
    else if (k == "source")
      info.source = v;
    else if (k == "import_time")
      info.import_time = v;
    else if (k == "attribution")
      info.attribution = v;
    else if (k == "extent_lat_lon") {
      std::sscanf(v.c_str(), "%lf,%lf,%lf,%lf", &info.min_lat, &info.min_lon, &info.max_lat,
                  &info.max_lon);
    }
  }
  if (info.schema_version != kMapSchemaVersion) {
    throw InputError(path, 0,
                     "map schema version " + std::to_string(info.schema_version) +
                         ", this navigator reads version " + std::to_string(kMapSchemaVersion) +
                         " (import the map again)");
  }
}

/// Whether the map has its R-tree of roads; throws InputError when something else (a view, a
/// plain table) has its name, or when the index does not hold one entry per road (an empty or
/// garbled index would make the drive's area look empty).
bool hasRoadIndex(Db& db) {
  Stmt t(db, "SELECT type, sql FROM sqlite_master WHERE name = 'rtree_roads_geom'");
  if (!t.row()) return false;
  std::string sql(t.text(1));
  std::transform(sql.begin(), sql.end(), sql.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (t.text(0) != "table" || sql.rfind("create virtual table", 0) != 0 ||
      sql.find("using rtree") == std::string::npos) {
    throw InputError(db.path(), 0,
                     "rtree_roads_geom is not an R-tree table: the map's spatial index is broken "
                     "(import the map again)");
  }
  Stmt n(db, "SELECT (SELECT count(*) FROM rtree_roads_geom), (SELECT count(*) FROM roads)");
  if (n.row() && n.int64(0) != n.int64(1)) {
    throw InputError(db.path(), 0,
                     "the spatial index rtree_roads_geom holds " + std::to_string(n.int64(0)) +
                         " entries for " + std::to_string(n.int64(1)) +
                         " roads: it is broken (import the map again)");
  }
  return true;
}

/// Whether any point of `r` lies in `box` (a road that only crosses it with no vertex inside
/// is not wanted: the matcher needs the roads near the car's positions).
bool meets(const RoadRecord& r, const GeoBox& box) {
  return std::any_of(r.points.begin(), r.points.end(), [&](const LatLon& p) {
    return p.lat_deg >= box.min_lat && p.lat_deg <= box.max_lat && p.lon_deg >= box.min_lon &&
           p.lon_deg <= box.max_lon;
  });
}

constexpr const char* kRoadColumns =
    "SELECT fid, geom, way_id, node_ids, length_m, oneway, road_class, name, maxspeed_kph, "
    "tunnel, lanes FROM roads";

/// Every road, or those of `area`, into `data` (when `keep`) and the counts of `info`.
void readRoads(Db& db, const std::optional<GeoBox>& area, bool keep, MapInfo& info,
               RoadNetworkData& data) {
  const std::string& path = db.path();
  const bool indexed = area && hasRoadIndex(db);
  const std::string sql =
      std::string(kRoadColumns) +
      (indexed ? " WHERE fid IN (SELECT id FROM rtree_roads_geom WHERE maxx >= ?1 AND minx <= ?2 "
                 "AND maxy >= ?3 AND miny <= ?4)"
               : "") +
      " ORDER BY fid";
  Stmt q(db, sql.c_str());
  if (indexed)
    q.bind(1, area->min_lon).bind(2, area->max_lon).bind(3, area->min_lat).bind(4, area->max_lat);
  RoadRecord r;
  while (q.row()) {
    r.fid = q.int64(0);
    if (!parseLineString(q.blob(1), r.points) || !parseIds(q.text(3), r.node_ids) ||
        r.points.size() != r.node_ids.size() || r.points.size() < 2) {
      throw InputError(path, 0,
                       "road fid " + std::to_string(r.fid) + ": broken geometry or node_ids");
    }
    r.way_id = OsmWayId(q.int64(2));
    r.length_m = q.real(4);
    const auto ow = q.int64(5);
    r.oneway = ow > 0 ? Oneway::kForward : ow < 0 ? Oneway::kBackward : Oneway::kBoth;
    const auto cls = classFromName(q.text(6));
    if (!cls)
      throw InputError(path, 0, "road fid " + std::to_string(r.fid) + ": unknown road_class");
    r.road_class = *cls;
    r.name = std::string(q.text(7));
    r.maxspeed_kph = q.isNull(8) ? 0.0 : q.real(8);
    r.tunnel = q.int64(9) != 0;
    r.lanes = static_cast<int>(q.isNull(10) ? 0 : q.int64(10));
    checkRoadNumbers(path, r);
    if (area && !meets(r, *area)) continue;
    if (r.tunnel) ++info.tunnels;
    ++info.roads;
    info.edges += r.oneway == Oneway::kBoth ? 2 : 1;
    info.length_by_class_m[static_cast<std::size_t>(r.road_class)] += r.length_m;
    ++info.roads_by_class[static_cast<std::size_t>(r.road_class)];
    if (keep) data.roads.push_back(r);
  }
}

RoadNetworkData load(const std::string& path, MapInfo& info, bool keep,
                     const std::optional<GeoBox>& area = std::nullopt) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(path, 0,
                     std::string("cannot open the map: ") +
                         (err == ENOENT ? "no such file" : std::strerror(err)));
  }
  // SQLite would block on a FIFO (and ignore signals there) and say "disk I/O error" of a folder.
  if (S_ISDIR(st.st_mode)) throw InputError(path, 0, "is a folder, not a map");
  if (!S_ISREG(st.st_mode)) throw InputError(path, 0, "not a regular file: a map must be one");
  Db db(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, readOnlyUri(path));
  db.exec("PRAGMA trusted_schema = OFF");  // no schema code of the file runs with side effects
  checkMap(db, info);
  RoadNetworkData data;
  readRoads(db, area, keep, info, data);
  if (info.roads == 0) {
    if (!area) throw InputError(path, 0, "the map has no roads");
    char box[160];
    std::snprintf(box, sizeof(box), "no road of the map lies in %.5f,%.5f .. %.5f,%.5f",
                  area->min_lat, area->min_lon, area->max_lat, area->max_lon);
    throw InputError(path, 0, std::string(box) + ": this map does not cover the drive");
  }
  if (!area) {  // a count over the whole table: not for an area read
    Stmt n(db, "SELECT count(*) FROM nodes");
    if (n.row()) info.nodes = static_cast<std::size_t>(n.int64(0));
  }
  Stmt tr(db, "SELECT from_way, via_node, to_way, kind FROM turn_restrictions");
  while (tr.row()) {
    ++info.restrictions;
    if (keep) {
      data.restrictions.push_back({OsmWayId(tr.int64(0)), OsmNodeId(tr.int64(1)),
                                   OsmWayId(tr.int64(2)), tr.text(3) == "only"});
    }
  }
  return data;
}

}  // namespace

RoadNetworkData readGeoPackage(const std::string& path, MapInfo* info) {
  MapInfo local;
  return load(path, info ? *info : local, true);
}

RoadNetworkData readGeoPackageArea(const std::string& path, const GeoBox& area, MapInfo* info) {
  MapInfo local;
  return load(path, info ? *info : local, true, area);
}

MapInfo inspectGeoPackage(const std::string& path) {
  MapInfo info;
  load(path, info, false);
  return info;
}

}  // namespace nav::maps
