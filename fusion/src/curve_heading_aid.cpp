#include "nav/fusion/curve_heading_aid.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/heading_model.hpp"

namespace nav::fusion {

std::optional<Proposal<1>> CurveHeadingAid::propose(const MapEpoch& epoch,
                                                    const NavFilter& filter) const {
  const double d = epoch.epoch_distance_m;
  const mapmatch::OnlineMatch& m = epoch.match;
  if (!cfg_.enabled || epoch.reverse || !epoch.epoch_turn_known || d < cfg_.min_distance_m ||
      m.offset_m < d) {
    return std::nullopt;
  }
  const double back = maps::pointAlongEdge(*epoch.net, m.edge, m.offset_m - d).bearing_rad;
  const double road_turn = wrapPi(m.bearing_rad - back);
  if (std::abs(road_turn - epoch.epoch_turn_rad) > degToRad(cfg_.follow_max_deg)) {
    return std::nullopt;
  }
  const double curvature_deg_per_m = radToDeg(std::abs(road_turn)) / d;
  const double along_sd_m = std::max(filter.positionSdM(), cfg_.min_along_sd_m);
  const double sd_deg = std::hypot(road_sd_deg_, curvature_deg_per_m * along_sd_m);
  if (sd_deg > cfg_.max_sd_deg) return std::nullopt;
  Proposal<1> p;
  p.measurement = models::courseMeasurement(filter.state(), m.bearing_rad, degToRad(sd_deg));
  p.gate_chi2 = cfg_.gate_chi2;
  return p;
}

}  // namespace nav::fusion
