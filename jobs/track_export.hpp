#pragma once
// GeoJSON (RFC 7946) and GPX 1.1 exports of an estimated track, the GPS fixes and the matched
// route, whole for GIS tools: a time on every point, a new track segment at every break or GPS
// outage, one geometry type per GeoJSON file, no empty geometry.
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "nav/core/local_frame.hpp"
#include "nav/core/samples.hpp"

namespace nav::cli {

struct ExportPoint {
  LatLon p;
  double time_s = 0.0;  ///< the drive log's clock
  PositionSource source = PositionSource::kNone;
};

/// Collects the track for export: a point a second, a new segment when the position is lost and
/// found again, the clock jumps (more than kBreakS between rows) or a GPS outage starts or ends.
class TrackExport {
 public:
  static constexpr double kBreakS = 5.0;

  /// `outages`: the --gps-outage windows [a, b).
  explicit TrackExport(std::vector<std::pair<double, double>> outages = {});
  /// A track row's estimate at `time_s` (decimated to one point a second inside a segment).
  void addTrack(double time_s, const Estimate& e);
  /// A GPS fix the engine was given.
  void addFix(double time_s, const LatLon& p);
  /// The matched route, one line per piece.
  std::vector<std::vector<LatLon>>& route() { return route_; }

  const std::vector<std::vector<ExportPoint>>& segments() const { return segments_; }
  const std::vector<ExportPoint>& fixes() const { return fixes_; }
  const std::vector<std::vector<LatLon>>& route() const { return route_; }

 private:
  bool inOutage(double t) const;

  std::vector<std::pair<double, double>> outages_;
  std::vector<std::vector<ExportPoint>> segments_;
  std::vector<ExportPoint> fixes_;
  std::vector<std::vector<LatLon>> route_;
  std::optional<double> last_row_s_;  ///< of the last track row seen
  bool open_ = false;                 ///< the last segment takes more points
  bool last_in_outage_ = false;
};

/// ISO 8601 UTC time of a drive-log time: seconds since 1970 when the value says so (after
/// 1980-01-06, GPS's epoch), else seconds after midnight of `day_utc_s` (the drive's --date,
/// else 1970-01-01).
std::string isoTime(double time_s, double day_utc_s);

/// The side files of `--geojson G.json`: G.fixes.json and G.route.json (G.geojson: G.fixes.geojson
/// ...). Empty for `-` (standard output carries the track alone).
std::string geoJsonSidePath(const std::string& path, const std::string& part);

/// The track: one LineString feature per segment (properties: `segment`, `start_time`,
/// `end_time`, `times`, the ISO time of each vertex, and `sources`, what corrected each).
void writeGeoJsonTrack(std::ostream& out, const TrackExport& t, double day_utc_s);
/// The fixes: one Point feature per fix (properties `time`, `time_s`).
void writeGeoJsonFixes(std::ostream& out, const TrackExport& t, double day_utc_s);
/// The matched route: one LineString feature per piece (property `piece`).
void writeGeoJsonRoute(std::ostream& out, const TrackExport& t);
/// GPX 1.1: one <trk>, one <trkseg> per segment, a <time> on every point; the fixes as <wpt>
/// would clutter viewers, so they are not written.
void writeGpx(std::ostream& out, const TrackExport& t, double day_utc_s);

}  // namespace nav::cli
