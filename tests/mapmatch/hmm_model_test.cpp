// The matcher's HMM terms on their own: emission and transition log-likelihoods.
#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/mapmatch/hmm_model.hpp"

namespace nav::mapmatch {
namespace {

maps::EdgeProjection candidate(double distance_m, double bearing_deg) {
  maps::EdgeProjection p;
  p.distance_m = distance_m;
  p.bearing_rad = degToRad(bearing_deg);
  return p;
}

}  // namespace

TEST(HmmEmission, GivenAFixTwoSigmasFromTheRoadWithoutHeadingThenMinusTwo) {
  Observation o;
  o.sigma_m = 5.0;
  EXPECT_DOUBLE_EQ(emissionLogLikelihood(o, candidate(10.0, 0.0), false, {}), -2.0);
}

TEST(HmmEmission, GivenAHeadingOneSdOffTheRoadsBearingThenHalfAUnitMore) {
  Observation o;
  o.sigma_m = 5.0;
  o.heading_rad = degToRad(30.0);
  o.heading_sd_rad = degToRad(20.0);
  // Across north: 350 deg is 20 deg from 10 deg, wrapped.
  EXPECT_NEAR(emissionLogLikelihood(o, candidate(0.0, 10.0), false, {}), -0.5, 1e-12);
  EXPECT_NEAR(emissionLogLikelihood(o, candidate(0.0, 50.0), false, {}), -0.5, 1e-12);
  o.heading_rad = degToRad(350.0);
  EXPECT_NEAR(emissionLogLikelihood(o, candidate(0.0, 10.0), false, {}), -0.5, 1e-12);
  // Without its own sd, the config's.
  o.heading_sd_rad = kUnknown;
  MatchConfig cfg;
  cfg.emission.heading_sd_deg = 10.0;
  EXPECT_NEAR(emissionLogLikelihood(o, candidate(0.0, 10.0), false, cfg), -2.0, 1e-12);
}

TEST(HmmEmission, GivenAGpsFixOnATunnelEdgeThenTheTunnelPenaltyButNotForDeadReckoning) {
  Observation o;
  MatchConfig cfg;
  cfg.emission.tunnel_penalty = 6.0;
  EXPECT_DOUBLE_EQ(emissionLogLikelihood(o, candidate(0.0, 0.0), true, cfg), -6.0);
  o.gps = false;
  EXPECT_DOUBLE_EQ(emissionLogLikelihood(o, candidate(0.0, 0.0), true, cfg), 0.0);
}

TEST(HmmTransition, GivenARouteTenMetresLongerThanTheDriveThenMinusTenOverBeta) {
  Motion m;
  m.moved_m = 100.0;
  m.beta_m = 5.0;
  EXPECT_DOUBLE_EQ(transitionLogLikelihood(110.0, candidate(0, 0), candidate(0, 90), m), -2.0);
  EXPECT_DOUBLE_EQ(transitionLogLikelihood(90.0, candidate(0, 0), candidate(0, 90), m), -2.0);
}

TEST(HmmTransition, GivenAGyroTurnThenTheRoadsTurnIsComparedWithIt) {
  Motion m;
  m.moved_m = 50.0;
  m.beta_m = 2.0;
  m.turn_rad = degToRad(90.0);
  m.turn_scale_rad = degToRad(15.0);
  // The road turned right by 90 deg as the car did: no cost beyond the distance's.
  EXPECT_NEAR(transitionLogLikelihood(50.0, candidate(0, 350), candidate(0, 80), m), 0.0, 1e-12);
  // The road went straight on: 90 deg of mismatch over a 15-deg scale.
  EXPECT_NEAR(transitionLogLikelihood(50.0, candidate(0, 0), candidate(0, 0), m), -6.0, 1e-12);
  // The road turned left: 180 deg of mismatch.
  EXPECT_NEAR(transitionLogLikelihood(50.0, candidate(0, 0), candidate(0, 270), m), -12.0, 1e-9);
}

}  // namespace nav::mapmatch

namespace nav::mapmatch {

TEST(
    HmmOffRoad,
    GivenTheDefaultsWhenTheFixIsGoodOrPoorThenOffTheRoadIsAsLikelyAsARoadFiveSigmaOrTwentyMetresAway) {
  Observation o;
  MatchConfig cfg;
  o.sigma_m = 5.0;  // 5 sigma = 25 m: as likely as a road 25 m away (-12.5)
  EXPECT_DOUBLE_EQ(offroadEmissionLogLikelihood(o, cfg), -12.5);
  o.sigma_m = 3.0;  // 5 sigma = 15 m is less than the 20-m floor: as a road 20 m away
  EXPECT_NEAR(offroadEmissionLogLikelihood(o, cfg), -0.5 * (20.0 / 3.0) * (20.0 / 3.0), 1e-12);
  EXPECT_NEAR(offroadEmissionLogLikelihood(o, cfg),
              emissionLogLikelihood(o, candidate(20.0, 0.0), false, cfg), 1e-12);
}

TEST(HmmPlausibleSpeed, GivenAThirtySecondGapWhenTheRouteOutrunsTheRoadClassThenItPaysTheExcess) {
  using maps::RoadClass;
  // GIVEN residential streets at both ends: 22 m/s x 30 s + 50 m slack = 710 m plausible
  EXPECT_DOUBLE_EQ(implausibleSpeedLogLikelihood(700.0, RoadClass::kResidential,
                                                 RoadClass::kResidential, 30.0, 50.0, 5.0),
                   0.0);
  EXPECT_DOUBLE_EQ(implausibleSpeedLogLikelihood(810.0, RoadClass::kResidential,
                                                 RoadClass::kResidential, 30.0, 50.0, 5.0),
                   -20.0);
  // WHEN one end is a motorway (45 m/s): 1,400 m are plausible
  EXPECT_DOUBLE_EQ(implausibleSpeedLogLikelihood(810.0, RoadClass::kResidential,
                                                 RoadClass::kMotorway, 30.0, 50.0, 5.0),
                   0.0);
  // THEN without a time nothing is known, nothing is charged
  EXPECT_DOUBLE_EQ(implausibleSpeedLogLikelihood(1e5, RoadClass::kService, RoadClass::kService,
                                                 kUnknown, 50.0, 5.0),
                   0.0);
  EXPECT_LT(plausibleSpeedMps(RoadClass::kService), plausibleSpeedMps(RoadClass::kResidential));
  EXPECT_LT(plausibleSpeedMps(RoadClass::kPrimary), plausibleSpeedMps(RoadClass::kMotorwayLink));
}

}  // namespace nav::mapmatch

namespace nav::mapmatch {

TEST(HmmLanes, GivenAThreeLaneRoadWhenTheFixIsInItsOuterLaneThenItIsAMixtureOverTheLanes) {
  Observation o;
  o.sigma_m = 3.0;
  const MatchConfig cfg;  // lanes 3.5 m wide
  // GIVEN one lane (or none known): the plain Gaussian
  EXPECT_DOUBLE_EQ(emissionLogLikelihood(o, candidate(3.5, 0.0), false, cfg, 1),
                   emissionLogLikelihood(o, candidate(3.5, 0.0), false, cfg));
  EXPECT_DOUBLE_EQ(emissionLogLikelihood(o, candidate(3.5, 0.0), false, cfg, 0),
                   -0.5 * (3.5 / 3.0) * (3.5 / 3.0));
  // WHEN the road has three lanes (centres -3.5, 0, 3.5 m) and the fix is 3.5 m off its line
  const auto g = [](double d) { return std::exp(-0.5 * (d / 3.0) * (d / 3.0)); };
  const double three = emissionLogLikelihood(o, candidate(3.5, 0.0), false, cfg, 3);
  // THEN it is log((g(7) + g(3.5) + g(0)) / 3) = -0.646: likelier than 3.5 m off a one-lane
  // road (-0.681), less likely than on a one-lane road's line (0: a third of the cars are in
  // that lane); 20 m off a six-lane road is far likelier than 20 m off a one-lane one
  EXPECT_NEAR(three, std::log((g(7.0) + g(3.5) + g(0.0)) / 3.0), 1e-12);
  EXPECT_NEAR(three, -0.646, 1e-3);
  EXPECT_GT(three, emissionLogLikelihood(o, candidate(3.5, 0.0), false, cfg, 1));
  EXPECT_LT(three, emissionLogLikelihood(o, candidate(0.0, 0.0), false, cfg, 1));
  EXPECT_GT(emissionLogLikelihood(o, candidate(20.0, 0.0), false, cfg, 6),
            emissionLogLikelihood(o, candidate(20.0, 0.0), false, cfg, 1) + 10.0);
}

}  // namespace nav::mapmatch
