#pragma once
// GeoJSON (RFC 7946) and GPX 1.1 exports of an estimated track, the GPS fixes and the matched
// route.
#include <ostream>
#include <string>
#include <vector>

#include "nav/core/local_frame.hpp"

namespace nav::cli {

struct TrackExport {
  std::vector<LatLon> track;  ///< estimated positions, decimated
  std::vector<LatLon> fixes;  ///< GPS fixes used
  /// The matched route, one line per piece (empty without a map).
  std::vector<std::vector<LatLon>> route;
};

/// GeoJSON: one feature each for the track
/// (LineString), the fixes (MultiPoint) and, with a map, the matched route (MultiLineString),
/// told apart by the property "layer".
void writeGeoJson(std::ostream& out, const TrackExport& t);
void writeGpx(std::ostream& out, const TrackExport& t);

}  // namespace nav::cli
