#include "nav/fusion/sign_check.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {
AlignmentConfig windowConfig() {
  AlignmentConfig a;
  a.min_scale = 0.0;
  a.max_scale = 1e9;
  return a;
}
}  // namespace

SignCheck::SignCheck(const SignCheckConfig& cfg)
    : cfg_(cfg), as_given_(windowConfig()), negated_(windowConfig()) {}

void SignCheck::reset() {
  as_given_.reset();
  negated_.reset();
  window_ = {};
}

void SignCheck::addMotion(double time_s, double turn_rad, double distance_m) {
  if (!cfg_.enabled) return;
  if (!window_.start_s) window_.start_s = time_s;
  last_time_s_ = time_s;
  driven_m_ += std::abs(distance_m);
  window_.gyro_turn_rad += turn_rad;
  if (gyro_ == SignVerdict::kUnknown) {
    as_given_.addMotion(time_s, turn_rad, distance_m);
    negated_.addMotion(time_s, -turn_rad, distance_m);
  }
  if (time_s - *window_.start_s > cfg_.max_window_s) reset();
}

void SignCheck::addFix(double time_s, const EastNorth& fix, double sigma_m, double bias_sd_rad_s) {
  if (!cfg_.enabled || gyro_ != SignVerdict::kUnknown) return;
  as_given_.addFix(time_s, fix, sigma_m, bias_sd_rad_s);
  negated_.addFix(time_s, fix, sigma_m, bias_sd_rad_s);
  decideGyro(time_s);
}

void SignCheck::decideGyro(double time_s) {
  if (as_given_.fixes() < cfg_.min_fixes || as_given_.distanceM() < cfg_.min_distance_m ||
      as_given_.turnedRad() < degToRad(cfg_.min_turn_deg)) {
    return;
  }
  const double given = std::max(as_given_.residualChi2(), 1e-9);
  const double other = std::max(negated_.residualChi2(), 1e-9);
  const auto held = [&](std::optional<double>& since, bool better) {
    if (!better) {
      since.reset();
      return false;
    }
    if (!since) since = time_s;
    return time_s - *since >= cfg_.sustained_s;
  };
  const bool negated_held =
      held(window_.negated_better_since_s, given > cfg_.sustained_chi2_ratio * other);
  const bool given_held =
      held(window_.given_better_since_s, other > cfg_.sustained_chi2_ratio * given);
  if (given > cfg_.min_chi2_ratio * other || negated_held) {
    gyro_ = SignVerdict::kFlipped;
  } else if (other > cfg_.min_chi2_ratio * given || given_held) {
    gyro_ = SignVerdict::kConfirmed;
  } else {
    return;  // not decisive yet: the window grows until it expires
  }
  gyro_at_s_ = time_s;
  gyro_after_m_ = driven_m_;
}

void SignCheck::addCompass(const Eigen::Vector2d& reading) {
  if (!cfg_.enabled || compass_vs_gyro_ != SignVerdict::kUnknown || reading.isZero()) return;
  const double h = std::atan2(reading.y(), reading.x());
  if (window_.last_compass_heading_rad)
    window_.compass_turn_rad += wrapPi(h - *window_.last_compass_heading_rad);
  window_.last_compass_heading_rad = h;
  decideCompass(last_time_s_);
}

void SignCheck::decideCompass(double time_s) {
  if (std::abs(window_.gyro_turn_rad) < degToRad(cfg_.min_turn_deg)) return;
  // psi_m = atan2(Vy, Vx) turns with the heading: the same sign as the gyro's turn.
  const bool opposite = window_.compass_turn_rad * window_.gyro_turn_rad < 0.0 &&
                        std::abs(window_.compass_turn_rad) >= degToRad(cfg_.compass_min_turn_deg);
  const bool same = window_.compass_turn_rad * window_.gyro_turn_rad > 0.0 &&
                    std::abs(window_.compass_turn_rad) >= degToRad(cfg_.compass_min_turn_deg);
  if (!opposite && !same) return;
  compass_vs_gyro_ = opposite ? SignVerdict::kFlipped : SignVerdict::kConfirmed;
  compass_at_s_ = time_s;
}

SignVerdict SignCheck::compass() const {
  if (compass_vs_gyro_ == SignVerdict::kUnknown || gyro_ == SignVerdict::kUnknown) {
    return SignVerdict::kUnknown;
  }
  // Against a flipped gyro, a compass that turns the other way turns the right way.
  const bool gyro_right = gyro_ == SignVerdict::kConfirmed;
  const bool with_gyro = compass_vs_gyro_ == SignVerdict::kConfirmed;
  return gyro_right == with_gyro ? SignVerdict::kConfirmed : SignVerdict::kFlipped;
}

}  // namespace nav::fusion
