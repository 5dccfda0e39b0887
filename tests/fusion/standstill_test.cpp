// The standstill rule: speed zero for a while and yaw-rate samples that look still. A car that
// rocks, creeps or turns on the spot while its speed sensor reads 0 keeps its bias.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"

namespace nav::fusion {
namespace {

/// An engine whose heading is known: started at 90 deg.
struct StartedEngine {
  Engine e;
  StartedEngine() { e.setStart({52.5, 13.37}, 90.0); }
};

/// Pushes `seconds` at 10 Hz with the speed reading 0 and the gyro reading `rate(t)`.
template <class Rate>
double standFor(Engine& e, double t0, double seconds, Rate rate) {
  double t = t0;
  for (int i = 1; i <= static_cast<int>(seconds * 10.0); ++i) {
    t = t0 + 0.1 * i;
    e.pushSpeed({t, 0.0, false});
    e.pushGyro({t, rate(t)});
  }
  return t;
}

}  // namespace

TEST(Standstill, GivenAStillCarWithBias005WhenStandingThenTheBiasIsFoundAndTheHeadingHeld) {
  StartedEngine started;
  Engine& e = started.e;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  standFor(e, 0.0, 30.0, [&](double) { return 0.05 + noise(rng); });
  EXPECT_NEAR(e.estimate().gyro_bias_dps, 0.05, 0.01);
  EXPECT_NEAR(wrap180Deg(e.estimate().heading_deg - 90.0), 0.0, 0.05);
  EXPECT_GT(e.diagnostics().standstill.zero_rate_fused, 20u);
}

// Berlin, t = 126-128 s: the speed reads 0 while the car rocks, the yaw rate swinging between
// -0.2 and +0.6 deg/s. Taken as the bias, it walked the heading off by 40-50 deg.
TEST(Standstill, GivenACarRockingAtSpeedZeroWhenStandingThenTheBiasIsNotReset) {
  StartedEngine started;
  Engine& e = started.e;
  const double before = e.estimate().gyro_bias_dps;
  standFor(e, 0.0, 20.0, [](double t) { return 0.2 + 0.4 * std::sin(2.0 * kPi * 1.3 * t); });
  EXPECT_NEAR(e.estimate().gyro_bias_dps, before, 0.01);
  EXPECT_GT(e.diagnostics().standstill.moving_windows, 10u);
  EXPECT_EQ(e.diagnostics().standstill.zero_rate_fused, 0u);
}

// A speed sensor that reads 0 below 2 km/h while the car turns on the spot (a car park): the
// gyro's steady 8 deg/s is a turn, not a bias, and the heading follows it.
TEST(Standstill, GivenATurnOnTheSpotAtSpeedZeroWhenStandingThenTheHeadingFollowsTheTurn) {
  StartedEngine started;
  Engine& e = started.e;
  standFor(e, 0.0, 10.0, [](double) { return 8.0; });
  EXPECT_NEAR(e.estimate().gyro_bias_dps, 0.0, 0.05);
  EXPECT_NEAR(wrap180Deg(e.estimate().heading_deg - 170.0), 0.0, 2.0);
}

// Creeping in a queue at a steady 1 deg/s with the speed reading 0, once a stop has shown the
// bias (0.05 deg/s): still-looking windows that agree with each other, but imply a bias change
// beyond what a gyro does (max_bias_jump_dps): not taken.
TEST(Standstill, GivenASteadyCreepingTurnAtSpeedZeroAfterAStopWhenStandingThenTheBiasIsKept) {
  StartedEngine started;
  Engine& e = started.e;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  double t = standFor(e, 0.0, 20.0, [&](double) { return 0.05 + noise(rng); });
  const std::size_t fused_still = e.diagnostics().standstill.zero_rate_fused;
  ASSERT_NEAR(e.estimate().gyro_bias_dps, 0.05, 0.01);
  // Moving off and stopping again resets the standstill's clock.
  for (int i = 1; i <= 50; ++i) {
    t += 0.1;
    e.pushSpeed({t, 3.0, false});
    e.pushGyro({t, 0.05 + noise(rng)});
  }
  standFor(e, t, 20.0, [&](double) { return 1.05 + noise(rng); });
  EXPECT_NEAR(e.estimate().gyro_bias_dps, 0.05, 0.02);
  EXPECT_EQ(e.diagnostics().standstill.zero_rate_fused, fused_still);
  EXPECT_GT(e.diagnostics().standstill.zero_rate_rejected, 10u);
}

}  // namespace nav::fusion
