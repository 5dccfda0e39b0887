// The paper's experiments (Hoshino et al., sections 4-5), reproduced on simulated drives.
// Common scenario: 10 Hz, H = 30 uT, declination -7.4 deg (Tokyo), an urban drive of straights,
// 90-degree turns and stops at 8-16 m/s, gyro noise 0.05 deg/s per sample, compass noise 0.3 uT.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "paper_scenario.hpp"

namespace nav::test {
namespace {

void printErrors(const char* name, const ScenarioTrace& tr) {
  const std::size_t from = tr.indexAt(120.0);
  std::printf(
      "[%s] heading error after 120 s: filter RMS %.2f max %.2f deg | compass-only RMS %.1f "
      "max %.1f deg | gyro-only max %.1f deg\n",
      name, tr.rmsAfter(120.0), tr.maxAfter(120.0),
      ScenarioTrace::rms(tr.compass_only_err_deg, from),
      ScenarioTrace::maxAbs(tr.compass_only_err_deg, from, tr.t_s.size()),
      ScenarioTrace::maxAbs(tr.gyro_only_err_deg, 0, tr.t_s.size()));
  const auto& c = tr.counters;
  std::printf(
      "[%s] compass fused %zu, held (no turn yet) %zu, rejected: gate %zu, magnitude %zu, "
      "disturbance %zu; magnetization changes adopted %zu; learning fits %zu; calibrated at %.1f "
      "s\n",
      name, c.fused, c.held_unobservable, c.rejected_gate, c.rejected_magnitude,
      c.rejected_disturbance, c.relearned, c.learning_fits, tr.calibrated_at_s.value_or(-1.0));
}

/// The drive of Fig. 7: bias 0.3 deg/s + 0.1 deg/s sine, body magnetization (4, -6) uT changed
/// to (9, -2) at 300 s, disturbance bursts every ~60 s.
PaperScenario fig7(std::uint64_t seed) {
  PaperScenario sc;
  sc.seed = seed;
  sc.gyro.bias_dps = 0.3;
  sc.gyro.bias_sine_amp_dps = 0.1;
  sc.compass.off_x_ut = 4.0;
  sc.compass.off_y_ut = -6.0;
  sc.compass.steps = {{300.0, 9.0, -2.0}};
  sc.compass.burst_mean_interval_s = 60.0;
  return sc;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

}  // namespace

// Fig. 2: a magnet near the compass at 300 s.
TEST(HeadingPaper, GivenBodyMagnetizationStepAt300sWhenDrivingThenNewValueWithin1uTBy420s) {
  PaperScenario sc;
  sc.duration_s = 900.0;
  sc.compass.off_x_ut = 4.0;
  sc.compass.off_y_ut = -6.0;
  sc.compass.steps = {{300.0, 9.0, -2.0}};
  const ScenarioTrace tr = runPaperScenario(sc);
  printErrors("fig2", tr);
  const std::size_t i299 = tr.indexAt(299.0);
  EXPECT_NEAR(tr.off_x[i299], 4.0, 1.0);
  EXPECT_NEAR(tr.off_y[i299], -6.0, 1.0);
  const std::size_t i420 = tr.indexAt(420.0);
  std::printf("[fig2] magnetization at 420 s: (%.2f, %.2f) uT, truth (9, -2)\n", tr.off_x[i420],
              tr.off_y[i420]);
  for (std::size_t i = i420; i < tr.t_s.size(); ++i) {
    ASSERT_NEAR(tr.off_x[i], 9.0, 1.0) << "t=" << tr.t_s[i];
    ASSERT_NEAR(tr.off_y[i], -2.0, 1.0) << "t=" << tr.t_s[i];
  }
  EXPECT_LT(ScenarioTrace::maxAbs(tr.err_deg, tr.indexAt(290.0), tr.indexAt(450.0)), 5.0);
  EXPECT_EQ(tr.counters.relearned, 1u);
}

// Fig. 3: no body effect; only rx*Hi and ry*Hi are observable.
TEST(HeadingPaper, GivenNoBodyEffectWhenDriving10MinutesThenMeanSemiAxisWithin2PercentOf30uT) {
  PaperScenario sc;
  sc.duration_s = 600.0;
  const ScenarioTrace tr = runPaperScenario(sc);
  printErrors("fig3", tr);
  const double mean_axis = 0.5 * (tr.amp_x.back() + tr.amp_y.back());
  std::printf("[fig3] semi-axes after 600 s: %.3f, %.3f uT (mean %.3f, truth 30)\n",
              tr.amp_x.back(), tr.amp_y.back(), mean_axis);
  EXPECT_NEAR(mean_axis, 30.0, 0.02 * 30.0);
}

// Fig. 4: gains 1.5 and 0.5 on the two axes.
TEST(HeadingPaper, GivenBodyEffectGains15And05WhenDriving10MinutesThenSemiAxesWithin3Percent) {
  PaperScenario sc;
  sc.duration_s = 600.0;
  sc.compass.gain_x = 1.5;
  sc.compass.gain_y = 0.5;
  const ScenarioTrace tr = runPaperScenario(sc);
  printErrors("fig4", tr);
  std::printf("[fig4] semi-axes after 600 s: %.3f, %.3f uT (truth 45, 15)\n", tr.amp_x.back(),
              tr.amp_y.back());
  EXPECT_NEAR(tr.amp_x.back(), 45.0, 0.03 * 45.0);
  EXPECT_NEAR(tr.amp_y.back(), 15.0, 0.03 * 15.0);
}

// Fig. 5: bias 0.3 deg/s plus a 0.1 deg/s sine of 40-minute period, 50 minutes.
TEST(HeadingPaper, GivenDriftingGyroBiasWhenDriving50MinutesThenBiasFollowedAndHeadingUnder2Deg) {
  PaperScenario sc;
  sc.gyro.bias_dps = 0.3;
  sc.gyro.bias_sine_amp_dps = 0.1;
  const ScenarioTrace tr = runPaperScenario(sc);
  printErrors("fig5", tr);
  std::vector<double> bias_err;
  for (std::size_t i = tr.indexAt(300.0); i < tr.t_s.size(); ++i) {
    bias_err.push_back(std::abs(tr.bias_dps[i] - tr.true_bias_dps[i]));
  }
  const double p99 = percentile(bias_err, 0.99);
  const double worst = *std::max_element(bias_err.begin(), bias_err.end());
  std::printf("[fig5] |bias error| after 300 s: median %.4f, 99th pct %.4f, max %.4f deg/s\n",
              percentile(bias_err, 0.5), p99, worst);
  EXPECT_LE(p99, 0.01);
  EXPECT_LT(tr.maxAfter(0.0 + 120.0), 2.0);
  EXPECT_GT(ScenarioTrace::maxAbs(tr.gyro_only_err_deg, 0, tr.t_s.size()), 30.0);
}

// Fig. 7: the 50-minute drive with all of the above plus disturbance bursts every ~60 s,
// 2-10 s long, 5-25 uT. The paper stayed under 10 degrees.
TEST(HeadingPaper, GivenDisturbanceBurstsWhenDriving50MinutesThenHeadingMaxUnder3RmsUnder1) {
  const ScenarioTrace tr = runPaperScenario(fig7(1));
  printErrors("fig7", tr);
  EXPECT_LT(tr.maxAfter(120.0), 3.0);
  EXPECT_LT(tr.rmsAfter(120.0), 1.0);
  // The bursts were seen and kept out.
  EXPECT_GT(
      tr.counters.rejected_disturbance + tr.counters.rejected_gate + tr.counters.rejected_magnitude,
      1000u);
  // Compass-only heading is far worse: the filter is doing the work.
  EXPECT_GT(ScenarioTrace::maxAbs(tr.compass_only_err_deg, tr.indexAt(120.0), tr.t_s.size()), 20.0);
}

// The same drive on other seeds: the bars hold for drives that turn in their first minutes.
TEST(HeadingPaper, GivenFiveSeedsOfTheFig7DriveWhenFilteredThenEveryOneMeetsTheBars) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const ScenarioTrace tr = runPaperScenario(fig7(seed));
    std::printf("[fig7 seed %llu] RMS %.2f max %.2f deg\n", static_cast<unsigned long long>(seed),
                tr.rmsAfter(120.0), tr.maxAfter(120.0));
    EXPECT_LT(tr.maxAfter(120.0), 3.0) << "seed " << seed;
    EXPECT_LT(tr.rmsAfter(120.0), 1.0) << "seed " << seed;
  }
}

// A cold start as a new car has it: the body's magnetization (4, -6) uT unknown to the filter,
// and the disturbance bursts from t = 0, while the compass is still learning. The compass is
// calibrated only on readings that agree; until then the heading's sd covers what the unknown
// offsets can do.
TEST(HeadingPaper,
     GivenUnknownOffsetsAndBurstsFromTheStartWhenDrivingThenHeadingUnder5DegAndHonest) {
  double within = 0.0;
  constexpr std::uint64_t kSeeds = 12;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    PaperScenario sc = fig7(seed);
    sc.compass.burst_first_s = 0.0;
    const ScenarioTrace tr = runPaperScenario(sc);
    within += tr.withinSdAfter(120.0, 3.0) / static_cast<double>(kSeeds);
    std::printf(
        "[cold start seed %llu] after 120 s: max %.2f deg, RMS %.2f deg, within 3 sd %.2f %%; "
        "calibrated at %.1f s\n",
        static_cast<unsigned long long>(seed), tr.maxAfter(120.0), tr.rmsAfter(120.0),
        100.0 * tr.withinSdAfter(120.0, 3.0), tr.calibrated_at_s.value_or(-1.0));
    EXPECT_LE(tr.maxAfter(120.0), 5.0) << "seed " << seed;
    // Seed 1 is the weakest (98.7 %): after the magnetization step at 300 s the bias estimate
    // lags the sine by 0.02 deg/s while the compass is held, and the sd does not cover it.
    EXPECT_GE(tr.withinSdAfter(120.0, 3.0), 0.985) << "seed " << seed;
  }
  std::printf("[cold start, %llu seeds] within 3 sd after 120 s: %.2f %%\n",
              static_cast<unsigned long long>(kSeeds), 100.0 * within);
  EXPECT_GE(within, 0.99);
}

}  // namespace nav::test
