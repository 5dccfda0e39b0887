#pragma once
/// @file map_aid.hpp
/// The road map's side of the engine: the engine's position is matched to the road online
/// (nav::mapmatch::OnlineMatcher, fed with the car's own odometer distance and gyro turn) once
/// an epoch, and a confident, unambiguous match makes an epoch context (map_epoch.hpp) from
/// which the feedback aids propose measurements: the road's heading on straights and on bends,
/// the position across the road, and along it at junction turns. Only confident matches feed
/// back, so a wrong match cannot lock the car in; GPS, when it returns, corrects it.
/// No allocation per step once the matcher's buffers have grown.

#include <array>
#include <cstddef>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/across_road_aid.hpp"
#include "nav/fusion/curve_heading_aid.hpp"
#include "nav/fusion/junction_turn_aid.hpp"
#include "nav/fusion/map_epoch.hpp"
#include "nav/fusion/nav_filter.hpp"
#include "nav/fusion/road_heading_aid.hpp"
#include "nav/mapmatch/online_matcher.hpp"

namespace nav::fusion {

struct MapAidConfig {
  double epoch_interval_s = 1.0;  ///< one matcher epoch per this much time
  /// The route output's fixed-lag decision trails this many epochs: long enough for roads
  /// that part at a shallow angle (a motorway and its exit ramp) to separate.
  std::size_t lag_epochs = 10;
  double min_confidence = 0.9;         ///< posterior needed to feed back
  double min_speed_mps = 2.0;          ///< no feedback when crawling (the bearing means little)
  double min_match_sigma_m = 3.0;      ///< the matcher's position sigma: the filter's sd, at least
  double heading_match_sd_deg = 20.0;  ///< added to the heading sd in the matcher's emission
  double gps_quiet_s = 2.0;            ///< position feedback only after this long without GPS
  double compass_recent_s = 30.0;      ///< a compass fused this recently vouches for the heading
  /// The car drove straight: its gyro turn over the last kStraightEpochs epochs below this.
  double car_straight_max_turn_deg = 3.0;
  RoadHeadingConfig road_heading;
  CurveHeadingConfig curve_heading;
  AcrossRoadConfig across_road;
  JunctionTurnConfig junction_turn;
  mapmatch::MatchConfig match;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, epoch_interval_s);
    NAV_SETTING(v, lag_epochs);
    NAV_SETTING(v, min_confidence);
    NAV_SETTING(v, min_speed_mps);
    NAV_SETTING(v, min_match_sigma_m);
    NAV_SETTING(v, heading_match_sd_deg);
    NAV_SETTING(v, gps_quiet_s);
    NAV_SETTING(v, compass_recent_s);
    NAV_SETTING(v, car_straight_max_turn_deg);
    NAV_SETTING(v, road_heading);
    NAV_SETTING(v, curve_heading);
    NAV_SETTING(v, across_road);
    NAV_SETTING(v, junction_turn);
    NAV_SETTING(v, match);
  }
};

struct MapAidCounters {
  std::size_t epochs = 0;
  std::size_t matched = 0;
  std::size_t confident = 0;  ///< epochs whose match allowed feedback
};

class MapAid {
 public:
  MapAid(const maps::RoadNetwork& net, const MapAidConfig& cfg);

  /// The car's motion over one gyro step: distance driven, heading change, heading (rad) and
  /// position after it.
  void addMotion(double distance_m, double turn_rad, double heading_rad, const EastNorth& p);
  /// A GPS fix came (the car is under open sky then).
  void noteGps(double time_s);
  /// The map moved the position by `delta` (east, north metres).
  void noteCorrection(const Eigen::Vector2d& delta) { junction_.noteCorrection(delta); }
  /// Runs a matcher epoch when one is due. Returns the epoch's context when its match is
  /// confident enough to feed back.
  std::optional<MapEpoch> step(double time_s, double speed_mps, bool reverse,
                               const NavFilter& filter, std::optional<double> compass_fused_s,
                               bool compass_calibrated);
  /// Starts matching afresh (the clock jumped: the history no longer joins the present).
  void resetClock();

  RoadHeadingAid& roadHeading() { return road_heading_; }
  CurveHeadingAid& curveHeading() { return curve_heading_; }
  AcrossRoadAid& acrossRoad() { return across_road_; }
  JunctionTurnAid& junctionTurn() { return junction_; }
  const RoadHeadingAid& roadHeading() const { return road_heading_; }
  const CurveHeadingAid& curveHeading() const { return curve_heading_; }
  const AcrossRoadAid& acrossRoad() const { return across_road_; }
  const JunctionTurnAid& junctionTurn() const { return junction_; }

  const mapmatch::OnlineMatch& lastMatch() const { return last_; }
  /// The fixed-lag (smoothed) decision of the matcher, a few epochs back: for route output.
  const mapmatch::OnlineMatch& lastLagged() const { return matcher_.lagged(); }
  const MapAidCounters& counters() const { return counters_; }
  const maps::RoadNetwork& network() const { return net_; }
  const MapAidConfig& config() const { return cfg_; }

 private:
  static constexpr std::size_t kStraightEpochs = 3;
  /// The epoch's motion, kept across resets only as a whole.
  struct Motion {
    double distance_since_m = 0.0;
    double turn_since_rad = 0.0;
    std::optional<double> last_gps_s;
    bool gps_since = false;
    bool first = true;
    std::optional<double> next_epoch_s;
    std::array<double, kStraightEpochs> recent_turn_rad{};  ///< gyro turn of the last epochs
    std::size_t turn_slot = 0;
    double epoch_turn_rad = 0.0;
    bool epoch_turn_known = false;
    double epoch_distance_m = 0.0;
    EdgeHistory history;
  };
  mapmatch::Observation observe(double time_s, bool reverse, const NavFilter& filter);
  bool carStraight() const;

  const maps::RoadNetwork& net_;
  MapAidConfig cfg_;
  mapmatch::OnlineMatcher matcher_;
  mapmatch::OnlineMatch last_;
  MapAidCounters counters_;
  Motion motion_;
  RoadHeadingAid road_heading_;
  CurveHeadingAid curve_heading_;
  AcrossRoadAid across_road_;
  JunctionTurnAid junction_;
};

}  // namespace nav::fusion
