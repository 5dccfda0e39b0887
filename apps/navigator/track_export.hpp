#pragma once
// GeoJSON (RFC 7946) and GPX 1.1 exports of an estimated track and the GPS fixes.
#include <string>
#include <vector>

#include "nav/core/local_frame.hpp"

namespace nav::cli {

struct TrackExport {
  std::vector<LatLon> track;  ///< estimated positions, decimated
  std::vector<LatLon> fixes;  ///< GPS fixes used
};

/// Writes atomically; throws InputError on failure.
void writeGeoJson(const std::string& path, const TrackExport& t);
void writeGpx(const std::string& path, const TrackExport& t);

}  // namespace nav::cli
