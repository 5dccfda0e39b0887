#pragma once
/// @file across_road_aid.hpp
/// Map feedback while GPS is quiet: the car is on the matched road's lane
/// (models/across_road_model.hpp): right of a two-way road's centreline by the lane offset,
/// on a one-way road's centreline. Not where the road's bearing is at odds with a confident
/// heading (mid-turn, or a suspect match).

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/map_epoch.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

struct AcrossRoadConfig {
  bool enabled = true;
  double sd_m = 6.0;  ///< lane and map error across the road
  /// Where the car drives on a two-way road: this far right of the centreline (negative:
  /// left-hand traffic). One-way roads: on the centreline.
  double lane_offset_m = 1.75;
  /// Not where the road's bearing is further than this (or heading_gap_sigmas heading sd) from
  /// the car's heading.
  double max_heading_gap_deg = 15.0;
  double heading_gap_sigmas = 3.0;
  double gate_chi2 = 13.8;  ///< 1 dof; as a GPS fix's

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, enabled);
    NAV_SETTING(v, sd_m);
    NAV_SETTING(v, lane_offset_m);
    NAV_SETTING(v, max_heading_gap_deg);
    NAV_SETTING(v, heading_gap_sigmas);
    NAV_SETTING(v, gate_chi2);
  }
};

/// Where on `e`'s lane (not its centreline) the car drives at `offset_m`.
Eigen::Vector2d lanePoint(const maps::RoadNetwork& net, EdgeIndex e, double offset_m,
                          double lane_offset_m);

class AcrossRoadAid {
 public:
  explicit AcrossRoadAid(const AcrossRoadConfig& cfg) : cfg_(cfg) {}
  AidDecision<1> propose(const MapEpoch& epoch, const NavFilter& filter);
  /// The status record (aid_decision.hpp), kept by the engine as it applies the decisions.
  AidStatus& status() { return status_; }
  const AidStatus& status() const { return status_; }
  /// Epochs held back because the road disagreed with the heading.
  std::size_t heldHeadingGap() const { return held_heading_gap_; }
  const AcrossRoadConfig& config() const { return cfg_; }

 private:
  AcrossRoadConfig cfg_;
  AidStatus status_;
  std::size_t held_heading_gap_ = 0;
};

}  // namespace nav::fusion
