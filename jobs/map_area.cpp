// Which part of a map a command loads (map_area.hpp).
#include "map_area.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "args.hpp"
#include "nav/core/input_error.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/road_network.hpp"

namespace nav::cli {

MapLoad parseMapLoad(const std::string& text) {
  if (text == "auto") return MapLoad::kAuto;
  if (text == "whole") return MapLoad::kWhole;
  if (text == "area") return MapLoad::kArea;
  throw UsageError("option --map-load takes auto, whole or area, not '" + text + "'");
}

bool readsByArea(const std::string& path, MapLoad mode) {
  if (mode != MapLoad::kAuto) return mode == MapLoad::kArea;
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  return !ec && bytes >= kAreaLoadMinBytes;
}

std::shared_ptr<const maps::MemoryRoadNetwork> loadMapFor(const std::string& path, MapLoad mode,
                                                          const std::vector<LatLon>& positions) {
  if (positions.empty() || !readsByArea(path, mode)) {
    return std::make_shared<const maps::MemoryRoadNetwork>(maps::readGeoPackage(path));
  }
  maps::GeoBox box{90.0, 180.0, -90.0, -180.0};
  for (const LatLon& p : positions) {
    box.min_lat = std::min(box.min_lat, p.lat_deg);
    box.max_lat = std::max(box.max_lat, p.lat_deg);
    box.min_lon = std::min(box.min_lon, p.lon_deg);
    box.max_lon = std::max(box.max_lon, p.lon_deg);
  }
  const double dlat = kAreaMarginM / 111000.0;
  const double widest = std::max(std::abs(box.min_lat), std::abs(box.max_lat));
  const double dlon = kAreaMarginM / (111000.0 * std::max(std::cos(widest * M_PI / 180.0), 0.01));
  box = {std::max(box.min_lat - dlat, -90.0), std::max(box.min_lon - dlon, -180.0),
         std::min(box.max_lat + dlat, 90.0), std::min(box.max_lon + dlon, 180.0)};
  return std::make_shared<const maps::MemoryRoadNetwork>(maps::readGeoPackageArea(path, box));
}

void requireMapCovers(const std::string& path, const maps::RoadNetwork& map, const LatLon& start,
                      const char* what) {
  const double radius_m = maps::networkRadiusM(map);
  const double away_m = geodesicDistanceM(start, map.frame().origin());
  if (away_m <= radius_m + 20000.0) return;
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "the %s starts at %.5f,%.5f, %.0f km from the map's centre; its roads lie "
                "within %.0f km of it: this map does not cover the %s",
                what, start.lat_deg, start.lon_deg, away_m / 1000.0, radius_m / 1000.0, what);
  throw InputError(path, 0, buf);
}

}  // namespace nav::cli
