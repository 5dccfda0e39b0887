// The distance of each filter step from the car's own sensors (distance_source.hpp).
#include "nav/fusion/distance_source.hpp"

#include <algorithm>
#include <cmath>

namespace nav::fusion {

void DistanceSource::addSpeed(const SpeedSample& s) {
  speed_mps_ = s.speed_mps;
  speed_time_s_ = s.time_s;
  reverse_ = s.reverse;
}

bool DistanceSource::implausibleOdometerStep(const OdometerSample& s) const {
  const double step = s.odometer_m - last_odometer_m_;
  if (step < 0.0) return true;
  const double dt = last_odometer_time_s_ ? std::max(s.time_s - *last_odometer_time_s_, 0.0) : 0.0;
  return step > limits_.max_speed_mps * dt + check_cfg_.odometer_step_margin_m;
}

DistanceSource::OdometerStep DistanceSource::addOdometer(const OdometerSample& s) {
  OdometerStep out;
  if (have_odometer_ && implausibleOdometerStep(s)) {
    // Backwards (a reset counter) or further than the car can drive: not driven. The count
    // starts again from this reading.
    out.refused = true;
    last_odometer_m_ = s.odometer_m;
    last_odometer_time_s_ = s.time_s;
    return out;
  }
  if (have_odometer_) {
    const double step = s.odometer_m - last_odometer_m_;
    pending_odometer_m_ += step * (s.reverse ? -1.0 : 1.0);
    if (last_odometer_time_s_ && s.time_s > *last_odometer_time_s_) {
      out.speed_mps = step / (s.time_s - *last_odometer_time_s_);
    }
  }
  last_odometer_m_ = s.odometer_m;
  last_odometer_time_s_ = s.time_s;
  have_odometer_ = true;
  reverse_ = s.reverse;
  return out;
}

bool DistanceSource::addGpsSpeed(double time_s, double gps_speed_mps) {
  const std::size_t before = check_.episodes();
  check_.addGpsSpeed(time_s, gps_speed_mps);
  return check_.episodes() > before;
}

double DistanceSource::sensorDistance(double time_s, double dt_s) {
  if (have_odometer_) {
    const double d = pending_odometer_m_;
    pending_odometer_m_ = 0.0;
    return d;
  }
  if (speed_time_s_ && time_s - *speed_time_s_ <= time_.speed_timeout_s) {
    return speed_mps_ * dt_s * (reverse_ ? -1.0 : 1.0);
  }
  return 0.0;
}

double DistanceSource::take(double time_s, double dt_s, double odo_scale) {
  const double d = sensorDistance(time_s, dt_s);
  check_.addSensorDistance(d);
  if (!check_.stuck()) return d;
  // The sensor is stuck: the GPS speed gives the true distance.
  return check_.distanceFromGps(time_s, dt_s) * (reverse_ ? -1.0 : 1.0) / odo_scale;
}

void DistanceSource::onTimeJump() {
  check_.reset();
  pending_odometer_m_ = 0.0;
  speed_time_s_.reset();
  last_odometer_time_s_.reset();
}

}  // namespace nav::fusion
