#pragma once
/// @file motion_history.hpp
/// The engine's recent positions and headings, for measurements that arrive late: a GPS fix
/// stamped 0.5 s ago is compared with where the car was 0.5 s ago, not where it is now (at
/// 30 m/s the difference is 15 m). A fixed ring, one entry per 10 ms at most: no allocation.

#include <array>
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "nav/core/fixed_ring.hpp"

namespace nav::fusion {

class MotionHistory {
 public:
  struct Entry {
    double time_s = 0.0;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< east, north, metres
    double heading_rad = 0.0;
  };

  /// Records the state at `time_s` (ignored if within 10 ms of the last entry or older).
  void push(double time_s, const Eigen::Vector2d& position, double heading_rad);
  /// The state at `time_s`, interpolated; nullopt if it is older than the ring reaches or
  /// newer than its last entry.
  std::optional<Entry> at(double time_s) const;
  void clear() { ring_.clear(); }
  /// Moves every kept position by (de, dn) metres (the frame was re-centred).
  void shift(double de_m, double dn_m);

 private:
  static constexpr double kMinSpacingS = 0.01;
  FixedRing<Entry, 512> ring_;  ///< newest first
};

}  // namespace nav::fusion
