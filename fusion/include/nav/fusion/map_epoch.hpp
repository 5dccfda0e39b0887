#pragma once
/// @file map_epoch.hpp
/// What one matcher epoch tells the map feedbacks: the match, the car's own motion over the
/// epoch, and whether feedback is allowed at all. Each feedback aid proposes a measurement
/// from it (road_heading_aid.hpp, curve_heading_aid.hpp, across_road_aid.hpp,
/// junction_turn_aid.hpp).

#include <array>
#include <cstddef>

#include "nav/core/ids.hpp"
#include "nav/mapmatch/online_matcher.hpp"
#include "nav/maps/road_network.hpp"

namespace nav::fusion {

/// The last distinct edges of confident matches, newest first.
struct EdgeHistory {
  static constexpr std::size_t kSize = 4;
  std::array<EdgeIndex, kSize> edges{};
  std::size_t count = 0;
  /// Adds `e` unless it is the newest already.
  void note(EdgeIndex e);
  void clear() { count = 0; }
};

struct MapEpoch {
  const maps::RoadNetwork* net = nullptr;
  double time_s = 0.0;
  mapmatch::OnlineMatch match;  ///< the newest (filtered) match, confident and unambiguous
  bool reverse = false;
  /// The car's own gyro turned less than the straight limit over the last epochs.
  bool car_straight = false;
  double epoch_turn_rad = 0.0;  ///< the gyro's turn over the last epoch
  bool epoch_turn_known = false;
  double epoch_distance_m = 0.0;  ///< the distance driven over it
  bool gps_quiet = false;         ///< no GPS fix for MapAidConfig::gps_quiet_s
  /// Another reference vouches for the heading (a calibrated compass fused lately, or GPS):
  /// the road, not the heading, is the suspect when they disagree.
  bool heading_vouched = false;
  EdgeHistory history;  ///< confident matches' edges, the newest being match.edge
};

}  // namespace nav::fusion
