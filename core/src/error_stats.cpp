#include "nav/core/error_stats.hpp"

#include <algorithm>
#include <cmath>

namespace nav {
namespace {

constexpr double kBinRatio = 1.001;  // 0.1 % per bin
const double kLogRatio = std::log(kBinRatio);
const std::size_t kBins =
    static_cast<std::size_t>(
        std::ceil(std::log(ErrorAccumulator::kMax / ErrorAccumulator::kMin) / kLogRatio)) +
    2;  // bin 0: below kMin; the last: at or above kMax

std::size_t binOf(double v) {
  if (v < ErrorAccumulator::kMin) return 0;
  const double b = std::floor(std::log(v / ErrorAccumulator::kMin) / kLogRatio) + 1.0;
  return std::min(static_cast<std::size_t>(b), kBins - 1);
}

}  // namespace

ErrorAccumulator::ErrorAccumulator() : counts_(kBins, 0), sums_(kBins, 0.0) {}

void ErrorAccumulator::add(double error) {
  if (!std::isfinite(error)) return;
  const double v = std::abs(error);
  const std::size_t b = binOf(v);
  ++counts_[b];
  sums_[b] += v;
  ++count_;
  sum_sq_ += v * v;
  max_ = std::max(max_, v);
}

double ErrorAccumulator::quantile(double p) const {
  // The same order statistic summarizeErrors takes: index round(p (n - 1)).
  const auto rank = static_cast<std::size_t>(p * static_cast<double>(count_ - 1) + 0.5);
  std::size_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += counts_[b];
    if (seen > rank) return sums_[b] / counts_[b];
  }
  return max_;
}

ErrorStats ErrorAccumulator::summary() const {
  ErrorStats s;
  s.count = count_;
  if (count_ == 0) return s;
  s.rms = std::sqrt(sum_sq_ / static_cast<double>(count_));
  s.median = quantile(0.5);
  s.p95 = quantile(0.95);
  s.max = max_;
  return s;
}

ErrorStats summarizeErrors(std::vector<double> e) {
  ErrorStats s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum2 = 0.0;
  for (double v : e) sum2 += v * v;
  s.rms = std::sqrt(sum2 / static_cast<double>(e.size()));
  std::sort(e.begin(), e.end());
  auto pct = [&](double p) {
    return e[static_cast<std::size_t>(p * static_cast<double>(e.size() - 1) + 0.5)];
  };
  s.median = pct(0.5);
  s.p95 = pct(0.95);
  s.max = e.back();
  return s;
}

}  // namespace nav
