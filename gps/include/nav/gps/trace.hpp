#pragma once
/// @file trace.hpp
/// Plain GPS traces for `navigator match`: GPX 1.0 and 1.1, NMEA 0183 (GGA and RMC, checksums
/// verified) and drive logs. A file that breaks its format throws nav::InputError with its line;
/// a fix with impossible values is counted and skipped.

#include <cstddef>
#include <string>
#include <vector>

#include "nav/core/samples.hpp"

namespace nav::gps {

struct TraceCounts {
  std::size_t fixes = 0;             ///< kept
  std::size_t skipped_invalid = 0;   ///< out of range, 0,0, bad quality
  std::size_t skipped_checksum = 0;  ///< NMEA sentences with a wrong checksum
  std::size_t skipped_no_fix = 0;    ///< NMEA sentences that carry no fix (quality 0, status V)
};

/// A trace: fixes in file order. time_s is seconds since 1970 (UTC) for GPX and NMEA with a
/// date, seconds of the day for NMEA without RMC dates, the log's own clock for drive logs,
/// and NaN for GPX points without <time>.
struct GpsTrace {
  std::vector<GpsFix> fixes;
  /// Distance travelled since the previous fix by the car's odometer, when the trace came from a
  /// drive log with speed or odometer (NaN otherwise); used by the matcher's transitions.
  std::vector<double> odometer_step_m;
  /// The gyro's heading change since the previous fix, degrees (drive logs with yaw_rate_dps;
  /// NaN otherwise).
  std::vector<double> turn_step_deg;
  TraceCounts counts;
  std::string format;  ///< "gpx", "nmea", "drive-log"
};

GpsTrace readGpx(const std::string& path);
GpsTrace readNmea(const std::string& path);
GpsTrace readDriveLogTrace(const std::string& path);
/// Picks the reader by content: '<' starts GPX, '$' NMEA, anything else a drive log.
GpsTrace readGpsTrace(const std::string& path);

/// "2010-01-01T01:00:53Z" (fractions and offsets allowed) to seconds since 1970; NaN if bad.
double parseIsoTime(const std::string& text);

}  // namespace nav::gps
