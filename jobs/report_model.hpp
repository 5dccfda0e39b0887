#pragma once
// navigator report: what the page shows, read from the drive log, the track, the map, the routes
// and the run's JSON summary, and reduced to what a page can draw quickly (time series to at
// most kMaxPlotPoints, the map's roads to the drive's box).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "nav/core/local_frame.hpp"
#include "nav/core/track_reader.hpp"
#include "nav/core/track_score.hpp"
#include "nav/maps/road_network.hpp"

namespace nav::cli {

struct ReportOptions {
  std::string drive_path, track_path;
  std::optional<std::string> map_path, route_path, gt_route_path, summary_path;
  std::optional<nlohmann::json> summary;           ///< the run's JSON (run --report)
  std::vector<std::pair<double, double>> outages;  ///< GPS outages [a, b) to shade
  ScoringOptions scoring;
};

/// A point of a time series: time and value (NaN: a gap in the line).
struct TimeValue {
  double t, v;
};

struct ReportModel {
  static constexpr std::size_t kMaxPlotPoints = 2000;  // two per pixel of a 960-wide plot
  std::string title;
  // Map layers, positions.
  std::vector<std::vector<LatLon>> roads;  ///< roads within the drive's box
  std::vector<LatLon> truth;               ///< the log's true track (decimated)
  struct TrackPiece {
    std::string source;  ///< gps, map, dr, or empty
    std::vector<LatLon> points;
  };
  std::vector<TrackPiece> track;       ///< the estimated track, split by source
  std::vector<LatLon> fixes;           ///< GPS fixes (decimated), used
  std::vector<LatLon> withheld_fixes;  ///< GPS fixes inside an outage
  struct RouteLine {
    double confidence;  ///< mean match_conf of the track rows on it; NaN if none
    std::vector<LatLon> points;
  };
  std::vector<RouteLine> route, gt_route;
  std::vector<std::vector<LatLon>> outage_track;  ///< the estimated track inside each outage
  // The match report's layers (navigator match --report): each matched fix's point on the road,
  // the fixes off the road or far from every road, the first fix of each piece after a break,
  // and with --gt-route the stretches of the truth not matched (missed) and matched not in it.
  std::vector<LatLon> snapped, offroad_fixes, breaks;
  std::vector<RouteLine> missed, extra;
  std::vector<double> missed_m, extra_m;                                  ///< each stretch's length
  std::vector<TimeValue> fix_distance_m, fix_confidence, fix_candidates;  ///< per fix
  double min_lat = 90, max_lat = -90, min_lon = 180, max_lon = -180;
  // Time plots.
  std::vector<TimeValue> heading_error, heading_sd;    ///< deg
  std::vector<TimeValue> position_error, position_sd;  ///< m
  std::vector<TimeValue> gyro_bias, odo_scale, mag_off_x, mag_off_y, mag_amp_x, mag_amp_y;
  double first_s = 0.0, last_s = 0.0;
  /// TRACK rows whose compass reading was gated, off in magnitude or disturbed; whose GPS fix
  /// was rejected; whose fix was withheld (a --gps-outage of the run).
  std::vector<double> compass_rejected_t, gps_rejected_t, gps_withheld_t;
  // Compass.
  std::vector<std::pair<double, double>> compass;  ///< raw readings (decimated)
  struct Ellipse {
    double t, cx, cy, ax, ay;
  };
  std::vector<Ellipse> ellipses;  ///< the estimate at the start (first known) and at the end
  // Tables.
  nlohmann::json scores;   ///< trackScoresJson of the truth comparison (null without truth)
  nlohmann::json summary;  ///< the run's counters (null without one)
  std::size_t track_rows = 0, drive_rows = 0;
};

/// Reads everything. Throws InputError naming a bad file and its line.
ReportModel loadReport(const ReportOptions& opt);

/// A matched GPS trace (navigator match --report): the fixes, each matched fix's point on the
/// road with its confidence, and the route as node pairs on `net`.
struct MatchedTrace {
  std::string title;
  std::vector<TimeValue> times;        ///< per fix: its time and the match's confidence (NaN: none)
  std::vector<LatLon> fixes, snapped;  ///< snapped: NaN where the fix was not matched
  std::vector<double> distance_m;      ///< per fix: to its road (NaN: not matched)
  std::vector<double> candidates;      ///< per fix: the candidates it had
  std::vector<bool> off_road;          ///< per fix: off the road, or far from every road
  std::vector<int> piece;              ///< per fix: its piece (-1: none)
  /// The ground-truth route (match --gt-route), as directed OSM node pairs; empty without.
  std::vector<std::pair<std::int64_t, std::int64_t>> truth;
  std::vector<std::pair<std::int64_t, std::int64_t>> route;
  std::vector<std::pair<std::int64_t, double>> way_confidence;  ///< per matched fix: way, conf
};
ReportModel traceReport(const MatchedTrace& trace, const maps::RoadNetwork& net);

}  // namespace nav::cli
