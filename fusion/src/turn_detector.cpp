#include "nav/fusion/turn_detector.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

void TurnDetector::reset() {
  size_ = 0;
  head_ = 0;
  have_heading_ = false;
  last_event_distance_m_ = -1e300;
}

std::optional<TurnEvent> TurnDetector::add(double distance_m, double heading_rad,
                                           const Eigen::Vector2d& position,
                                           const Eigen::Vector2d& corrections_total) {
  if (have_heading_) turn_rad_ += wrapPi(heading_rad - last_heading_rad_);
  last_heading_rad_ = heading_rad;
  have_heading_ = true;
  distance_m_ += std::abs(distance_m);
  if (size_ > 0 && distance_m_ - back(0).distance_m < cfg_.sample_spacing_m) return std::nullopt;
  head_ = (head_ + 1) % kRing;
  ring_[head_] = {distance_m_, turn_rad_, heading_rad, position, corrections_total};
  if (size_ < kRing) ++size_;
  auto ev = check();
  if (ev) last_event_distance_m_ = distance_m_;
  return ev;
}

std::optional<TurnEvent> TurnDetector::check() const {
  // Newest back: [straight after][turn][straight before], each found by distance.
  const double now = back(0).distance_m;
  const double need = cfg_.max_turn_length_m + 2.0 * cfg_.straight_length_m;
  if (size_ < 3 || now - back(size_ - 1).distance_m < need) return std::nullopt;
  if (now - last_event_distance_m_ < need) return std::nullopt;  // that turn was reported
  const double straight = degToRad(cfg_.straight_max_turn_deg);
  // End of the turn: straight_length_m back.
  std::size_t end = 0;
  while (end + 1 < size_ && now - back(end).distance_m < cfg_.straight_length_m) ++end;
  if (std::abs(back(0).turn_rad - back(end).turn_rad) > straight) return std::nullopt;
  // Start of the turn: the latest sample within max_turn_length_m before the end whose
  // preceding straight_length_m is straight and from which the turn is at least min_turn.
  const double min_turn = degToRad(cfg_.min_turn_deg);
  for (std::size_t start = end + 1; start < size_; ++start) {
    const Sample& s = back(start);
    if (back(end).distance_m - s.distance_m > cfg_.max_turn_length_m) break;
    const double turn = back(end).turn_rad - s.turn_rad;
    if (std::abs(turn) < min_turn) continue;
    std::size_t before = start;
    while (before + 1 < size_ && s.distance_m - back(before).distance_m < cfg_.straight_length_m)
      ++before;
    if (s.distance_m - back(before).distance_m < cfg_.straight_length_m) return std::nullopt;
    if (std::abs(s.turn_rad - back(before).turn_rad) > straight) continue;
    // Half the turn done: walk forward from the start.
    std::size_t half = start;
    while (half > end && std::abs(back(half).turn_rad - s.turn_rad) < 0.5 * std::abs(turn)) --half;
    TurnEvent ev;
    ev.turn_rad = turn;
    ev.heading_before_rad = s.heading_rad;
    ev.position_at_half = back(half).position;
    ev.correction_since = back(0).corrections - back(half).corrections;
    ev.distance_since_half_m = now - back(half).distance_m;
    return ev;
  }
  return std::nullopt;
}

}  // namespace nav::fusion
