#pragma once
/// @file map_aid.hpp
/// What the road map gives back to the filters: the engine's position is matched to the road
/// online (nav::mapmatch::OnlineMatcher, fed with the car's own odometer distance and gyro turn),
/// and confident matches feed back as
/// - a heading measurement: the road's bearing in the direction of travel, where the road has
///   been straight over the recent distance (it also keeps the gyro bias and the compass
///   calibrated on long straights);
/// - a position measurement across the road (the car is on it), while GPS is quiet;
/// - a position measurement along the road at turns: where the gyro says the car turned is
///   the junction node the match turned at (TurnDetector), while GPS is quiet.
/// Only unambiguous, confident matches feed back, so a wrong match cannot lock the car in; GPS,
/// when it returns, corrects it. No allocation per step once the matcher's buffers have grown.

#include <array>
#include <cstddef>
#include <limits>
#include <optional>

#include "nav/fusion/heading_filter.hpp"
#include "nav/fusion/position_filter.hpp"
#include "nav/fusion/turn_detector.hpp"
#include "nav/mapmatch/online_matcher.hpp"

namespace nav::fusion {

struct MapAidConfig {
  double epoch_interval_s = 1.0;  ///< one matcher epoch per this much time
  double min_confidence = 0.9;    ///< posterior needed to feed back
  bool heading_feedback = true;
  bool position_feedback = true;
  double straight_window_m = 20.0;  ///< the road must be straight this far back and ahead
  double straight_max_turn_deg = 3.0;
  /// The car must have driven straight too (its own gyro turn over the last kTurnEpochs
  /// epochs below straight_max_turn_deg): after a hairpin it aligns with the road only slowly.
  bool require_car_straight = true;
  double road_heading_sd_deg = 1.5;  ///< map accuracy of a straight road's bearing
  double road_lateral_sd_m = 6.0;    ///< lane and map error across the road
  /// Where the car drives on a two-way road: this far right of the centreline (negative:
  /// left-hand traffic). One-way roads: on the centreline.
  double lane_offset_m = 1.75;
  double gps_quiet_s = 2.0;     ///< position feedback only after this long without GPS
  bool across_feedback = true;  ///< position across the matched road
  /// Across-road feedback only where the road's bearing is within this of the car's heading
  /// (or 3 heading sd): a road at odds with a confident heading is a suspect match.
  double across_max_heading_gap_deg = 15.0;
  bool turn_feedback = true;         ///< along-road position at junctions the car turned at
  double turn_point_sd_m = 4.0;      ///< where in a junction the car's turn is half done
  double turn_match_max_deg = 30.0;  ///< gyro turn against the road's turn at the node
  TurnDetectorConfig turns;
  double min_speed_mps = 2.0;          ///< no feedback when crawling (the bearing means little)
  double heading_match_sd_deg = 20.0;  ///< added to the heading sd in the matcher's emission
  /// After this many road headings in a row rejected on the same side, the heading filter is
  /// taken to be overconfident (an unmodelled gyro scale error over many turns, say): its
  /// heading is widened by the disagreement and the road heading fused (no lock-in). Not
  /// while the compass is calibrated and fusing or GPS fixes come: then the road is the suspect.
  int heading_reset_after = 3;
  double compass_recent_s = 30.0;  ///< a compass fused this recently vouches for the heading
  double heading_reset_max_deg = 60.0;
  /// On bends: the road's bearing where the car's gyro turned as the road bends over the last
  /// epoch, with the bend's curvature times the along-road sd added to road_heading_sd_deg.
  bool curve_heading_feedback = true;
  double curve_min_distance_m = 5.0;
  double curve_follow_max_deg = 3.0;  ///< gyro turn against the road's bend over the epoch
  double curve_max_sd_deg = 6.0;      ///< a bigger disagreement is a wrong match, not a drift
  mapmatch::MatchConfig match;
};

struct MapAidCounters {
  std::size_t epochs = 0;
  std::size_t matched = 0;
  std::size_t heading_fused = 0;
  std::size_t heading_rejected = 0;
  std::size_t heading_resets = 0;
  std::size_t curve_heading_fused = 0;  ///< road heading on bends the car followed  ///<
                                        ///< overconfident heading widened to accept the road
  std::size_t position_fused = 0;
  std::size_t position_rejected = 0;
  std::size_t position_held_heading_gap = 0;  ///< road at odds with the heading: not fed
  std::size_t turns_detected = 0;             ///< turns the gyro saw
  std::size_t turn_fused = 0;                 ///< matched to a junction and fused along the road
  std::size_t turn_rejected = 0;              ///< matched, but the correction failed the gate
};

class MapAid {
 public:
  MapAid(const maps::RoadNetwork& net, const MapAidConfig& cfg);

  /// Adds the car's motion over one gyro step: distance driven, heading change, and the
  /// heading (rad) and estimated position after it.
  void addMotion(double distance_m, double turn_rad, double heading_rad,
                 const EastNorth& position) {
    distance_since_m_ += distance_m;
    turn_since_rad_ += turn_rad;
    if (auto ev = turns_.add(distance_m, heading_rad, {position.east_m, position.north_m},
                             corrections_)) {
      pending_turn_ = ev;
      pending_turn_epochs_ = 0;
      ++counters_.turns_detected;
    }
  }
  /// Notes a GPS fix (the car is under open sky then).
  void noteGps(double time_s) {
    last_gps_s_ = time_s;
    gps_since_ = true;
  }
  /// Runs a matcher epoch when one is due and feeds back. Returns true if the position was
  /// corrected by the map.
  bool step(double time_s, double speed_mps, bool reverse, HeadingFilter& heading,
            PositionFilter& position);

  /// Starts matching afresh (the clock jumped: the history no longer joins the present).
  void resetClock();

  const mapmatch::OnlineMatch& lastMatch() const { return last_; }
  /// The fixed-lag (smoothed) decision of the matcher, a few epochs back: for route output.
  const mapmatch::OnlineMatch& lastLagged() const { return matcher_.lagged(); }
  const MapAidCounters& counters() const { return counters_; }
  const maps::RoadNetwork& network() const { return net_; }

 private:
  /// The matcher's observation of this epoch; restarts the motion accumulators.
  mapmatch::Observation observe(double time_s, bool reverse, const HeadingFilter& heading,
                                const PositionFilter& position);
  /// The car's own gyro turned less than straight_max_turn_deg over the last epochs.
  bool carStraight() const;
  bool roadStraight(EdgeIndex e, double offset_m) const;
  void noteMatchedEdge(EdgeIndex e);
  /// Across-road and junction-turn feedback; true if the position moved.
  bool feedPosition(bool reverse, const HeadingFilter& heading, PositionFilter& position);
  /// `vouched`: another reference (compass, GPS) stands for the heading: no overconfidence
  /// widening then, the road is the suspect.
  void feedRoadHeading(double road_deg, bool vouched, HeadingFilter& heading);
  void feedCurveHeading(HeadingFilter& heading, const PositionFilter& position);
  /// Fuses the pending turn if the match turned at a junction by as much. True if fused.
  bool feedTurn(PositionFilter& position);
  /// Applies `correct` to `position`, adding what it moved to corrections_.
  template <typename F>
  MeasurementStatus corrected(PositionFilter& position, F&& correct);
  /// Where on `e`'s lane (not its centreline) the car drives at `offset_m`.
  Eigen::Vector2d lanePoint(EdgeIndex e, double offset_m) const;
  const maps::RoadNetwork& net_;
  MapAidConfig cfg_;
  mapmatch::OnlineMatcher matcher_;
  mapmatch::OnlineMatch last_;
  MapAidCounters counters_;
  double next_epoch_s_ = -1e300;
  double distance_since_m_ = 0.0;
  double turn_since_rad_ = 0.0;
  double last_gps_s_ = -1e300;
  bool gps_since_ = false;
  bool first_ = true;
  std::size_t compass_fused_seen_ = 0;  ///< the heading filter's count at the last epoch
  double compass_fused_at_s_ = -1e300;  ///< when that count last grew
  static constexpr std::size_t kTurnEpochs = 3;
  std::array<double, kTurnEpochs> recent_turn_rad_{};  ///< the gyro's turn in the last epochs
  std::size_t turn_slot_ = 0;
  static constexpr double kUnknownTurn = std::numeric_limits<double>::quiet_NaN();
  double epoch_turn_rad_ = kUnknownTurn;  ///< the gyro's turn over the last epoch
  double epoch_distance_m_ = 0.0;         ///< the distance driven over it
  int rejections_in_row_ = 0;             ///< road headings rejected in a row, all on the same side
  double last_rejection_sign_ = 0.0;
  TurnDetector turns_;
  std::optional<TurnEvent> pending_turn_;
  static constexpr int kTurnWaitEpochs = 3;
  int pending_turn_epochs_ = 0;
  Eigen::Vector2d corrections_ = Eigen::Vector2d::Zero();  ///< sum of map corrections
  /// The last distinct edges of confident matches, newest first (the turn's way in is among
  /// them: the match may briefly run on past a junction before the car turns).
  static constexpr std::size_t kEdgeHistory = 4;
  std::array<EdgeIndex, kEdgeHistory> recent_edges_{};
  std::size_t recent_edge_count_ = 0;
};

}  // namespace nav::fusion
