#pragma once
/// @file distance_check.hpp
/// Whether the car's own distance (odometer or speedometer) can be believed: a sensor stuck
/// at zero while GPS says the car drives (a failed wheel-speed sensor, a CAN message that
/// stopped changing) is found, and the distance is then taken from the GPS speed until the
/// sensor reads again. A single odometer step further than the car could have driven is
/// refused by the engine (Engine::pushOdometer), not here.
///
/// Real-time: no allocation; O(1) per call.

#include <cstddef>
#include <optional>
#include "nav/core/settings.hpp"

namespace nav::fusion {

struct DistanceCheckConfig {
  double stuck_min_gps_speed_mps = 3.0;     ///< GPS says the car moves at least this fast...
  double stuck_max_sensor_speed_mps = 0.3;  ///< ...while the sensor says at most this...
  double stuck_confirm_s = 2.0;             ///< ...for this long: the sensor is stuck
  double recover_fraction = 0.5;            ///< it reads this share of the GPS speed again: back
  double gps_speed_timeout_s = 2.0;         ///< a GPS speed older than this gives no distance
  /// An odometer step is refused when it is longer than the fastest plausible speed
  /// (PlausibilityLimits::max_speed_mps) over its interval plus this margin.
  double odometer_step_margin_m = 10.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, stuck_min_gps_speed_mps);
    NAV_SETTING(v, stuck_max_sensor_speed_mps);
    NAV_SETTING(v, stuck_confirm_s);
    NAV_SETTING(v, recover_fraction);
    NAV_SETTING(v, gps_speed_timeout_s);
    NAV_SETTING(v, odometer_step_margin_m);
  }
};

class DistanceCheck {
 public:
  explicit DistanceCheck(const DistanceCheckConfig& cfg = {}) : cfg_(cfg) {}

  /// The sensor's distance over one step, metres (its magnitude counts).
  void addSensorDistance(double metres);
  /// A GPS fix's speed over ground at `time_s` (NaN when the fix has none: nothing is judged).
  void addGpsSpeed(double time_s, double gps_speed_mps);
  /// The sensor is stuck: take the distance from distanceFromGps() instead.
  bool stuck() const { return stuck_; }
  /// The distance GPS implies over `dt_s` ending at `time_s` (0 once its speed is too old).
  double distanceFromGps(double time_s, double dt_s) const;
  /// The GPS speed, when the sensor is stuck and it is fresh (for the standstill detector).
  std::optional<double> gpsSpeedWhileStuck(double time_s) const;
  /// Times the sensor was found stuck, and the seconds driven on GPS speed.
  std::size_t episodes() const { return episodes_; }
  double stuckSeconds() const { return stuck_s_; }
  /// The clock jumped: judge afresh.
  void reset();

 private:
  DistanceCheckConfig cfg_;
  std::optional<double> last_gps_s_;
  double gps_speed_mps_ = 0.0;
  double sensor_m_ = 0.0;      ///< since the last GPS speed
  double suspicious_s_ = 0.0;  ///< GPS moving, sensor still, for this long
  bool stuck_ = false;
  std::size_t episodes_ = 0;
  double stuck_s_ = 0.0;
};

}  // namespace nav::fusion
