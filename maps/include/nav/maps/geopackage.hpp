#pragma once
/// @file geopackage.hpp
/// The navigator's road map file: an OGC GeoPackage (SQLite) with a `roads` line layer in
/// EPSG:4326 and its gpkg_rtree_index, the graph tables (`nodes`, `edges`,
/// `turn_restrictions`) and `navigator_metadata` (schema version, source, import time, extent,
/// ODbL attribution). GDAL and QGIS open it as is.

#include <array>
#include <functional>
#include <string>

#include "nav/maps/road_network_data.hpp"

namespace nav::maps {

/// Schema version written by this build; readers refuse any other.
inline constexpr int kMapSchemaVersion = 3;

/// What `navigator inspect MAP.gpkg` reports.
struct MapInfo {
  int schema_version = 0;
  std::string source;
  std::string import_time;
  std::string attribution;
  double min_lat = 0, min_lon = 0, max_lat = 0, max_lon = 0;
  std::size_t roads = 0, edges = 0, nodes = 0, restrictions = 0;
  std::size_t tunnels = 0;  ///< roads flagged as tunnels
  std::array<double, kRoadClassCount> length_by_class_m{};
  std::array<std::size_t, kRoadClassCount> roads_by_class{};
};

/// Writes `data` to `path` atomically (a temporary file renamed at the end; nothing is left on
/// failure). Throws nav::InputError if the file cannot be written, or if `data` has no road or
/// a vertex that is not a coordinate (a map is never written that the reader would refuse).
/// `stop` (optional) is asked every 1,024 roads; when it says yes the write ends, nothing is
/// left, and WriteStopped is thrown.
void writeGeoPackage(const std::string& path, const RoadNetworkData& data,
                     const std::string& source, const std::function<bool()>& stop = {});
/// Thrown by writeGeoPackage when its `stop` asked it to.
struct WriteStopped {};

/// Opens `path` read-only (nothing written beside it, so read-only media work) and loads every
/// road and restriction. Throws nav::InputError for a missing file, a file that is not a
/// GeoPackage, not a navigator map, of another schema version, without roads, or with a road
/// whose vertex, length or speed limit is not finite and in range (the road is named). `info`
/// (optional) receives the summary.
RoadNetworkData readGeoPackage(const std::string& path, MapInfo* info = nullptr);

/// A latitude/longitude box, degrees.
struct GeoBox {
  double min_lat = 0, min_lon = 0, max_lat = 0, max_lon = 0;
};

/// Like readGeoPackage, but only the roads whose extent meets `area` (found through the map's
/// R-tree index, rtree_roads_geom: the cost follows the area, not the map; a copy without the
/// index is scanned), and every turn restriction. Throws InputError as readGeoPackage does,
/// and when no road meets the area.
RoadNetworkData readGeoPackageArea(const std::string& path, const GeoBox& area,
                                   MapInfo* info = nullptr);

/// Only the summary (no roads kept in memory).
MapInfo inspectGeoPackage(const std::string& path);

}  // namespace nav::maps
