#pragma once
/// @file curve_heading_aid.hpp
/// Map feedback on bends: when the car's gyro turned over the last epoch as the matched road
/// bends over the distance driven, the car follows the bend, and the road's bearing at the
/// matched point is a heading measurement (models/heading_model.hpp) whose error grows with the
/// bend's curvature times the position's along-road uncertainty (a wrong along-road position
/// reads the bearing at the wrong place).

#include <optional>

#include "nav/fusion/map_epoch.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

struct CurveHeadingConfig {
  bool enabled = true;
  double min_distance_m = 5.0;   ///< driven over the epoch
  double follow_max_deg = 3.0;   ///< gyro turn against the road's bend over the epoch
  double max_sd_deg = 6.0;       ///< a larger sd is a wrong match, not a drift: not used
  double min_along_sd_m = 3.0;   ///< the along-road uncertainty taken, at least
  double gate_chi2 = 10.8;       ///< 1 dof, 99.9 %
};

class CurveHeadingAid {
 public:
  /// `road_sd_deg`: the map's bearing accuracy on a straight (RoadHeadingConfig::sd_deg).
  CurveHeadingAid(const CurveHeadingConfig& cfg, double road_sd_deg)
      : cfg_(cfg), road_sd_deg_(road_sd_deg) {}
  std::optional<Proposal<1>> propose(const MapEpoch& epoch, const NavFilter& filter) const;
  void record(const UpdateResult& r) { record_.note(r); }
  const AidRecord& outcomes() const { return record_; }
  const CurveHeadingConfig& config() const { return cfg_; }

 private:
  CurveHeadingConfig cfg_;
  double road_sd_deg_;
  AidRecord record_;
};

}  // namespace nav::fusion
