#include "nav/fusion/motion_history.hpp"

#include "nav/core/angles.hpp"

namespace nav::fusion {

void MotionHistory::push(double time_s, const Eigen::Vector2d& position, double heading_rad) {
  if (!ring_.empty() && time_s < ring_.back(0).time_s + kMinSpacingS) return;
  ring_.push({time_s, position, heading_rad});
}

void MotionHistory::shift(double de_m, double dn_m) {
  for (std::size_t k = 0; k < ring_.size(); ++k)
    ring_.back(k).position += Eigen::Vector2d(de_m, dn_m);
}

std::optional<MotionHistory::Entry> MotionHistory::at(double time_s) const {
  if (ring_.size() == 0 || time_s > ring_.back(0).time_s ||
      time_s < ring_.back(ring_.size() - 1).time_s) {
    return std::nullopt;
  }
  for (std::size_t k = 0; k + 1 < ring_.size(); ++k) {
    const Entry& later = ring_.back(k);
    const Entry& earlier = ring_.back(k + 1);
    if (earlier.time_s > time_s) continue;
    const double span = later.time_s - earlier.time_s;
    const double w = span > 0.0 ? (time_s - earlier.time_s) / span : 1.0;
    Entry e;
    e.time_s = time_s;
    e.position = earlier.position + w * (later.position - earlier.position);
    e.heading_rad = earlier.heading_rad + w * wrapPi(later.heading_rad - earlier.heading_rad);
    return e;
  }
  return ring_.back(ring_.size() - 1);  // a single entry, and time_s is its time
}

}  // namespace nav::fusion
