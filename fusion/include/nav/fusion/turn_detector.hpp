#pragma once
/// @file turn_detector.hpp
/// Finds the turns the car makes from its own gyro and odometer: a stretch of straight road, a
/// turn of at least `min_turn_deg` within `max_turn_length_m`, straight again. Reports where
/// the car was (its estimated position, and the map corrections applied since) when it had
/// done half the turn, i.e. where it passed the junction. The map aid matches that instant to
/// the junction node and corrects the position along the road: the distinctive point that
/// bounds along-track error, which no across-road correction can.
///
/// Real-time rules: a fixed ring of samples, one per metre driven; no allocation; O(ring) per
/// sample only when a turn may have ended.

#include <array>
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "nav/core/fixed_ring.hpp"
#include "nav/core/settings.hpp"

namespace nav::fusion {

struct TurnDetectorConfig {
  double min_turn_deg = 60.0;          ///< smaller heading changes are bends, not turns
  double max_turn_length_m = 40.0;     ///< the turn happens within this distance
  double straight_length_m = 8.0;      ///< straight before and after
  double straight_max_turn_deg = 6.0;  ///< straight before: less than this over straight_length_m
  double straight_after_max_turn_deg = 2.0;  ///< and after (the turn must be over)
  double arc_min_turn_deg_per_m = 0.3;       ///< the arc ends where the heading changes less
  double sample_spacing_m = 1.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, min_turn_deg);
    NAV_SETTING(v, max_turn_length_m);
    NAV_SETTING(v, straight_length_m);
    NAV_SETTING(v, straight_max_turn_deg);
    NAV_SETTING(v, straight_after_max_turn_deg);
    NAV_SETTING(v, arc_min_turn_deg_per_m);
    NAV_SETTING(v, sample_spacing_m);
  }
};

/// A completed turn.
struct TurnEvent {
  double turn_rad = 0.0;             ///< signed heading change, clockwise positive
  double heading_before_rad = 0.0;   ///< the car's heading on the approach
  Eigen::Vector2d position_at_half;  ///< estimated position when half the turn was done
  Eigen::Vector2d correction_since;  ///< map corrections applied since that instant
  double distance_since_half_m = 0.0;
  double end_distance_m = 0.0;  ///< odometer total where the turn ended (inside)
};

class TurnDetector {
 public:
  explicit TurnDetector(const TurnDetectorConfig& cfg = {}) : cfg_(cfg) {}

  /// One gyro step: distance driven (>= 0), the heading now (rad, unwrapped sums are kept
  /// inside), the estimated position now and the total of map corrections so far.
  /// Returns a turn when one has just been completed.
  std::optional<TurnEvent> add(double distance_m, double heading_rad,
                               const Eigen::Vector2d& position,
                               const Eigen::Vector2d& corrections_total);
  /// Forgets the history (a time jump, a new drive).
  void reset();

 private:
  struct Sample {
    double distance_m;
    double turn_rad;  ///< unwrapped heading change since the first sample
    double heading_rad;
    Eigen::Vector2d position;
    Eigen::Vector2d corrections;
  };
  const Sample& back(std::size_t k) const { return ring_.back(k); }
  std::optional<TurnEvent> check() const;

  TurnDetectorConfig cfg_;
  FixedRing<Sample, 64> ring_;  ///< one sample per sample_spacing_m driven, newest first
  double distance_m_ = 0.0;
  double turn_rad_ = 0.0;
  double last_heading_rad_ = 0.0;
  bool have_heading_ = false;
  std::optional<double> last_event_end_m_;  ///< where the last reported turn ended
};

}  // namespace nav::fusion
