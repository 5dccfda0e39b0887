#pragma once
/// @file distance_source.hpp
/// The distance the car drove over each filter step, from its own sensors: the odometer's
/// increments when it has one, else the speedometer's speed times the step; reversed when the
/// car backs up; and, while the sensor is stuck at zero as GPS says the car drives
/// (distance_check.hpp), the GPS speed's distance instead. It keeps the last speed and whether
/// it is fresh, and refuses an odometer step the car cannot have driven.
///
/// Real-time rules: O(1), no allocation, no exceptions.

#include <cmath>
#include <optional>

#include "nav/core/plausibility.hpp"
#include "nav/core/samples.hpp"
#include "nav/fusion/distance_check.hpp"
#include "nav/fusion/engine_config.hpp"

namespace nav::fusion {

class DistanceSource {
 public:
  DistanceSource(const DistanceCheckConfig& check, const TimeConfig& time,
                 const PlausibilityLimits& limits)
      : check_(check), check_cfg_(check), time_(time), limits_(limits) {}

  /// A speedometer reading (already checked for range and age).
  void addSpeed(const SpeedSample& s);
  /// What an odometer reading gave: refused (backwards, a reset counter, or further than the
  /// car can drive: the count starts again from it), and the mean speed of its step (none for
  /// the first or a step of no time).
  struct OdometerStep {
    bool refused = false;
    std::optional<double> speed_mps;
  };
  OdometerStep addOdometer(const OdometerSample& s);
  /// A GPS fix's speed for the stuck-sensor check. True when the sensor was found stuck by it.
  bool addGpsSpeed(double time_s, double gps_speed_mps);

  /// The distance of the step of `dt_s` ending at `time_s`, as the filter takes it: the
  /// sensor's, or while it is stuck the GPS speed's divided by `odo_scale` (the filter scales
  /// the measured distance by it). Signed: negative backing up.
  double take(double time_s, double dt_s, double odo_scale);
  /// The speed the standstill detector is given: the sensor's, or GPS's while it is stuck.
  double speedForStandstill(double time_s, double sensor_speed_mps) const {
    return check_.gpsSpeedWhileStuck(time_s).value_or(sensor_speed_mps);
  }
  /// The clock jumped: what was pending and the last speed belong to the old time.
  void onTimeJump();

  bool haveOdometer() const { return have_odometer_; }
  bool reverse() const { return reverse_; }
  /// The last speedometer reading, m/s (0 before any).
  double speedMps() const { return speed_mps_; }
  /// A speedometer reading no further than TimeConfig::speed_timeout_s from `time_s`.
  bool speedFresh(double time_s) const {
    return speed_time_s_ && std::abs(time_s - *speed_time_s_) <= time_.speed_timeout_s;
  }
  const DistanceCheck& check() const { return check_; }

 private:
  double sensorDistance(double time_s, double dt_s);
  bool implausibleOdometerStep(const OdometerSample& s) const;

  DistanceCheck check_;
  DistanceCheckConfig check_cfg_;
  TimeConfig time_;
  PlausibilityLimits limits_;
  double speed_mps_ = 0.0;
  std::optional<double> speed_time_s_;
  bool reverse_ = false;
  bool have_odometer_ = false;
  double last_odometer_m_ = 0.0;
  std::optional<double> last_odometer_time_s_;
  double pending_odometer_m_ = 0.0;
};

}  // namespace nav::fusion
