#pragma once
/// @file curve_heading_aid.hpp
/// Map feedback on bends: when the car's gyro turned over the last epoch as the matched road
/// bends over the distance driven, the car follows the bend, and the road's tangent at the car
/// is a measurement of its course and its along-road position together
/// (models/road_tangent_model.hpp: a car placed too far along reads the bearing of a later
/// piece). On a ring road the two trade exactly (the car's pose turned about the centre fits as
/// well), so a bend alone pins neither.

#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/map_epoch.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

struct CurveHeadingConfig {
  bool enabled = true;
  double min_distance_m = 5.0;  ///< driven over the epoch
  double follow_max_deg = 3.0;  ///< gyro turn against the road's bend over the epoch
  /// The road's tangent is the chord over this far (or half the epoch's distance) each side.
  double tangent_half_window_m = 5.0;
  /// The curvature is the change between the chords over this far before and after the car.
  double curvature_window_m = 30.0;
  /// How far along a bend the car's path and the drawn road may part (1 sigma).
  double path_along_sd_m = 8.0;
  /// Whether a bend may move the position (and the odometer scale) along the road, or only the
  /// heading and the calibrations, the position being a consider state of the update.
  bool moves_position = false;
  double gate_chi2 = 10.8;  ///< 1 dof, 99.9 %

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, enabled);
    NAV_SETTING(v, min_distance_m);
    NAV_SETTING(v, follow_max_deg);
    NAV_SETTING(v, tangent_half_window_m);
    NAV_SETTING(v, curvature_window_m);
    NAV_SETTING(v, path_along_sd_m);
    NAV_SETTING(v, moves_position);
    NAV_SETTING(v, gate_chi2);
  }
};

class CurveHeadingAid {
 public:
  /// `road_sd_deg`: the map's bearing accuracy on a straight (RoadHeadingConfig::sd_deg).
  CurveHeadingAid(const CurveHeadingConfig& cfg, double road_sd_deg)
      : cfg_(cfg), road_sd_deg_(road_sd_deg) {}
  AidDecision<1> propose(const MapEpoch& epoch, const NavFilter& filter) const;
  /// The status record (aid_decision.hpp), kept by the engine as it applies the decisions.
  AidStatus& status() { return status_; }
  const AidStatus& status() const { return status_; }
  const CurveHeadingConfig& config() const { return cfg_; }

 private:
  CurveHeadingConfig cfg_;
  double road_sd_deg_;
  AidStatus status_;
};

}  // namespace nav::fusion
