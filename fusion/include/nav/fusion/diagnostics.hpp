#pragma once
/// @file diagnostics.hpp
/// Everything the engine counted and decided, as one flat value: samples accepted and skipped,
/// what each aid fused and rejected, the calibration's state, when the heading started and
/// from what, and the sign checks. Front ends print it; they never reach into the filters.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/compass_aid.hpp"
#include "nav/fusion/gps_aid.hpp"
#include "nav/fusion/sign_check.hpp"
#include "nav/fusion/standstill.hpp"

namespace nav::fusion {

/// Samples by sensor and reason.
struct EngineCounters {
  std::size_t gyro = 0, gyro_invalid = 0, gyro_out_of_order = 0, gyro_gaps = 0;
  /// Gaps of the gyro bridged by the other sensors (Engine::bridgeGyroGap), and their steps.
  std::size_t gyro_gaps_bridged = 0, gyro_bridged_steps = 0;
  /// Steps of an input without any gyro (Engine::predictWithoutGyro: GPS-only live input, a
  /// drive log without yaw_rate_dps).
  std::size_t steps_without_gyro = 0;
  std::size_t time_jumps = 0;  ///< forward gaps over max_time_jump_s and clock resets backwards
  std::size_t compass = 0, compass_invalid = 0;
  std::size_t speed = 0, speed_invalid = 0;
  std::size_t odometer = 0, odometer_invalid = 0;
  std::size_t gps = 0, gps_invalid = 0;
  std::size_t stale = 0;  ///< compass, speed, odometer or GPS samples too old for the clock
  std::size_t frame_recentres = 0;
  std::size_t skipped() const {
    return gyro_invalid + gyro_out_of_order + compass_invalid + speed_invalid + odometer_invalid +
           gps_invalid + stale;
  }
};

/// What first gave the heading.
enum class HeadingOrigin : std::uint8_t { kNone, kCompass, kGpsCourse, kGpsMotion, kStart, kWarm };

/// Text of a HeadingOrigin ("compass", "GPS course", ...).
const char* headingOriginName(HeadingOrigin o);

struct MapDiagnostics {
  bool present = false;
  std::size_t epochs = 0, matched = 0, confident = 0;
  std::size_t road_heading_fused = 0, road_heading_rejected = 0, road_heading_widened = 0;
  std::size_t curve_heading_fused = 0, curve_heading_rejected = 0;
  std::size_t across_fused = 0, across_rejected = 0, across_held_heading_gap = 0;
  std::size_t turns_detected = 0, turn_fused = 0, turn_rejected = 0;
};

/// Every aid's status record (aid_decision.hpp): the last innovation, its variance, the test
/// ratio, fused or refused and why, when it last fused, and how often each.
struct AidStatuses {
  AidStatus compass;             ///< compass readings (eqs. 18-19)
  AidStatus gps_position;        ///< GPS fixes' positions
  AidStatus gps_course;          ///< GPS courses as headings
  AidStatus gps_speed;           ///< GPS speed against the speedometer
  AidStatus gps_motion_heading;  ///< the heading fitted to the GPS motion (starts only)
  AidStatus zero_rate;           ///< the gyro at a standstill
  AidStatus road_heading;        ///< the matched road's bearing on straights
  AidStatus curve_heading;       ///< the matched road's tangent on bends
  AidStatus junction_turn;       ///< where a turn at a junction was half done
  AidStatus across_road;         ///< the matched road's position across it

  /// Calls `f(name, status)` for each, in the order above; names are snake_case as in --json.
  template <class F>
  void forEach(F&& f) const {
    f("compass", compass);
    f("gps_position", gps_position);
    f("gps_course", gps_course);
    f("gps_speed", gps_speed);
    f("gps_motion_heading", gps_motion_heading);
    f("zero_rate", zero_rate);
    f("road_heading", road_heading);
    f("curve_heading", curve_heading);
    f("junction_turn", junction_turn);
    f("across_road", across_road);
  }
};

struct Diagnostics {
  EngineCounters samples;
  CompassCounters compass;
  CompassCalibrationState compass_state = CompassCalibrationState::kUnseen;
  std::optional<double> compass_calibrated_at_s;
  GpsCounters gps;
  /// Fixes whose consensus verdict was revised after they were given one (fix_consensus.hpp).
  std::size_t gps_revised_fixes = 0;
  StandstillCounters standstill;
  std::optional<double> heading_started_at_s;
  HeadingOrigin heading_origin = HeadingOrigin::kNone;
  std::size_t heading_restarts_from_gps_motion = 0;  ///< compass heading contradicted
  SignVerdict gyro_sign = SignVerdict::kUnknown;
  std::optional<double> gyro_sign_decided_at_s;
  double gyro_sign_decided_after_m = 0.0;
  SignVerdict compass_axes = SignVerdict::kUnknown;  ///< against the true turning
  bool compass_opposite_gyro = false;  ///< the raw compass turned against the yaw rate as given
  std::optional<double> compass_axes_decided_at_s;
  MapDiagnostics map;
  double distance_m = 0.0;  ///< driven, by the scaled odometry
  /// The filter found its state or covariance broken and started that part again (0 in a
  /// healthy run: a sign of inputs at the edge of their ranges).
  std::size_t filter_recoveries = 0;
  /// The speed sensor or odometer read 0 while GPS said the car drove: times, and the seconds
  /// the distance came from the GPS speed instead.
  std::size_t distance_sensor_stuck = 0;
  double distance_from_gps_s = 0.0;
  AidStatuses aids;
};

}  // namespace nav::fusion
