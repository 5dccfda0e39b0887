#pragma once
/// @file trace.hpp
/// Plain GPS traces for `navigator match`: GPX 1.0 and 1.1, NMEA 0183 (sentences grouped by
/// epoch, nmea_stream.hpp) and drive logs, each plain or gzip-compressed, from a file, a pipe or
/// standard input (`-`), read once. A file that breaks its format throws nav::InputError with its
/// line; a fix with impossible values is counted and skipped.

#include <cstddef>
#include <string>
#include <vector>

#include "nav/core/line_input.hpp"
#include "nav/core/samples.hpp"
#include "nav/gps/nmea_stream.hpp"

namespace nav::gps {

struct TraceCounts {
  std::size_t fixes = 0;             ///< kept
  std::size_t skipped_invalid = 0;   ///< out of range, 0,0, bad quality
  std::size_t skipped_checksum = 0;  ///< NMEA sentences with a wrong checksum
  std::size_t skipped_no_fix = 0;    ///< NMEA sentences that carry no fix (quality 0, status V)
};

/// A trace: fixes in file order. time_s is seconds since 1970 (UTC) for GPX and NMEA with a
/// date, seconds since the first fix's midnight for NMEA without any date, the log's own clock for
/// drive logs, and NaN for GPX points without <time>.
struct GpsTrace {
  std::vector<GpsFix> fixes;
  /// Distance travelled since the previous fix by the car's odometer, when the trace came from a
  /// drive log with speed or odometer (NaN otherwise); used by the matcher's transitions.
  std::vector<double> odometer_step_m;
  /// The gyro's heading change since the previous fix, degrees (drive logs with yaw_rate_dps;
  /// NaN otherwise).
  std::vector<double> turn_step_deg;
  TraceCounts counts;
  NmeaCounts nmea;     ///< what the NMEA reader saw (zero for other formats)
  std::string format;  ///< "gpx", "nmea", "drive-log"
};

GpsTrace readGpx(const std::string& path);
GpsTrace readGpx(LineInput& in);
GpsTrace readNmea(const std::string& path);
GpsTrace readNmea(LineInput& in);
GpsTrace readDriveLogTrace(const std::string& path);
GpsTrace readDriveLogTrace(LineInput in);

/// The format of a trace, told by its first non-blank line.
enum class TraceFormat { kGpx, kNmea, kDriveLog };
/// Reads lines up to the first non-blank one, gives it back to `in` and names the format: '<'
/// starts GPX, '$' NMEA, '{' a `gpspipe -r` capture (gpsd JSON among NMEA), anything else a
/// drive log. A UTF-8 byte order mark is skipped.
TraceFormat sniffTraceFormat(LineInput& in);
/// Picks the reader by content (sniffTraceFormat) and reads the file once.
GpsTrace readGpsTrace(const std::string& path);

/// "2010-01-01T01:00:53Z" (fractions and offsets allowed) to seconds since 1970; NaN if bad.
double parseIsoTime(const std::string& text);

}  // namespace nav::gps
