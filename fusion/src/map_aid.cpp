#include "nav/fusion/map_aid.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

void EdgeHistory::note(EdgeIndex e) {
  if (count > 0 && edges[0] == e) return;
  for (std::size_t k = kSize - 1; k > 0; --k) edges[k] = edges[k - 1];
  edges[0] = e;
  count = std::min(count + 1, kSize);
}

MapAid::MapAid(const maps::RoadNetwork& net, const MapAidConfig& cfg)
    : net_(net),
      cfg_(cfg),
      matcher_(net, cfg.match, cfg.lag_epochs),
      road_heading_(cfg.road_heading),
      curve_heading_(cfg.curve_heading, cfg.road_heading.sd_deg),
      across_road_(cfg.across_road),
      junction_(cfg.junction_turn, cfg.across_road.lane_offset_m, cfg.across_road.enabled) {
  motion_.recent_turn_rad.fill(kPi);  // unknown: not straight
}

void MapAid::addMotion(double distance_m, double turn_rad, double heading_rad, const EastNorth& p) {
  motion_.distance_since_m += distance_m;
  motion_.turn_since_rad += turn_rad;
  junction_.addMotion(distance_m, heading_rad, p);
}

void MapAid::noteGps(double time_s) {
  motion_.last_gps_s = time_s;
  motion_.gps_since = true;
}

void MapAid::resetClock() {
  motion_ = Motion{};
  motion_.recent_turn_rad.fill(kPi);
  matcher_.reset();
  last_ = {};
  road_heading_.reset();
  junction_.reset();
}

mapmatch::Observation MapAid::observe(double time_s, bool reverse, const NavFilter& filter) {
  Motion& m = motion_;
  mapmatch::Observation o;
  o.time_s = time_s;
  o.position = {filter.state()(kEast), filter.state()(kNorth)};
  o.sigma_m = std::max(filter.positionSdM(), cfg_.min_match_sigma_m);
  o.heading_rad = filter.state()(kTheta) + (reverse ? kPi : 0.0);
  // The road bends where the car cuts corners and changes lanes: a loose heading term.
  o.heading_sd_rad = filter.headingSdRad() + degToRad(cfg_.heading_match_sd_deg);
  o.distance_since_prev_m = m.first ? mapmatch::kUnknown : m.distance_since_m;
  o.turn_since_prev_rad = m.first ? mapmatch::kUnknown : m.turn_since_rad;
  o.gps = m.gps_since;
  m.recent_turn_rad[m.turn_slot] = m.first ? kPi : m.turn_since_rad;
  m.turn_slot = (m.turn_slot + 1) % kStraightEpochs;
  m.epoch_turn_known = !m.first;
  m.epoch_turn_rad = m.turn_since_rad;
  m.epoch_distance_m = m.first ? 0.0 : m.distance_since_m;
  m.first = false;
  m.distance_since_m = 0.0;
  m.turn_since_rad = 0.0;
  m.gps_since = false;
  return o;
}

bool MapAid::carStraight() const {
  double turn_rad = 0.0;
  for (double t : motion_.recent_turn_rad) turn_rad += std::abs(t);
  return turn_rad < degToRad(cfg_.car_straight_max_turn_deg);
}

std::optional<MapEpoch> MapAid::step(double time_s, double speed_mps, bool reverse,
                                     const NavFilter& filter, std::optional<double> compass_fused_s,
                                     bool compass_calibrated) {
  if ((motion_.next_epoch_s && time_s < *motion_.next_epoch_s) || !filter.headingKnown() ||
      !filter.positionKnown()) {
    return std::nullopt;
  }
  motion_.next_epoch_s = time_s + cfg_.epoch_interval_s;
  ++counters_.epochs;
  last_ = matcher_.push(observe(time_s, reverse, filter));
  junction_.onEpoch();
  if (!last_.matched) return std::nullopt;
  ++counters_.matched;
  if (last_.ambiguous || last_.confidence < cfg_.min_confidence || speed_mps < cfg_.min_speed_mps) {
    return std::nullopt;
  }
  ++counters_.confident;
  motion_.history.note(last_.edge);
  MapEpoch e;
  e.net = &net_;
  e.time_s = time_s;
  e.match = last_;
  e.reverse = reverse;
  e.car_straight = carStraight();
  e.epoch_turn_rad = motion_.epoch_turn_rad;
  e.epoch_turn_known = motion_.epoch_turn_known;
  e.epoch_distance_m = motion_.epoch_distance_m;
  const bool gps_recent = motion_.last_gps_s && time_s - *motion_.last_gps_s <= cfg_.gps_quiet_s;
  e.gps_quiet = !gps_recent;
  e.heading_vouched = gps_recent || (compass_calibrated && compass_fused_s &&
                                     time_s - *compass_fused_s <= cfg_.compass_recent_s);
  e.history = motion_.history;
  return e;
}

}  // namespace nav::fusion
