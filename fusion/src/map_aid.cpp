#include "nav/fusion/map_aid.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

MapAid::MapAid(const maps::RoadNetwork& net, const MapAidConfig& cfg)
    : net_(net), cfg_(cfg), matcher_(net, cfg.match, 5) {}

bool MapAid::roadStraight(EdgeIndex e, double offset_m) const {
  const double len = net_.edge(e).length_m;
  const double w = cfg_.straight_window_m;
  if (offset_m < w || offset_m > len - w) return false;  // near a junction: not for heading
  const double b0 = maps::pointAlongEdge(net_, e, offset_m - w).bearing_rad;
  const double b1 = maps::pointAlongEdge(net_, e, offset_m).bearing_rad;
  const double b2 = maps::pointAlongEdge(net_, e, offset_m + w).bearing_rad;
  const double lim = degToRad(cfg_.straight_max_turn_deg);
  return std::abs(wrapPi(b1 - b0)) < lim && std::abs(wrapPi(b2 - b1)) < lim;
}

void MapAid::feedRoadHeading(double road_deg, bool compass_vouches, HeadingFilter& heading) {
  auto st = heading.updateHeading(road_deg, cfg_.road_heading_sd_deg);
  if (st == MeasurementStatus::kRejectedGate) {
    const double disagreement_deg = wrap180Deg(road_deg - heading.headingDeg());
    const double sign = disagreement_deg > 0.0 ? 1.0 : -1.0;
    rejections_in_row_ = sign == last_rejection_sign_ ? rejections_in_row_ + 1 : 1;
    last_rejection_sign_ = sign;
    if (!compass_vouches && rejections_in_row_ >= cfg_.heading_reset_after &&
        std::abs(disagreement_deg) < cfg_.heading_reset_max_deg) {
      heading.widenHeading(std::abs(disagreement_deg));
      st = heading.updateHeading(road_deg, cfg_.road_heading_sd_deg);
      ++counters_.heading_resets;
    }
  }
  if (st == MeasurementStatus::kFused) {
    ++counters_.heading_fused;
    rejections_in_row_ = 0;
    last_rejection_sign_ = 0.0;
  } else {
    ++counters_.heading_rejected;
  }
}

void MapAid::resetClock() {
  rejections_in_row_ = 0;
  last_rejection_sign_ = 0.0;
  compass_fused_at_s_ = -1e300;
  recent_turn_rad_.fill(kPi);
  matcher_.reset();
  last_ = {};
  next_epoch_s_ = -1e300;
  last_gps_s_ = -1e300;
  distance_since_m_ = 0.0;
  turn_since_rad_ = 0.0;
  gps_since_ = false;
  first_ = true;
}

bool MapAid::step(double time_s, double speed_mps, bool reverse, HeadingFilter& heading,
                  PositionFilter& position) {
  if (time_s < next_epoch_s_ || !heading.initialized() || !position.initialized()) return false;
  next_epoch_s_ = time_s + cfg_.epoch_interval_s;
  ++counters_.epochs;
  if (heading.counters().compass_fused != compass_fused_seen_) {
    compass_fused_seen_ = heading.counters().compass_fused;
    compass_fused_at_s_ = time_s;
  }
  mapmatch::Observation o;
  o.time_s = time_s;
  o.position = position.position();
  o.sigma_m = std::max(position.positionSdM(), 3.0);
  o.heading_rad = degToRad(heading.headingDeg()) + (reverse ? kPi : 0.0);
  // The road bends where the car cuts corners and changes lanes: a loose heading term.
  o.heading_sd_rad = degToRad(heading.headingSdDeg() + cfg_.heading_match_sd_deg);
  o.distance_since_prev_m = first_ ? mapmatch::kUnknown : distance_since_m_;
  o.turn_since_prev_rad = first_ ? mapmatch::kUnknown : turn_since_rad_;
  recent_turn_rad_[turn_slot_] = first_ ? kPi : turn_since_rad_;  // unknown: not straight
  turn_slot_ = (turn_slot_ + 1) % kTurnEpochs;
  double car_turn_rad = 0.0;
  for (double t : recent_turn_rad_) car_turn_rad += std::abs(t);
  const bool car_straight =
      !cfg_.require_car_straight || std::abs(car_turn_rad) < degToRad(cfg_.straight_max_turn_deg);
  o.gps = gps_since_;
  first_ = false;
  distance_since_m_ = 0.0;
  turn_since_rad_ = 0.0;
  gps_since_ = false;
  last_ = matcher_.push(o);
  if (!last_.matched) return false;
  ++counters_.matched;
  if (last_.ambiguous || last_.confidence < cfg_.min_confidence || speed_mps < cfg_.min_speed_mps) {
    return false;
  }
  if (cfg_.heading_feedback && car_straight && roadStraight(last_.edge, last_.offset_m)) {
    const bool compass_vouches =
        heading.compassCalibrated() && time_s - compass_fused_at_s_ <= cfg_.compass_recent_s;
    feedRoadHeading(radToDeg(last_.bearing_rad) + (reverse ? 180.0 : 0.0), compass_vouches,
                    heading);
  }
  if (cfg_.position_feedback && time_s - last_gps_s_ > cfg_.gps_quiet_s) {
    EastNorth lane = last_.snapped;
    if (net_.edge(last_.edge).has_reverse) {  // keep to the lane: right of the bearing
      lane.east_m += cfg_.lane_offset_m * std::cos(last_.bearing_rad);
      lane.north_m -= cfg_.lane_offset_m * std::sin(last_.bearing_rad);
    }
    const auto st = position.updateAcrossRoad(lane, last_.bearing_rad, cfg_.road_lateral_sd_m);
    if (st == MeasurementStatus::kFused) {
      ++counters_.position_fused;
      return true;
    }
    ++counters_.position_rejected;
  }
  return false;
}

}  // namespace nav::fusion
