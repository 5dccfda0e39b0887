#pragma once
// navigator live: its options, and the session that runs the engine on the samples as they
// come and writes each TRACK row (and NMEA of the estimate) the moment it is known.
#include <chrono>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "live_sources.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/local_frame.hpp"
#include "nav/core/track_writer.hpp"
#include "nav/fusion/config_file.hpp"
#include "nav/fusion/drive_session.hpp"
#include "nav/maps/memory_road_network.hpp"

namespace nav::cli {

struct LiveOptions {
  std::optional<std::string> gpsd, nmea, sensors, map_path, config_path, route_out, nmea_out;
  std::string out_path = "-";
  std::optional<LatLon> start;
  std::optional<double> start_heading_deg, declination_deg;
  std::optional<std::string> date;
  std::optional<fusion::CompassAxes> compass_axes;
  fusion::EngineConfig engine;
  double idle_ms = 50.0;
  double gpsd_wait_s = 10.0;
  bool quiet = false;
};

/// A text output written as it grows: standard output for `-`, else the file truncated.
class LiveOutput {
 public:
  explicit LiveOutput(const std::string& path);
  std::ostream& stream();
  /// Flushes; throws InputError naming the file on a write error.
  void flush();

 private:
  std::string path_;
  std::ofstream file_;
};

/// The engine on live samples: each fix (without a gyro in the input) or each gyro row makes
/// one TRACK row, flushed at once; the route is written at the end.
class LiveSession {
 public:
  /// Loads the map, makes the engine, writes the TRACK header. Throws InputError / UsageError.
  explicit LiveSession(const LiveOptions& opt);

  /// The sensors' stream has a gyro: rows are per gyro sample and fixes bridge gaps.
  void setGyroInput(bool gyro) { session_->setInputs({gyro, std::nullopt}); }
  /// A fix, read from its source at `read_at` (the latency is measured from there; none for a
  /// source read as fast as it can be, a file).
  void onFix(const GpsFix& f, std::optional<std::chrono::steady_clock::time_point> read_at);
  /// A row of the sensors' stream, as `navigator run` pushes a drive-log row.
  void onSensorRow(const DriveLogRow& row);
  /// The route, then (unless quiet) the summary on standard error.
  void finish(const GpsSource* gps, bool interrupted_by_signal, bool quiet);

 private:
  void writeRow(double time_s);
  /// A fix's time may make a row: not after 2100, not behind the last row (unless the clock was
  /// set back and stays there). Warns once, counts the others.
  bool timeAccepted(double time_s);
  void printSummary(const GpsSource* gps, bool interrupted_by_signal) const;

  const LiveOptions& opt_;
  std::optional<maps::MemoryRoadNetwork> map_;
  std::optional<fusion::DriveSession> session_;
  LiveOutput out_;
  TrackCsvWriter track_;
  std::optional<LiveOutput> nmea_out_;
  std::string nmea_text_;
  std::vector<double> latency_ms_;
  std::size_t rows_ = 0, fixes_ = 0;
  double last_row_time_s_ = 0.0;
  std::size_t time_refused_ = 0, behind_run_ = 0;
  double behind_last_s_ = 0.0;
};

}  // namespace nav::cli
