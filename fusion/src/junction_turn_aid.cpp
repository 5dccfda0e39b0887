#include "nav/fusion/junction_turn_aid.hpp"

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/across_road_aid.hpp"
#include "nav/fusion/models/position_offset_model.hpp"

namespace nav::fusion {

void JunctionTurnAid::addMotion(double distance_m, double heading_rad, const EastNorth& p) {
  if (auto ev = detector_.add(distance_m, heading_rad, {p.east_m, p.north_m}, corrections_)) {
    pending_ = {ev, corrections_, 0};
    ++turns_detected_;
  }
}

void JunctionTurnAid::onEpoch() {
  if (pending_.turn && ++pending_.epochs > cfg_.wait_epochs) pending_ = {};
}

std::optional<EdgeIndex> JunctionTurnAid::wayIn(const MapEpoch& epoch) const {
  const maps::RoadNetwork& net = *epoch.net;
  const EdgeHistory& h = epoch.history;
  const EdgeIndex out = h.edges[0];
  // The match may briefly run on past a junction before the car turns: look a few edges back.
  for (std::size_t k = 1; k < h.count; ++k) {
    const maps::EdgeInfo& e = net.edge(h.edges[k]);
    if (e.to == net.edge(out).from && !(e.has_reverse && e.reverse == out)) return h.edges[k];
  }
  return std::nullopt;
}

AidDecision<2> JunctionTurnAid::propose(const MapEpoch& epoch, const NavFilter& filter) const {
  (void)filter;
  if (!active_ || !pending_.turn || !epoch.gps_quiet || epoch.reverse || epoch.history.count < 2) {
    return AidDecision<2>::none();
  }
  const std::optional<EdgeIndex> in = wayIn(epoch);
  if (!in) return AidDecision<2>::none();
  const maps::RoadNetwork& net = *epoch.net;
  const EdgeIndex out = epoch.history.edges[0];
  const double in_bearing = maps::pointAlongEdge(net, *in, net.edge(*in).length_m).bearing_rad;
  const double out_bearing = maps::pointAlongEdge(net, out, 0.0).bearing_rad;
  const double road_turn = wrapPi(out_bearing - in_bearing);
  if (std::abs(wrapPi(road_turn - pending_.turn->turn_rad)) > degToRad(cfg_.match_max_deg)) {
    return AidDecision<2>::none();
  }
  // The car passed the junction where its turn was half done: in the corner of the two lanes.
  const EastNorth node = maps::pointAlongEdge(net, out, 0.0).snapped;
  const Eigen::Vector2d corner = lanePoint(net, *in, net.edge(*in).length_m, lane_offset_m_) +
                                 lanePoint(net, out, 0.0, lane_offset_m_) -
                                 Eigen::Vector2d(node.east_m, node.north_m);
  const Eigen::Vector2d was = pending_.turn->position_at_half + pending_.turn->correction_since +
                              (corrections_ - pending_.corrections_at_event);
  Proposal<2> p;
  p.measurement = models::positionOffsetMeasurement(corner - was, cfg_.point_sd_m);
  p.gate_chi2 = cfg_.gate_chi2;
  return AidDecision<2>::fuse(p);
}

void JunctionTurnAid::afterUpdate(const UpdateResult& r) {
  if (r.fused()) pending_ = {};
}

void JunctionTurnAid::reset() {
  detector_.reset();
  pending_ = {};
}

}  // namespace nav::fusion
