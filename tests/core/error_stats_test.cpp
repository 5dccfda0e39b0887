// Streaming error statistics in constant memory against the exact order statistics.
#include <gtest/gtest.h>

#include <random>

#include "nav/core/error_stats.hpp"

namespace nav {
namespace {

TEST(ErrorAccumulator, GivenAMillionErrorsWhenSummarisedThenItAgreesWithTheExactStatistics) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> err(0.0, 1.5);  // metres: most small, a long tail
  ErrorAccumulator acc;
  std::vector<double> all;
  for (int i = 0; i < 1000000; ++i) {
    const double e = err(rng);
    acc.add(e);
    all.push_back(e);
  }
  acc.add(std::numeric_limits<double>::quiet_NaN());  // ignored
  const ErrorStats a = acc.summary(), x = summarizeErrors(all);
  EXPECT_EQ(a.count, x.count);
  EXPECT_NEAR(a.rms, x.rms, 1e-9 * x.rms);
  EXPECT_EQ(a.max, x.max);
  EXPECT_NEAR(a.median, x.median, 1e-3 * x.median);
  EXPECT_NEAR(a.p95, x.p95, 1e-3 * x.p95);
}

TEST(ErrorAccumulator, GivenZerosAndHugeErrorsWhenSummarisedThenTheEndsAreKept) {
  ErrorAccumulator acc;
  for (int i = 0; i < 10; ++i) acc.add(0.0);
  acc.add(1e9);
  const ErrorStats s = acc.summary();
  EXPECT_EQ(s.count, 11u);
  EXPECT_EQ(s.median, 0.0);
  EXPECT_EQ(s.max, 1e9);
  EXPECT_EQ(ErrorAccumulator().summary().count, 0u);
}

}  // namespace
}  // namespace nav
