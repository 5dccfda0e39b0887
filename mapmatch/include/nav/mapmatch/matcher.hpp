#pragma once
/// @file matcher.hpp
/// Map matching: a hidden Markov model in the manner of Newson & Krumm (2009), decoded with
/// Viterbi. Emission: the cross-track distance (sigma from the fix's quality) and, when the car's
/// heading or course is known, its difference from the road's bearing in the direction of
/// travel. Transition: the difference between the route distance on the network and the
/// distance the car moved: its odometer when it has one, else the straight line between fixes.
/// The matcher sees the road network only through nav::maps::RoadNetwork.

#include <cstddef>
#include <limits>
#include <vector>

#include "nav/core/local_frame.hpp"
#include "nav/core/settings.hpp"
#include "nav/maps/road_network.hpp"

namespace nav::mapmatch {

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

/// One epoch to match, in the network's frame.
struct Observation {
  double time_s = kUnknown;
  EastNorth position;
  double sigma_m = 5.0;              ///< 1-sigma horizontal error of the fix
  bool gps = true;                   ///< a GPS fix: the car is under open sky, not in a tunnel
  double heading_rad = kUnknown;     ///< the car's heading or course, clockwise from north
  double heading_sd_rad = kUnknown;  ///< its sd (default from MatchConfig)
  double distance_since_prev_m = kUnknown;  ///< odometer distance since the previous epoch
  double turn_since_prev_rad = kUnknown;    ///< gyro heading change since the previous epoch
  double speed_mps = kUnknown;  ///< the receiver's speed over ground (a stop is one observation)
};

/// Where a fix's candidates are looked for (MatchConfig::candidates).
struct CandidateSearchConfig {
  double search_radius_m = 50.0;  ///< candidates within min(this, max(5 sigma, the minimum))
  double min_search_radius_m = 30.0;
  std::size_t max_candidates = 8;
  /// At a gap of more than a second between epochs, one more candidate per this many seconds
  /// (at most max_candidates more): sparse fixes leave the car on any of more roads (0: none).
  double extra_candidate_every_s = 10.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, search_radius_m);
    NAV_SETTING(v, min_search_radius_m);
    NAV_SETTING(v, max_candidates);
    NAV_SETTING(v, extra_candidate_every_s);
  }
};

/// How likely a fix is on a candidate road (MatchConfig::emission; hmm_model.hpp).
struct EmissionConfig {
  double heading_sd_deg = 35.0;  ///< default sd of an observed heading against the road
  /// Width of a lane, for the roads whose lanes the map knows (0: every road is its line).
  double lane_width_m = 3.5;
  /// Log-probability cost of a tunnel candidate for a GPS fix (receivers see no satellites in
  /// tunnels; a fix says the car is not in one).
  double tunnel_penalty = 6.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, heading_sd_deg);
    NAV_SETTING(v, lane_width_m);
    NAV_SETTING(v, tunnel_penalty);
  }
};

/// How likely the car drove from one candidate to the next (MatchConfig::transition), and how
/// far routes are searched.
struct TransitionConfig {
  double beta_m = 5.0;           ///< transition scale: exp(-|route - moved| / beta)
  double odometer_beta_m = 2.0;  ///< the same when the car's odometer gives the distance
  /// The scale grows with the time between the epochs beyond a second, by this much per
  /// second (the straight line, and to a lesser degree the odometer, tell less of the route
  /// the longer the gap)...
  double beta_per_s = 0.5;
  double odometer_beta_per_s = 0.0;
  /// A route longer than the plausible speed of its end roads' classes allows over the gap
  /// (maps::plausibleSpeedMps, plus this slack) costs its excess / beta on top: sparse fixes
  /// do not jump onto a distant fast road, or round a long detour, at a speed the car cannot
  /// have driven.
  double plausible_speed_slack_m = 50.0;
  double route_factor = 2.0;  ///< routes longer than factor * moved + slack are not searched
  double route_slack_m = 200.0;
  double max_speed_mps = 55.0;  ///< bounds routes across time gaps
  /// Work budget of linking two epochs: this many router edges settled (summed over every
  /// search from every candidate) per second between them, at least one second's worth
  /// (0: none). A GPS jump that would search the whole distance bound from every candidate
  /// ends as a break and a restart instead, so one epoch's cost stays flat; sparse fixes get
  /// room in proportion to their spacing (the work per second of drive stays the same).
  double max_settled_per_s = 4000.0;
  /// A fix this far (or 2 sigma) behind the last one is standstill jitter, not a loop round.
  double backtrack_tolerance_m = 10.0;
  /// Log-probability cost per metre of such a backward link: jitter of a metre or two is cheap,
  /// a steady backward drift (the other direction of a two-way road) is not.
  double backtrack_penalty_per_m = 0.5;
  /// The odometer moved less than this between two fixes: the car stood, and a fix behind the
  /// last one is jitter on every road, two-way ones included.
  double standing_odometer_m = 0.5;
  /// Log-probability cost of a U-turn at an intersection, tried only where nothing else links.
  double uturn_penalty = 10.0;
  /// Transition scale of the difference between the road's change of bearing and the gyro's
  /// change of heading: exp(-|difference| / scale).
  double turn_scale_deg = 15.0;
  /// Two epochs whose straight line needs a faster speed than this (beyond the fixes' errors)
  /// are no drive: the piece ends and the next starts on the road under the later fix
  /// (OSRM's speed threshold; 0: never).
  double max_jump_speed_mps = 100.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, beta_m);
    NAV_SETTING(v, odometer_beta_m);
    NAV_SETTING(v, beta_per_s);
    NAV_SETTING(v, odometer_beta_per_s);
    NAV_SETTING(v, plausible_speed_slack_m);
    NAV_SETTING(v, route_factor);
    NAV_SETTING(v, route_slack_m);
    NAV_SETTING(v, max_speed_mps);
    NAV_SETTING(v, max_settled_per_s);
    NAV_SETTING(v, backtrack_tolerance_m);
    NAV_SETTING(v, backtrack_penalty_per_m);
    NAV_SETTING(v, standing_odometer_m);
    NAV_SETTING(v, uturn_penalty);
    NAV_SETTING(v, turn_scale_deg);
    NAV_SETTING(v, max_jump_speed_mps);
  }
};

/// The off-road state: car parks, fuel stations, yards (MatchConfig::off_road).
struct OffRoadConfig {
  /// As likely as a road this many sigma from the fix, or min_distance_m if further (0: no
  /// off-road state)...
  double sigmas = 5.0;
  double min_distance_m = 20.0;
  /// ... and entered and left at this log-probability cost each (a brief excursion of the fixes
  /// stays on the road; a car that drives where no road is, at odds with the road's bearing,
  /// odometer and turns, leaves it).
  double switch_penalty = 20.0;
  /// Entered, kept and left only between epochs at most this far apart: across a longer gap a
  /// road route the fixes do not follow closely is a route, not a car park, and a stay off the
  /// road would skip the route's length.
  double max_gap_s = 10.0;
  /// Log-probability cost per second off the road (the time between two off-road epochs, half
  /// of it on the way off or back): a long stretch of the route cannot be skipped cheaply by
  /// leaving the road, and a car is seldom off it.
  double per_s = 1.0;
  /// A stay off the road of this many epochs breaks the route (a new piece after it); a
  /// shorter one is skipped like a fix far from every road.
  std::size_t break_min_epochs = 3;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, sigmas);
    NAV_SETTING(v, min_distance_m);
    NAV_SETTING(v, switch_penalty);
    NAV_SETTING(v, max_gap_s);
    NAV_SETTING(v, per_s);
    NAV_SETTING(v, break_min_epochs);
  }
};

/// Multipath spikes left unmatched by the offline matcher (MatchConfig::spikes).
struct SpikeConfig {
  /// A fix further than this many sigma (plus half their spacing) from the midpoint of its two
  /// neighbours is a spike...
  double sigmas = 4.0;
  /// ... judged only where both neighbours are at most this many seconds away (sparse fixes
  /// on a bending road are not spikes).
  double max_gap_s = 10.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, sigmas);
    NAV_SETTING(v, max_gap_s);
  }
};

/// When an online match is ambiguous (MatchConfig::ambiguity): its filtered posterior below
/// `below_confidence`, or a runner-up with more than `second_ratio` of it.
struct AmbiguityConfig {
  double below_confidence = 0.7;
  double second_ratio = 0.5;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, below_confidence);
    NAV_SETTING(v, second_ratio);
  }
};

/// A car that stands makes one error, not one per fix: the fixes of a stop are weighted as one
/// observation (MatchConfig::stop).
struct StopConfig {
  bool merge = true;
  double max_speed_mps = 0.5;  ///< a fix with a receiver speed below this is standing
  /// Without a speed: fixes that stay within this many of their sigma (and at least
  /// min_radius_m) of the stop's first fix, at least min_fixes of them, are a stop.
  double radius_sigmas = 1.0;
  double min_radius_m = 3.0;
  std::size_t min_fixes = 3;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, merge);
    NAV_SETTING(v, max_speed_mps);
    NAV_SETTING(v, radius_sigmas);
    NAV_SETTING(v, min_radius_m);
    NAV_SETTING(v, min_fixes);
  }
};

/// The map matcher's settings, grouped as Valhalla's meili groups them.
struct MatchConfig {
  CandidateSearchConfig candidates;
  EmissionConfig emission;
  TransitionConfig transition;
  OffRoadConfig off_road;
  SpikeConfig spikes;
  AmbiguityConfig ambiguity;
  StopConfig stop;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, candidates);
    NAV_SETTING(v, emission);
    NAV_SETTING(v, transition);
    NAV_SETTING(v, off_road);
    NAV_SETTING(v, spikes);
    NAV_SETTING(v, ambiguity);
    NAV_SETTING(v, stop);
  }
};

/// The match of one epoch.
struct MatchedEpoch {
  bool matched = false;  ///< on a road (false off the road and far from every road)
  bool offroad = false;  ///< in the off-road state (a car park beside the road, say)
  EdgeIndex edge;
  double offset_m = 0.0;
  EastNorth snapped;
  double distance_m = 0.0;  ///< from the fix to the snapped point
  double bearing_rad = 0.0;
  double confidence = 0.0;  ///< filtered posterior of the chosen candidate
  std::size_t candidates = 0;
  int piece = -1;  ///< index of the continuous piece it belongs to
};

/// A continuous stretch of matched route.
struct RoutePiece {
  std::vector<EdgeIndex> edges;  ///< in driving order
  double start_offset_m = 0.0;   ///< on edges.front()
  double end_offset_m = 0.0;     ///< on edges.back()
};

struct MatchResult {
  std::vector<MatchedEpoch> epochs;
  std::vector<RoutePiece> pieces;
  std::size_t unmatched = 0;    ///< epochs far from every road (off the road, or left out)
  std::size_t offroad = 0;      ///< epochs in the off-road state (those far from every road too)
  std::size_t spikes = 0;       ///< multipath spikes left out (counted in unmatched too)
  std::size_t breaks = 0;       ///< places where no route joined two epochs
  std::size_t backtracks = 0;   ///< epochs linked backwards (standstill jitter)
  std::size_t uturns = 0;       ///< epochs linked only by a U-turn at an intersection
  std::size_t over_budget = 0;  ///< links cut short by MatchConfig::transition.max_settled_per_s
  /// The most epochs whose candidates were held at once: the decoder's window (its decisions
  /// are final, and their candidates freed, once every surviving path shares an epoch).
  std::size_t window_peak_epochs = 0;
};

/// How a course is derived from the fixes themselves when the trace gives none.
struct CourseFromFixes {
  double max_gap_s = 5.0;           ///< neighbours further apart in time are not used
  double min_displacement_m = 8.0;  ///< below this the direction is noise
  double sd_deg = 30.0;
};

/// Fills heading_rad of observations that have none with the direction from the previous to
/// the next fix (central difference), where they are close in time and far enough apart.
void deriveCourses(std::vector<Observation>& obs, const CourseFromFixes& cfg);

/// Matches a whole trace (offline: every epoch's decision uses the whole trace).
MatchResult matchTrace(const maps::RoadNetwork& net, const std::vector<Observation>& obs,
                       const MatchConfig& cfg = {});

}  // namespace nav::mapmatch
