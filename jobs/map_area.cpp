// Which part of a map a command loads (map_area.hpp).
#include "map_area.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "args.hpp"
#include "nav/maps/geopackage.hpp"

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

}  // namespace nav::cli
