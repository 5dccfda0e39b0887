#pragma once
// navigator inspect: the figures of a map, a GPS trace or a drive log, printed as text or as one
// JSON object (--json) with the same figures.
#include <cstddef>
#include <string>

#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_summary.hpp"
#include "nav/gps/trace.hpp"
#include "nav/maps/geopackage.hpp"

namespace nav::cli {

/// What the fixes of a trace add up to.
struct TraceStats {
  std::size_t timed = 0, gaps = 0, with_speed = 0, with_course = 0, with_hdop = 0;
  double longest_gap_s = 0.0, distance_m = 0.0, span_s = 0.0, median_hdop = 0.0;
  double min_lat = 90, max_lat = -90, min_lon = 180, max_lon = -180;
};
TraceStats traceStats(const gps::GpsTrace& tr, double gap_s);

void printMapText(const std::string& path, const maps::MapInfo& m);
void printMapJson(const std::string& path, const maps::MapInfo& m);
void printTraceText(const std::string& path, const gps::GpsTrace& tr, double gap_s);
void printTraceJson(const std::string& path, const gps::GpsTrace& tr, double gap_s);
void printDriveLogText(const std::string& path, const DriveLogReader& reader,
                       const DriveLogSummary& s);
void printDriveLogJson(const std::string& path, const DriveLogReader& reader,
                       const DriveLogSummary& s);

}  // namespace nav::cli
