#pragma once
/// @file hmm_model.hpp
/// The hidden Markov model of the matcher (Newson & Krumm 2009, extended with the car's own
/// sensors): the emission of an observation from a road candidate and the transition between
/// two candidates, as log-likelihoods. The decoders (matchTrace, OnlineMatcher) only add them.

#include "nav/mapmatch/matcher.hpp"
#include "nav/maps/road_network.hpp"

namespace nav::mapmatch {

/// log p(observation | car on candidate `p`): Gaussian in the distance to the road in units of
/// the fix's sigma, and in the observed heading against the road's bearing (sd: the
/// observation's, else MatchConfig::emission.heading_sd_deg); a GPS fix on a tunnel edge costs
/// MatchConfig::emission.tunnel_penalty (no satellites in a tunnel). A road of `lanes` lanes (the
/// map's `lanes`, 0 or 1: one) is a mixture over them: the car is in any of its lanes, equally
/// likely, MatchConfig::emission.lane_width_m apart and centred on the road's line: a fix in the
/// outer lane of a wide road is not taken for one far off its line.
double emissionLogLikelihood(const Observation& o, const maps::EdgeProjection& p, bool tunnel,
                             const MatchConfig& cfg, int lanes = 1);

/// The highest speed a car plausibly keeps on a road of class `c`, m/s (a legal limit with a
/// margin; the edges do not carry the map's `maxspeed` yet).
double plausibleSpeedMps(maps::RoadClass c);

/// log-likelihood cost of a route of `route_m` between roads of classes `a` and `b` over
/// `gap_s` seconds: -(its excess over the plausible speed's distance + `slack_m`) / `beta_m`,
/// 0 when within it or without a time.
double implausibleSpeedLogLikelihood(double route_m, maps::RoadClass a, maps::RoadClass b,
                                     double gap_s, double slack_m, double beta_m);

/// log p(observation | car off the road): a constant, that of a fix max(offroad_sigmas sigma,
/// offroad_min_distance_m) from a road whose bearing it matches (MatchConfig).
double offroadEmissionLogLikelihood(const Observation& o, const MatchConfig& cfg);

/// What the car did between two epochs, for the transition.
struct Motion {
  double moved_m = 0.0;        ///< distance driven (odometer) or the straight line
  double beta_m = 5.0;         ///< the scale of |route - moved| (MatchConfig::transition.beta_m...)
  double turn_rad = kUnknown;  ///< the gyro's heading change, NaN without a gyro
  double turn_scale_rad = 0.26;  ///< the scale of the turn mismatch
  double gap_s = kUnknown;       ///< seconds between the epochs (NaN: untimed)
};

/// log p(candidate b | candidate a): Laplace in the route length against the distance moved,
/// exp(-|route - moved| / beta), and, with a gyro, in the road's change of bearing from `a` to
/// `b` against the car's turn, exp(-|road turn - turn| / turn scale).
double transitionLogLikelihood(double route_m, const maps::EdgeProjection& a,
                               const maps::EdgeProjection& b, const Motion& motion);

}  // namespace nav::mapmatch
