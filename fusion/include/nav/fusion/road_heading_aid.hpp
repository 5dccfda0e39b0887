#pragma once
/// @file road_heading_aid.hpp
/// Map feedback: where the matched road is straight over the recent distance and the car drove
/// straight too, the road's bearing in the direction of travel is a heading measurement
/// (models/heading_model.hpp). It also keeps the gyro bias and the compass calibrated on long
/// straights, through the filter's correlations. After several road headings in a row are
/// rejected on the same side, the filter is taken to be overconfident (an unmodelled gyro scale
/// error over many turns, say): its heading is widened by the disagreement and the road heading
/// offered again; never while another reference vouches for the heading.

#include <cstddef>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/map_epoch.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

struct RoadHeadingConfig {
  bool enabled = true;
  double sd_deg = 1.5;              ///< map accuracy of a straight road's bearing (40 m baseline)
  double straight_window_m = 20.0;  ///< the road must be straight this far back and ahead
  double straight_max_turn_deg = 3.0;
  /// The car must have driven straight too (MapEpoch::car_straight): after a hairpin it aligns
  /// with the road only slowly.
  bool require_car_straight = true;
  int overconfidence_after = 3;          ///< rejections in a row on one side
  double overconfidence_max_deg = 60.0;  ///< a bigger disagreement is a wrong match
  double gate_chi2 = 10.8;               ///< 1 dof, 99.9 %

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, enabled);
    NAV_SETTING(v, sd_deg);
    NAV_SETTING(v, straight_window_m);
    NAV_SETTING(v, straight_max_turn_deg);
    NAV_SETTING(v, require_car_straight);
    NAV_SETTING(v, overconfidence_after);
    NAV_SETTING(v, overconfidence_max_deg);
    NAV_SETTING(v, gate_chi2);
  }
};

class RoadHeadingAid {
 public:
  explicit RoadHeadingAid(const RoadHeadingConfig& cfg) : cfg_(cfg) {}
  /// The road's heading, if the road and the car are straight here.
  AidDecision<1> propose(const MapEpoch& epoch, const NavFilter& filter);
  /// The filter's verdict on the last proposal. When the filter looks overconfident: its
  /// heading widened by the disagreement and the same road heading offered once more; else
  /// nothing.
  AidDecision<1> afterUpdate(const UpdateResult& r, const MapEpoch& epoch, const NavFilter& filter);
  void reset();
  /// The status record (aid_decision.hpp), kept by the engine as it applies the decisions.
  AidStatus& status() { return status_; }
  const AidStatus& status() const { return status_; }
  std::size_t widenings() const { return status_.widened_count; }
  const RoadHeadingConfig& config() const { return cfg_; }

 private:
  bool roadStraight(const maps::RoadNetwork& net, EdgeIndex e, double offset_m) const;
  RoadHeadingConfig cfg_;
  AidStatus status_;
  Proposal<1> pending_;  ///< the last proposal (offered again after a widening)
  /// The run of rejections, all on the same side; reset() assigns {}.
  struct RejectionRun {
    int in_row = 0;
    double sign = 0.0;
  } run_;
};

}  // namespace nav::fusion
