#include "nav/fusion/across_road_aid.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/across_road_model.hpp"

namespace nav::fusion {

Eigen::Vector2d lanePoint(const maps::RoadNetwork& net, EdgeIndex e, double offset_m,
                          double lane_offset_m) {
  const maps::EdgeProjection p = maps::pointAlongEdge(net, e, offset_m);
  Eigen::Vector2d v(p.snapped.east_m, p.snapped.north_m);
  if (net.edge(e).has_reverse) {  // keep to the lane: right of the bearing
    v += lane_offset_m * Eigen::Vector2d(std::cos(p.bearing_rad), -std::sin(p.bearing_rad));
  }
  return v;
}

AidDecision<1> AcrossRoadAid::propose(const MapEpoch& epoch, const NavFilter& filter) {
  if (!cfg_.enabled || !epoch.gps_quiet) return AidDecision<1>::none();
  const mapmatch::OnlineMatch& m = epoch.match;
  const double gap_deg = std::abs(
      radToDeg(wrapPi(m.bearing_rad + (epoch.reverse ? kPi : 0.0) - filter.state()(kTheta))));
  const double limit_deg =
      std::max(cfg_.max_heading_gap_deg, cfg_.heading_gap_sigmas * radToDeg(filter.headingSdRad()));
  if (gap_deg > limit_deg) {
    ++held_heading_gap_;
    return AidDecision<1>::none();
  }
  const Eigen::Vector2d lane = lanePoint(*epoch.net, m.edge, m.offset_m, cfg_.lane_offset_m);
  Proposal<1> p;
  p.measurement =
      models::acrossRoadMeasurement(filter.state(), {lane.x(), lane.y()}, m.bearing_rad, cfg_.sd_m);
  p.gate_chi2 = cfg_.gate_chi2;
  return AidDecision<1>::fuse(p);
}

}  // namespace nav::fusion
