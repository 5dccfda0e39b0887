// The RTS smoother (fusion/rts_smoother.hpp) on a hand-made forward pass: a car driving straight
// north at 10 m/s for 5 s, heading known to 2 deg, the gyro reading 0.
#include "nav/fusion/rts_smoother.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/heading_model.hpp"

namespace nav::fusion {
namespace {

/// 50 gyro steps of 0.1 s, recorded; the filter after them.
NavFilter forwardPass(RtsSmoother& smoother, std::vector<NavVector>& filtered) {
  NavFilter f;
  f.startHeading(0.0, std::pow(degToRad(2.0), 2));
  f.startPosition(0.0, 0.0, 5.0);
  for (int k = 0; k < 50; ++k) {
    smoother.beforePredict(f);
    MotionStep step;
    step.dt_s = 0.1;
    step.distance_m = 1.0;
    f.predict(step);
    smoother.afterPredict(0.1 * (k + 1), step, f);
    filtered.push_back(f.state());
  }
  return f;
}

TEST(RtsSmoother, GivenNoMeasurementWhenSmoothedThenEveryStateIsTheForwardOne) {
  RtsSmoother smoother(ProcessConfig{});
  std::vector<NavVector> filtered;
  const NavFilter f = forwardPass(smoother, filtered);
  smoother.finish(f);
  const std::vector<SmoothedState> s = smoother.smooth();
  ASSERT_EQ(s.size(), 50u);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_NEAR(s[k].x(kTheta), filtered[k](kTheta), 1e-12) << k;
    EXPECT_NEAR(s[k].x(kNorth), filtered[k](kNorth), 1e-9) << k;
    EXPECT_TRUE(s[k].heading_known && s[k].position_known);
  }
}

TEST(RtsSmoother, GivenAHeadingMeasuredAtTheEndWhenSmoothedThenItReachesBackToTheStart) {
  // GIVEN the forward pass and, after its last step, a heading of 1 deg measured to 0.5 deg
  RtsSmoother smoother(ProcessConfig{});
  std::vector<NavVector> filtered;
  NavFilter f = forwardPass(smoother, filtered);
  ASSERT_TRUE(
      f.apply(models::courseMeasurement(f.state(), degToRad(1.0), degToRad(0.5)), kNoGate).fused());
  smoother.finish(f);
  // WHEN smoothed
  const std::vector<SmoothedState> s = smoother.smooth();
  ASSERT_EQ(s.size(), 50u);
  // THEN the last step is the filtered state, and the first, which the forward pass left at
  // 0 deg +- 2, is moved towards the measurement with a smaller sd (part of the heading seen at
  // the end is the gyro bias integrated over the 5 s: measured 0.36 deg, sd 1.59 deg)
  EXPECT_NEAR(s.back().x(kTheta), f.state()(kTheta), 1e-9);
  EXPECT_NEAR(filtered.front()(kTheta), 0.0, 1e-12);
  EXPECT_GT(radToDeg(s.front().x(kTheta)), 0.2);
  EXPECT_LT(radToDeg(s.front().x(kTheta)), radToDeg(f.state()(kTheta)));
  EXPECT_LT(radToDeg(s.front().heading_sd_rad), 1.8);
  // and the position: driven north at 1 deg, each smoothed step east of the forward one
  EXPECT_GT(s[25].x(kEast), filtered[25](kEast));
}

}  // namespace
}  // namespace nav::fusion
