#pragma once
/// @file error_stats.hpp
/// Streaming statistics of absolute errors in constant memory, so that scoring a day of 10 Hz
/// data (or a soak of any length) does not grow: count, RMS and maximum exact; median and 95th
/// percentile from a histogram of logarithmic bins 0.1 % wide (the value given is the mean of
/// the errors in the bin the percentile falls in: within 0.1 % of the exact order statistic).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace nav {

/// RMS, median, 95th percentile and maximum of absolute errors.
struct ErrorStats {
  std::size_t count = 0;
  double rms = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
};

class ErrorAccumulator {
 public:
  /// Errors from kMin to kMax are binned; smaller ones count as 0, larger ones go to the last
  /// bin (the maximum stays exact).
  static constexpr double kMin = 1e-6, kMax = 1e7;
  ErrorAccumulator();
  /// Adds |error|; a non-finite error is ignored.
  void add(double error);
  ErrorStats summary() const;
  std::size_t count() const { return count_; }

 private:
  double quantile(double p) const;
  std::vector<std::uint32_t> counts_;  ///< fixed size: allocated once
  std::vector<double> sums_;           ///< the errors in each bin, summed
  std::size_t count_ = 0;
  double sum_sq_ = 0.0, max_ = 0.0;
};

/// The exact statistics of a sample (for small samples and tests).
ErrorStats summarizeErrors(std::vector<double> abs_errors);

}  // namespace nav
