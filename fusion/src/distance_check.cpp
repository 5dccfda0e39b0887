#include "nav/fusion/distance_check.hpp"

#include <cmath>

namespace nav::fusion {

void DistanceCheck::addSensorDistance(double metres) {
  if (std::isfinite(metres)) sensor_m_ += std::abs(metres);
}

void DistanceCheck::addGpsSpeed(double time_s, double gps_speed_mps) {
  if (!std::isfinite(gps_speed_mps) || !std::isfinite(time_s)) return;
  const std::optional<double> last = last_gps_s_;
  last_gps_s_ = time_s;
  gps_speed_mps_ = gps_speed_mps;
  if (!last || time_s <= *last) {
    sensor_m_ = 0.0;
    return;
  }
  const double dt = time_s - *last;
  const double sensor_speed = sensor_m_ / dt;
  sensor_m_ = 0.0;
  const bool gps_moving = gps_speed_mps >= cfg_.stuck_min_gps_speed_mps;
  if (stuck_) {
    stuck_s_ += dt;
    if (gps_moving && sensor_speed >= cfg_.recover_fraction * gps_speed_mps) stuck_ = false;
    return;
  }
  if (gps_moving && sensor_speed <= cfg_.stuck_max_sensor_speed_mps) {
    suspicious_s_ += dt;
    if (suspicious_s_ >= cfg_.stuck_confirm_s) {
      stuck_ = true;
      ++episodes_;
      suspicious_s_ = 0.0;
    }
  } else {
    suspicious_s_ = 0.0;
  }
}

double DistanceCheck::distanceFromGps(double time_s, double dt_s) const {
  if (!last_gps_s_ || time_s - *last_gps_s_ > cfg_.gps_speed_timeout_s) return 0.0;
  return gps_speed_mps_ * dt_s;
}

std::optional<double> DistanceCheck::gpsSpeedWhileStuck(double time_s) const {
  if (!stuck_ || !last_gps_s_ || time_s - *last_gps_s_ > cfg_.gps_speed_timeout_s) {
    return std::nullopt;
  }
  return gps_speed_mps_;
}

void DistanceCheck::reset() {
  last_gps_s_.reset();
  sensor_m_ = 0.0;
  suspicious_s_ = 0.0;
}

}  // namespace nav::fusion
