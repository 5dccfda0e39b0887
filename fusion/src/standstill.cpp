#include "nav/fusion/standstill.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/zero_rate_model.hpp"

namespace nav::fusion {

StandstillDetector::StandstillDetector(const StandstillConfig& cfg, double gyro_noise_dps)
    : cfg_(cfg), gyro_noise_rad_s_(degToRad(gyro_noise_dps)) {}

void StandstillDetector::reset() {
  const StandstillCounters kept = counters_;
  const std::optional<double> fused = last_fused_s_;
  const AidStatus status = status_;
  *this = StandstillDetector(cfg_, radToDeg(gyro_noise_rad_s_));
  counters_ = kept;
  last_fused_s_ = fused;
  status_ = status;
}

bool StandstillDetector::speedZero(double time_s) const {
  return speed_time_s_ && time_s - *speed_time_s_ <= cfg_.speed_timeout_s &&
         speed_mps_ < cfg_.max_speed_mps;
}

bool StandstillDetector::moving(double time_s) const {
  return speed_time_s_ && time_s - *speed_time_s_ <= cfg_.speed_timeout_s &&
         speed_mps_ >= cfg_.max_speed_mps;
}

bool StandstillDetector::still(double time_s) const { return still_ && speedZero(time_s); }

void StandstillDetector::addSpeed(double time_s, double speed_mps) {
  speed_time_s_ = time_s;
  speed_mps_ = speed_mps;
  if (speed_mps >= cfg_.max_speed_mps) {
    stopped_since_s_.reset();
    still_ = false;
    window_start_s_.reset();
  } else if (!stopped_since_s_) {
    stopped_since_s_ = time_s;
  }
}

void StandstillDetector::restartWindow(double time_s) {
  window_start_s_ = time_s;
  n_ = 0;
  sum_ = sum2_ = 0.0;
}

AidDecision<1> StandstillDetector::addGyro(double time_s, double rate_rad_s,
                                           const NavFilter& filter) {
  if (!speedZero(time_s) || !stopped_since_s_) {
    still_ = false;
    window_start_s_.reset();
    rejected_.reset();
    return AidDecision<1>::none();
  }
  if (time_s - *stopped_since_s_ < cfg_.min_stopped_s) return AidDecision<1>::none();
  if (!window_start_s_) restartWindow(time_s);
  ++n_;
  sum_ += rate_rad_s;
  sum2_ += rate_rad_s * rate_rad_s;
  if (time_s - *window_start_s_ < cfg_.window_s ||
      n_ < static_cast<std::size_t>(cfg_.min_window_samples)) {
    return AidDecision<1>::none();
  }
  const double n = static_cast<double>(n_);
  const double mean = sum_ / n;
  const double spread = std::sqrt(std::max(sum2_ / n - mean * mean, 0.0) * n / (n - 1.0));
  restartWindow(time_s);
  ++counters_.windows;
  still_ = spread <= cfg_.max_spread_sigmas * gyro_noise_rad_s_;
  if (!still_) {
    ++counters_.moving_windows;
    return AidDecision<1>::none();
  }
  ++counters_.still_windows;
  // The noise of the window's mean: the gyro's own (or the spread seen, if larger) over n.
  const double sd = std::max(gyro_noise_rad_s_, spread) / std::sqrt(n);
  window_mean_ = mean;
  window_sd_ = sd;
  pending_.measurement = models::zeroRateMeasurement(filter.state(), mean, sd);
  pending_.gate_chi2 = cfg_.gate_chi2;
  return AidDecision<1>::fuse(pending_);
}

AidDecision<1> StandstillDetector::afterUpdate(double time_s, const UpdateResult& r,
                                               const NavFilter& filter) {
  if (r.fused()) {
    ++counters_.zero_rate_fused;
    rejected_.reset();
    last_fused_s_ = time_s;
    return AidDecision<1>::none();
  }
  ++counters_.zero_rate_rejected;
  if (r.outcome != UpdateOutcome::kRejectedGate) return AidDecision<1>::none();
  const double jump = window_mean_ - filter.state()(kGyroBias);
  const bool agrees = rejected_ && std::abs(window_mean_ - rejected_->first) <=
                                       3.0 * std::hypot(window_sd_, rejected_->second);
  if (!agrees || std::abs(jump) > degToRad(cfg_.max_bias_jump_dps)) {
    rejected_ = std::make_pair(window_mean_, window_sd_);
    return AidDecision<1>::none();
  }
  rejected_.reset();
  ++counters_.bias_widened;
  // Unchecked since the last fused window (or a long drive's worth when there was none).
  const double span = last_fused_s_ ? time_s - *last_fused_s_ : cfg_.unchecked_span_s;
  Widening w;
  w.kind = Widening::Kind::kBiasHistory;
  w.var = jump * jump;
  w.span_s = std::min(span, cfg_.unchecked_span_s);
  return AidDecision<1>::widen(w, pending_);
}

}  // namespace nav::fusion
