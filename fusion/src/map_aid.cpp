#include "nav/fusion/map_aid.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

MapAid::MapAid(const maps::RoadNetwork& net, const MapAidConfig& cfg)
    : net_(net), cfg_(cfg), matcher_(net, cfg.match, 5), turns_(cfg.turns) {}

template <typename F>
MeasurementStatus MapAid::corrected(PositionFilter& position, F&& correct) {
  const EastNorth before = position.position();
  const MeasurementStatus st = correct();
  const EastNorth after = position.position();
  corrections_ += Eigen::Vector2d(after.east_m - before.east_m, after.north_m - before.north_m);
  return st;
}

Eigen::Vector2d MapAid::lanePoint(EdgeIndex e, double offset_m) const {
  const maps::EdgeProjection p = maps::pointAlongEdge(net_, e, offset_m);
  Eigen::Vector2d v(p.snapped.east_m, p.snapped.north_m);
  if (net_.edge(e).has_reverse) {  // keep to the lane: right of the bearing
    v += cfg_.lane_offset_m * Eigen::Vector2d(std::cos(p.bearing_rad), -std::sin(p.bearing_rad));
  }
  return v;
}

bool MapAid::feedTurn(PositionFilter& position) {
  const TurnEvent ev = *pending_turn_;
  if (recent_edge_count_ < 2) return false;
  const EdgeIndex out = recent_edges_[0];
  std::optional<EdgeIndex> way_in;
  for (std::size_t k = 1; k < recent_edge_count_ && !way_in; ++k) {
    const maps::EdgeInfo& e = net_.edge(recent_edges_[k]);
    if (e.to == net_.edge(out).from && !(e.has_reverse && e.reverse == out)) {
      way_in = recent_edges_[k];
    }
  }
  if (!way_in) return false;  // the way in is not one junction before the way out
  const EdgeIndex in = *way_in;
  const double in_bearing = maps::pointAlongEdge(net_, in, net_.edge(in).length_m).bearing_rad;
  const double out_bearing = maps::pointAlongEdge(net_, out, 0.0).bearing_rad;
  const double road_turn = wrapPi(out_bearing - in_bearing);
  if (std::abs(wrapPi(road_turn - ev.turn_rad)) > degToRad(cfg_.turn_match_max_deg)) return false;
  // The car passed the junction where its turn was half done: in the corner of the two lanes.
  const EastNorth node = maps::pointAlongEdge(net_, out, 0.0).snapped;
  const Eigen::Vector2d corner = lanePoint(in, net_.edge(in).length_m) + lanePoint(out, 0.0) -
                                 Eigen::Vector2d(node.east_m, node.north_m);
  const Eigen::Vector2d was = ev.position_at_half + ev.correction_since;
  const auto st = corrected(
      position, [&] { return position.updateOffset(corner - was, cfg_.turn_point_sd_m); });
  if (st == MeasurementStatus::kFused) {
    ++counters_.turn_fused;
    return true;
  }
  ++counters_.turn_rejected;
  return false;
}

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

void MapAid::feedCurveHeading(HeadingFilter& heading, const PositionFilter& position) {
  // The car follows a bend when its gyro turned over the last epoch as the road bends over the
  // distance it drove; then the bearing at the matched point is a heading measurement whose
  // error grows with the bend's curvature times the position's along-road uncertainty.
  const double d = epoch_distance_m_;
  if (!std::isfinite(epoch_turn_rad_) || d < cfg_.curve_min_distance_m || last_.offset_m < d) {
    return;
  }
  const double back = maps::pointAlongEdge(net_, last_.edge, last_.offset_m - d).bearing_rad;
  const double road_turn = wrapPi(last_.bearing_rad - back);
  if (std::abs(road_turn - epoch_turn_rad_) > degToRad(cfg_.curve_follow_max_deg)) return;
  const double curvature_deg_per_m = radToDeg(std::abs(road_turn)) / d;
  const double along_sd_m = std::max(position.positionSdM(), 3.0);
  const double extra = curvature_deg_per_m * along_sd_m;
  const double sd = std::hypot(cfg_.road_heading_sd_deg, extra);
  if (sd > cfg_.curve_max_sd_deg) return;
  if (heading.updateHeading(radToDeg(last_.bearing_rad), sd) == MeasurementStatus::kFused) {
    ++counters_.curve_heading_fused;
  } else {
    ++counters_.heading_rejected;
  }
}

void MapAid::feedRoadHeading(double road_deg, bool vouched, HeadingFilter& heading) {
  auto st = heading.updateHeading(road_deg, cfg_.road_heading_sd_deg);
  if (st == MeasurementStatus::kRejectedGate) {
    const double disagreement_deg = wrap180Deg(road_deg - heading.headingDeg());
    const double sign = disagreement_deg > 0.0 ? 1.0 : -1.0;
    rejections_in_row_ = sign == last_rejection_sign_ ? rejections_in_row_ + 1 : 1;
    last_rejection_sign_ = sign;
    if (!vouched && rejections_in_row_ >= cfg_.heading_reset_after &&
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
  turns_.reset();
  pending_turn_.reset();
  recent_edge_count_ = 0;
}

mapmatch::Observation MapAid::observe(double time_s, bool reverse, const HeadingFilter& heading,
                                      const PositionFilter& position) {
  mapmatch::Observation o;
  o.time_s = time_s;
  o.position = position.position();
  o.sigma_m = std::max(position.positionSdM(), 3.0);
  o.heading_rad = degToRad(heading.headingDeg()) + (reverse ? kPi : 0.0);
  // The road bends where the car cuts corners and changes lanes: a loose heading term.
  o.heading_sd_rad = degToRad(heading.headingSdDeg() + cfg_.heading_match_sd_deg);
  o.distance_since_prev_m = first_ ? mapmatch::kUnknown : distance_since_m_;
  o.turn_since_prev_rad = first_ ? mapmatch::kUnknown : turn_since_rad_;
  o.gps = gps_since_;
  recent_turn_rad_[turn_slot_] = first_ ? kPi : turn_since_rad_;  // unknown: not straight
  epoch_turn_rad_ = first_ ? kUnknownTurn : turn_since_rad_;
  epoch_distance_m_ = first_ ? 0.0 : distance_since_m_;
  turn_slot_ = (turn_slot_ + 1) % kTurnEpochs;
  first_ = false;
  distance_since_m_ = 0.0;
  turn_since_rad_ = 0.0;
  gps_since_ = false;
  return o;
}

bool MapAid::carStraight() const {
  if (!cfg_.require_car_straight) return true;
  double turn_rad = 0.0;
  for (double t : recent_turn_rad_) turn_rad += std::abs(t);
  return turn_rad < degToRad(cfg_.straight_max_turn_deg);
}

void MapAid::noteMatchedEdge(EdgeIndex e) {
  if (recent_edge_count_ > 0 && recent_edges_[0] == e) return;
  for (std::size_t k = kEdgeHistory - 1; k > 0; --k) recent_edges_[k] = recent_edges_[k - 1];
  recent_edges_[0] = e;
  recent_edge_count_ = std::min(recent_edge_count_ + 1, kEdgeHistory);
}

bool MapAid::feedPosition(bool reverse, const HeadingFilter& heading, PositionFilter& position) {
  bool moved = false;
  if (cfg_.turn_feedback && pending_turn_ && !reverse && feedTurn(position)) {
    pending_turn_.reset();
    moved = true;
  }
  if (!cfg_.across_feedback) return moved;
  // A road at odds with a heading the filter is sure of: mid-turn, or a suspect match.
  const double gap_deg = std::abs(
      wrap180Deg(radToDeg(last_.bearing_rad) + (reverse ? 180.0 : 0.0) - heading.headingDeg()));
  if (gap_deg > std::max(cfg_.across_max_heading_gap_deg, 3.0 * heading.headingSdDeg())) {
    ++counters_.position_held_heading_gap;
    return moved;
  }
  const Eigen::Vector2d lane = lanePoint(last_.edge, last_.offset_m);
  const auto st = corrected(position, [&] {
    return position.updateAcrossRoad({lane.x(), lane.y()}, last_.bearing_rad,
                                     cfg_.road_lateral_sd_m);
  });
  if (st != MeasurementStatus::kFused) {
    ++counters_.position_rejected;
    return moved;
  }
  ++counters_.position_fused;
  return true;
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
  last_ = matcher_.push(observe(time_s, reverse, heading, position));
  // A turn waits at most a few epochs for a confident match after it.
  if (pending_turn_ && ++pending_turn_epochs_ > kTurnWaitEpochs) {
    pending_turn_.reset();
    pending_turn_epochs_ = 0;
  }
  if (!last_.matched) return false;
  ++counters_.matched;
  if (last_.ambiguous || last_.confidence < cfg_.min_confidence || speed_mps < cfg_.min_speed_mps) {
    return false;
  }
  if (cfg_.heading_feedback && carStraight() && roadStraight(last_.edge, last_.offset_m)) {
    // Another reference vouches for the heading: a calibrated compass fused lately, or GPS.
    const bool vouched =
        (heading.compassCalibrated() && time_s - compass_fused_at_s_ <= cfg_.compass_recent_s) ||
        time_s - last_gps_s_ <= cfg_.gps_quiet_s;
    feedRoadHeading(radToDeg(last_.bearing_rad) + (reverse ? 180.0 : 0.0), vouched, heading);
  } else if (cfg_.heading_feedback && cfg_.curve_heading_feedback && !reverse) {
    feedCurveHeading(heading, position);
  }
  noteMatchedEdge(last_.edge);
  if (!cfg_.position_feedback || time_s - last_gps_s_ <= cfg_.gps_quiet_s) return false;
  return feedPosition(reverse, heading, position);
}

}  // namespace nav::fusion
