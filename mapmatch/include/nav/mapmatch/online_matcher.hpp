#pragma once
/// @file online_matcher.hpp
/// Online map matching: the matcher's HMM stepped one epoch at a time, with bounded memory (a
/// ring of lag + 2 epochs) and bounded work per step (one bounded search per candidate). For the
/// position engine and live use. No allocation per step once its buffers have grown to the
/// largest candidate set; not thread-safe: one matcher per thread.

#include <cstddef>
#include <memory>
#include <vector>

#include "nav/mapmatch/matcher.hpp"

namespace nav::mapmatch {

struct OnlineMatch {
  bool matched = false;  ///< on a road
  bool offroad = false;  ///< in the off-road state (matched is false then)
  double time_s = kUnknown;
  EdgeIndex edge;
  OsmWayId way_id;
  double offset_m = 0.0;
  EastNorth snapped;
  double bearing_rad = 0.0;  ///< road bearing in the direction of travel
  double confidence = 0.0;   ///< posterior of the chosen candidate
  bool ambiguous = true;     ///< another candidate is nearly as likely
  std::size_t candidates = 0;
  /// The odometer distance driven from the first epoch to this one (kUnknown without one).
  double travelled_m = kUnknown;
};

namespace detail {
class OnlineState;
}

class OnlineMatcher {
 public:
  /// `lag`: how many epochs the smoothed decision (lagged()) trails the newest one.
  OnlineMatcher(const maps::RoadNetwork& net, const MatchConfig& cfg = {}, std::size_t lag = 5);
  ~OnlineMatcher();
  OnlineMatcher(const OnlineMatcher&) = delete;
  OnlineMatcher& operator=(const OnlineMatcher&) = delete;

  /// Adds an epoch and returns its filtered match (the end of the most likely path now).
  const OnlineMatch& push(const Observation& o);
  /// The decision for the epoch `lag` matched epochs back, on the most likely path through the
  /// epochs since (fixed-lag smoothing); matched = false until there is one.
  const OnlineMatch& lagged() const;
  /// Forgets the history (a new drive, a long outage).
  void reset();
  std::size_t breaks() const;
  /// Links cut short by the work budget (MatchConfig::transition.max_settled_per_s).
  std::size_t overBudget() const;

 private:
  std::unique_ptr<detail::OnlineState> s_;
};

}  // namespace nav::mapmatch
