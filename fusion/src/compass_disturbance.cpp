#include "nav/fusion/compass_disturbance.hpp"

#include <algorithm>
#include <cmath>

#include "nav/fusion/models/compass_model.hpp"

namespace nav::fusion {

void CompassDisturbanceDetector::reset() {
  ring_.clear();
  disturbed_ = false;
}

void CompassDisturbanceDetector::endDisturbance(double time_s, const Eigen::Vector2d& reading,
                                                double rotation_rad) {
  disturbed_ = false;
  ring_.push({time_s, reading, rotation_rad});
}

const CompassDisturbanceDetector::Entry* CompassDisturbanceDetector::entryBefore(
    double time_s) const {
  // Newest clean entry at least window_s old; the oldest kept one if none is that old.
  const Entry* found = nullptr;
  for (std::size_t k = 0; k < ring_.size(); ++k) {
    const Entry& e = ring_.back(k);
    found = &e;
    if (time_s - e.time_s >= cfg_.window_s) break;
  }
  return found;
}

Eigen::Vector2d CompassDisturbanceDetector::residual(const Entry& e, const Eigen::Vector2d& reading,
                                                     double rotation_rad,
                                                     const CompassDisturbanceContext& c,
                                                     double& sigma) const {
  const double turn = rotation_rad - e.rotation_rad;
  const Eigen::Vector2d predicted =
      models::compassChangeOverTurn(*c.state, c.declination_rad, turn);
  const double amp = models::compassAmplitude(*c.state);
  const double model_err = std::abs(turn) * (c.amp_sd + amp * c.heading_sd_rad);
  sigma = std::sqrt(2.0 * c.noise_sd * c.noise_sd + model_err * model_err);
  return reading - e.reading - predicted;
}

CompassDisturbanceDetector::Verdict CompassDisturbanceDetector::update(
    double time_s, const Eigen::Vector2d& reading, double rotation_rad,
    const CompassDisturbanceContext& c) {
  const double dt = !ring_.empty() || disturbed_ ? std::max(0.0, time_s - last_time_s_) : 0.0;
  last_time_s_ = time_s;
  if (disturbed_) return whileDisturbed(time_s, dt, reading, rotation_rad, c);
  if (const Entry* e = entryBefore(time_s)) {
    double sigma = 0.0;
    const Eigen::Vector2d r = residual(*e, reading, rotation_rad, c, sigma);
    if (r.norm() > cfg_.onset_sigmas * sigma) {
      disturbed_ = true;
      ref_ = *e;
      recent_mean_ = r;
      recent_var_ = 0.0;
      return Verdict::kDisturbed;
    }
  }
  ring_.push({time_s, reading, rotation_rad});
  return Verdict::kClean;
}

CompassDisturbanceDetector::Verdict CompassDisturbanceDetector::whileDisturbed(
    double time_s, double dt_s, const Eigen::Vector2d& reading, double rotation_rad,
    const CompassDisturbanceContext& c) {
  double sigma = 0.0;
  const Eigen::Vector2d r = residual(ref_, reading, rotation_rad, c, sigma);
  const double noise_only = std::sqrt(2.0) * c.noise_sd;
  if (r.norm() < cfg_.end_sigmas * sigma && sigma <= cfg_.end_max_sigma_ratio * noise_only) {
    disturbed_ = false;
    ring_.push({time_s, reading, rotation_rad});
    return Verdict::kClean;
  }
  // Exponential mean and spread of the displacement over the last seconds.
  const double gain = 1.0 - std::exp(-dt_s / cfg_.shift_time_constant_s);
  const Eigen::Vector2d dev = r - recent_mean_;
  recent_mean_ += gain * dev;
  recent_var_ += gain * (dev.squaredNorm() - recent_var_);
  if (time_s - ref_.time_s >= cfg_.persist_s) {
    const double steady = cfg_.steady_sigmas * std::sqrt(2.0) * c.noise_sd;
    if (recent_var_ <= steady * steady) {
      reset();
      return Verdict::kMagnetizationChange;
    }
  }
  return Verdict::kDisturbed;
}

}  // namespace nav::fusion
