#include "nav/fusion/turn_detector.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

void TurnDetector::reset() {
  ring_.clear();
  have_heading_ = false;
  last_event_end_m_.reset();
}

std::optional<TurnEvent> TurnDetector::add(double distance_m, double heading_rad,
                                           const Eigen::Vector2d& position,
                                           const Eigen::Vector2d& corrections_total) {
  if (have_heading_) turn_rad_ += wrapPi(heading_rad - last_heading_rad_);
  last_heading_rad_ = heading_rad;
  have_heading_ = true;
  distance_m_ += std::abs(distance_m);
  if (!ring_.empty() && distance_m_ - back(0).distance_m < cfg_.sample_spacing_m) {
    return std::nullopt;
  }
  ring_.push({distance_m_, turn_rad_, heading_rad, position, corrections_total});
  auto ev = check();
  if (ev) last_event_end_m_ = ev->end_distance_m;
  return ev;
}

std::optional<TurnEvent> TurnDetector::check() const {
  // Newest back: [straight after][turn][straight before], each found by distance.
  const double now = back(0).distance_m;
  const double straight_before = degToRad(cfg_.straight_max_turn_deg);
  const double straight_after = degToRad(cfg_.straight_after_max_turn_deg);
  const double still = degToRad(cfg_.arc_min_turn_deg_per_m) * cfg_.sample_spacing_m;
  // End of the turn: straight_length_m back, with the heading steady since.
  std::size_t end = 0;
  while (end + 1 < ring_.size() && now - back(end).distance_m < cfg_.straight_length_m) ++end;
  if (now - back(end).distance_m < cfg_.straight_length_m) return std::nullopt;
  if (std::abs(back(0).turn_rad - back(end).turn_rad) > straight_after) return std::nullopt;
  // Start: the latest sample within max_turn_length_m before the end from which the car has
  // turned at least min_turn_deg, with a straight before it.
  const double min_turn = degToRad(cfg_.min_turn_deg);
  for (std::size_t start = end + 1; start < ring_.size(); ++start) {
    const Sample& s = back(start);
    if (back(end).distance_m - s.distance_m > cfg_.max_turn_length_m) break;
    if (last_event_end_m_ && s.distance_m <= *last_event_end_m_) break;  // reported already
    if (std::abs(back(end).turn_rad - s.turn_rad) < min_turn) continue;
    std::size_t before = start;
    while (before + 1 < ring_.size() &&
           s.distance_m - back(before).distance_m < cfg_.straight_length_m)
      ++before;
    if (s.distance_m - back(before).distance_m < cfg_.straight_length_m) return std::nullopt;
    if (std::abs(s.turn_rad - back(before).turn_rad) > straight_before) continue;
    // Widen to the whole arc: back to where the heading stops changing, forward likewise.
    std::size_t first = start, last = end;
    while (first + 1 < before && std::abs(back(first).turn_rad - back(first + 1).turn_rad) > still)
      ++first;
    while (last > 0 && std::abs(back(last - 1).turn_rad - back(last).turn_rad) > still) --last;
    const double turn = back(last).turn_rad - back(first).turn_rad;
    // Half the turn done: walk forward from the first sample of the arc.
    std::size_t half = first;
    while (half > last &&
           std::abs(back(half).turn_rad - back(first).turn_rad) < 0.5 * std::abs(turn)) {
      --half;
    }
    TurnEvent ev;
    ev.turn_rad = turn;
    ev.heading_before_rad = back(first).heading_rad;
    ev.position_at_half = back(half).position;
    ev.correction_since = back(0).corrections - back(half).corrections;
    ev.distance_since_half_m = now - back(half).distance_m;
    ev.end_distance_m = back(last).distance_m;
    return ev;
  }
  return std::nullopt;
}

}  // namespace nav::fusion
