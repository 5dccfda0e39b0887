#include "nav/fusion/road_heading_aid.hpp"

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/heading_model.hpp"

namespace nav::fusion {

bool RoadHeadingAid::roadStraight(const maps::RoadNetwork& net, EdgeIndex e,
                                  double offset_m) const {
  const double len = net.edge(e).length_m;
  const double w = cfg_.straight_window_m;
  if (offset_m < w || offset_m > len - w) return false;  // near a junction: not for heading
  const double b0 = maps::pointAlongEdge(net, e, offset_m - w).bearing_rad;
  const double b1 = maps::pointAlongEdge(net, e, offset_m).bearing_rad;
  const double b2 = maps::pointAlongEdge(net, e, offset_m + w).bearing_rad;
  const double lim = degToRad(cfg_.straight_max_turn_deg);
  return std::abs(wrapPi(b1 - b0)) < lim && std::abs(wrapPi(b2 - b1)) < lim;
}

AidDecision<1> RoadHeadingAid::propose(const MapEpoch& epoch, const NavFilter& filter) {
  if (!cfg_.enabled || (cfg_.require_car_straight && !epoch.car_straight) ||
      !roadStraight(*epoch.net, epoch.match.edge, epoch.match.offset_m)) {
    return AidDecision<1>::none();
  }
  const double road = epoch.match.bearing_rad + (epoch.reverse ? kPi : 0.0);
  Proposal<1> p;
  p.measurement = models::courseMeasurement(filter.state(), road, degToRad(cfg_.sd_deg));
  p.gate_chi2 = cfg_.gate_chi2;
  pending_ = p;
  return AidDecision<1>::fuse(p);
}

AidDecision<1> RoadHeadingAid::afterUpdate(const UpdateResult& r, const MapEpoch& epoch,
                                           const NavFilter& filter) {
  if (r.fused()) {
    run_ = {};
    return AidDecision<1>::none();
  }
  if (r.outcome != UpdateOutcome::kRejectedGate) return AidDecision<1>::none();
  const double road = epoch.match.bearing_rad + (epoch.reverse ? kPi : 0.0);
  const double disagreement = wrapPi(road - filter.state()(kTheta));
  const double sign = disagreement > 0.0 ? 1.0 : -1.0;
  run_.in_row = sign == run_.sign ? run_.in_row + 1 : 1;
  run_.sign = sign;
  if (epoch.heading_vouched || run_.in_row < cfg_.overconfidence_after ||
      std::abs(disagreement) >= degToRad(cfg_.overconfidence_max_deg)) {
    return AidDecision<1>::none();
  }
  Widening w;
  w.state = kTheta;
  w.var = disagreement * disagreement;
  return AidDecision<1>::widen(w, pending_);
}

void RoadHeadingAid::reset() { run_ = {}; }

}  // namespace nav::fusion
