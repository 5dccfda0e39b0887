#pragma once
/// @file drive_session.hpp
/// How the engine is driven, written once: `navigator run`, `navigator live`, the C ABI and
/// (through it) Python only translate their input into a DriveSession's calls.
///
/// The session owns what every caller used to repeat: stepping with a gyro or without one
/// (each instant a step with the turn unknown), bridging a gap in the gyro's samples, the
/// speed from the fixes when no speed sensor or odometer comes, the compass's axes, the
/// reverse gear's state, the magnetic declination policy, the fixes withheld by a simulated
/// outage, the map epochs' route decisions and the route through them, and the status columns
/// of the row an instant makes.
///
/// Real-time rules: push() allocates nothing once the route decisions' storage has grown (they
/// are kept only with `keep_route`); it never throws.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "nav/core/drive_log.hpp"
#include "nav/core/samples.hpp"
#include "nav/core/track_writer.hpp"
#include "nav/fusion/config_file.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/fusion/speed_from_fixes.hpp"
#include "nav/mapmatch/route_output.hpp"

namespace nav::fusion {

/// What the input is known to carry before its samples come (a drive log's columns, a sensors
/// stream's header). Unknown: the samples decide as they come.
struct DriveInputs {
  /// Yaw rates come. False: every instant is a step with the turn unknown. Unknown: so until
  /// the first gyro sample, then with the gyro.
  std::optional<bool> gyro;
  /// Speed or odometer samples come. False: the fixes' own speed moves the car. Unknown: so
  /// until the first speed or odometer sample.
  std::optional<bool> distance_sensor;
};

/// The session's settings (the engine's own are EngineConfig).
struct DriveSessionSettings {
  DriveInputs inputs;
  std::optional<CompassAxes> compass_axes;  ///< the compass's axes on the car (none: as read)
  /// The magnetic declination, when the user or a config gives it. Else the World Magnetic
  /// Model's at the first position known (a start, a state, the first valid fix), on
  /// `decimal_year`.
  std::optional<double> declination_deg;
  double decimal_year = 2025.0;
  bool keep_route = false;  ///< keep the map epochs' decisions for route()
  bool gps_off = false;     ///< every fix withheld
  std::vector<std::pair<double, double>> gps_outages;  ///< fixes in [a, b) s withheld
};

/// One instant of input: a drive-log row, or one push of an embedding API (one field set).
struct DriveInstant {
  double time_s = 0.0;
  std::optional<GyroSample> gyro;
  std::optional<OdometerSample> odometer;
  std::optional<SpeedSample> speed;
  std::optional<CompassSample> compass;  ///< on the sensor's axes (the session turns them)
  std::optional<GpsFix> fix;
  std::optional<bool> reverse;  ///< the reverse gear's state, when the instant says it
};

/// Counts of what the session did besides the engine's own.
struct DriveSessionCounts {
  std::size_t instants = 0;
  std::size_t rows = 0;   ///< instants that made an output row
  std::size_t fixes = 0;  ///< fixes pushed (withheld ones not)
  std::size_t fixes_withheld = 0;
};

class DriveSession {
 public:
  /// Throws InputError when the declination must come from the World Magnetic Model and its
  /// file cannot be read (so a caller fails at start, not at the first fix).
  DriveSession(const EngineConfig& cfg, const maps::RoadNetwork* map,
               const DriveSessionSettings& settings);

  /// The instant's samples, in the order the engine wants them. True when it makes an output
  /// row: a gyro sample or a bridged gyro gap (with a gyro), a fix (without one).
  bool push(const DriveInstant& in);
  /// A drive-log row as one instant.
  bool pushRow(const DriveLogRow& row);
  /// What the input carries, once it is known (a drive log's header, a sensors stream's):
  /// before the first instant. A field left unknown keeps what the session had.
  void setInputs(const DriveInputs& inputs);

  /// A known start (and heading): the declination is taken there.
  void setStart(const LatLon& p, std::optional<double> heading_deg);
  /// A saved state: the declination is taken at its position, when it has one.
  void restoreState(const EngineState& s);
  /// A declination the user gives now (it replaces the policy's).
  void setDeclinationDeg(double d);

  /// TRACK.csv's status columns of the row being written (what came since the last row).
  TrackCsvWriter::Status takeRowStatus();
  /// The route decisions so far, the newest match included (needs `keep_route`).
  mapmatch::RouteDecisions routeDecisions() const;
  /// The route through routeDecisions() on `map` (the map the engine matches to).
  std::vector<mapmatch::RoutePiece> route(const maps::RoadNetwork& map) const;

  Engine& engine() { return engine_; }
  const Engine& engine() const { return engine_; }
  const DriveSessionCounts& counts() const { return counts_; }
  const SpeedFromFixes& speedFromFixes() const { return gps_speed_; }
  /// Whether the session steps with a gyro now.
  bool withGyro() const { return with_gyro_; }

 private:
  bool withheld(double time_s) const;
  void pushSamples(const DriveInstant& in);
  void pushFix(const GpsFix& f);
  void declinationAt(double lat_deg, double lon_deg);
  void noteRoute();

  DriveSessionSettings settings_;
  Engine engine_;
  SpeedFromFixes gps_speed_;
  mapmatch::RouteDecisions route_points_;
  DriveSessionCounts counts_;
  std::size_t last_epoch_ = 0;
  bool with_gyro_ = false;
  bool distance_sensor_ = false;
  bool reverse_ = false;
  bool declination_known_ = false;
  bool withheld_since_row_ = false;
};

}  // namespace nav::fusion
