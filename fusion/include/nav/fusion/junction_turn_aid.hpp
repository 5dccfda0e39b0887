#pragma once
/// @file junction_turn_aid.hpp
/// Map feedback at junction turns while GPS is quiet: where the gyro says the car turned
/// (TurnDetector: the instant half the turn was done) is the corner of the two lanes at the
/// junction node the match turned at, when the match turned there by as much. The difference,
/// less the map corrections applied since, is a position measurement
/// (models/position_offset_model.hpp). It bounds the along-track error and calibrates the
/// odometer scale through the position-scale correlation.
///
/// In the coupled filter the across-road aid on the road after a turn observes the same
/// along-track error (the old road's along is the new road's across), so by default the turn
/// is fused only when the across-road aid is off: fused both, the junction point's own error
/// (where in the corner a car's turn is half done: +-3 m) only adds noise (measured:
/// docs/ENGINE.md, tests/fusion/engine_map_test.cpp).

#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/map_epoch.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_filter.hpp"
#include "nav/fusion/turn_detector.hpp"

namespace nav::fusion {

struct JunctionTurnConfig {
  bool enabled = true;
  bool with_across_road = false;  ///< fuse turns also while the across-road aid is on
  double point_sd_m = 4.0;        ///< where in a junction the car's turn is half done
  double match_max_deg = 30.0;    ///< gyro turn against the road's turn at the node
  int wait_epochs = 3;            ///< a turn waits this many epochs for a confident match
  double gate_chi2 = 13.8;        ///< 2 dof, 99.9 %
  TurnDetectorConfig detector;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, enabled);
    NAV_SETTING(v, with_across_road);
    NAV_SETTING(v, point_sd_m);
    NAV_SETTING(v, match_max_deg);
    NAV_SETTING(v, wait_epochs);
    NAV_SETTING(v, gate_chi2);
    NAV_SETTING(v, detector);
  }
};

class JunctionTurnAid {
 public:
  /// `lane_offset_m`: AcrossRoadConfig::lane_offset_m; `across_road_on`: its `enabled`.
  JunctionTurnAid(const JunctionTurnConfig& cfg, double lane_offset_m, bool across_road_on)
      : cfg_(cfg),
        lane_offset_m_(lane_offset_m),
        active_(cfg.enabled && (cfg.with_across_road || !across_road_on)),
        detector_(cfg.detector) {}
  /// One gyro step: distance driven, heading (rad) and estimated position after it.
  void addMotion(double distance_m, double heading_rad, const EastNorth& position);
  /// The map moved the position by `delta`.
  void noteCorrection(const Eigen::Vector2d& delta) { corrections_ += delta; }
  /// Every matcher epoch, confident or not: a pending turn waits only so long.
  void onEpoch();
  AidDecision<2> propose(const MapEpoch& epoch, const NavFilter& filter) const;
  /// The filter's verdict on the last proposal: a fused turn is done with.
  void afterUpdate(const UpdateResult& r);
  void reset();
  /// The status record (aid_decision.hpp), kept by the engine as it applies the decisions.
  AidStatus& status() { return status_; }
  const AidStatus& status() const { return status_; }
  std::size_t turnsDetected() const { return turns_detected_; }
  const JunctionTurnConfig& config() const { return cfg_; }

 private:
  /// The edge the car came in on: one of the history's, ending where the way out starts.
  std::optional<EdgeIndex> wayIn(const MapEpoch& epoch) const;

  JunctionTurnConfig cfg_;
  double lane_offset_m_;
  bool active_;  ///< enabled, and not redundant with the across-road aid
  TurnDetector detector_;
  /// A detected turn waiting for a confident match; reset() assigns {}.
  struct Pending {
    std::optional<TurnEvent> turn;
    Eigen::Vector2d corrections_at_event = Eigen::Vector2d::Zero();
    int epochs = 0;
  } pending_;
  Eigen::Vector2d corrections_ = Eigen::Vector2d::Zero();  ///< sum of map corrections
  AidStatus status_;
  std::size_t turns_detected_ = 0;
};

}  // namespace nav::fusion
