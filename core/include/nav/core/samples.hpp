#pragma once
/// @file samples.hpp
/// Sensor samples and the engine's estimate. Units are in every field name; angles in degrees
/// where the name says `_deg`, heading clockwise from true north.

#include <cstdint>
#include <limits>

namespace nav {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Rate gyro about the car's vertical axis, raw (bias and scale error included).
struct GyroSample {
  double time_s = 0.0;
  double yaw_rate_dps = 0.0;  ///< deg/s, positive turning right (clockwise from above)
};

/// Two horizontal compass outputs in the vehicle frame, raw, any unit (uT typical).
struct CompassSample {
  double time_s = 0.0;
  double mag_x = 0.0;  ///< along the forward axis
  double mag_y = 0.0;  ///< along the left axis
};

/// Speedometer magnitude; direction of travel from `reverse`.
struct SpeedSample {
  double time_s = 0.0;
  double speed_mps = 0.0;  ///< >= 0
  bool reverse = false;
};

/// Cumulative odometer distance.
struct OdometerSample {
  double time_s = 0.0;
  double odometer_m = 0.0;
  bool reverse = false;
};

/// A GPS fix. Optional fields are NaN when the receiver did not give them.
struct GpsFix {
  double time_s = 0.0;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double hdop = kNaN;
  double acc_m = kNaN;  ///< 1-sigma horizontal, metres
  double speed_mps = kNaN;
  double course_deg = kNaN;  ///< course over ground, clockwise from true north
  double alt_m = kNaN;
};

/// What last corrected the position.
enum class PositionSource : std::uint8_t { kNone, kDeadReckoning, kGps, kMap };

/// Text of a PositionSource as written in TRACK.csv (`gps`, `map`, `dr`, empty for none).
const char* positionSourceName(PositionSource s);

/// The engine's current estimate. Position fields are NaN until a position is known.
struct Estimate {
  double time_s = 0.0;
  double lat_deg = kNaN;
  double lon_deg = kNaN;
  double heading_deg = kNaN;     ///< [0, 360), clockwise from true north
  double heading_sd_deg = kNaN;  ///< 1-sigma
  double pos_sd_m = kNaN;        ///< 1-sigma along the longer axis of the error ellipse
  double speed_mps = kNaN;
  double gyro_bias_dps = kNaN;
  double gyro_scale = kNaN;  ///< e of eq. 4: measured = (1 + e) true rate + bias
  double mag_off_x = kNaN;   ///< body magnetization, compass units
  double mag_off_y = kNaN;
  double mag_amp_x = kNaN;  ///< ellipse semi-axes (the paper's rx*Hi, ry*Hi)
  double mag_amp_y = kNaN;
  double odo_scale = kNaN;  ///< true distance / measured distance
  PositionSource source = PositionSource::kNone;
  std::int64_t way_id = 0;  ///< 0 when unmatched
  double match_conf = kNaN;
};

inline const char* positionSourceName(PositionSource s) {
  switch (s) {
    case PositionSource::kGps:
      return "gps";
    case PositionSource::kMap:
      return "map";
    case PositionSource::kDeadReckoning:
      return "dr";
    case PositionSource::kNone:
      break;
  }
  return "";
}

}  // namespace nav
