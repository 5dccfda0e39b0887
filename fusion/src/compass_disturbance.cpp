#include "nav/fusion/compass_disturbance.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

void CompassDisturbanceDetector::reset() {
  size_ = 0;
  head_ = 0;
  disturbed_ = false;
}

void CompassDisturbanceDetector::endDisturbance(double time_s, const Eigen::Vector2d& reading,
                                                double gyro_angle_rad) {
  disturbed_ = false;
  push({time_s, reading, gyro_angle_rad});
}

void CompassDisturbanceDetector::push(const Entry& e) {
  ring_[head_] = e;
  head_ = (head_ + 1) % kRing;
  if (size_ < kRing) ++size_;
}

const CompassDisturbanceDetector::Entry* CompassDisturbanceDetector::entryBefore(
    double time_s) const {
  // Newest clean entry at least window_s old; the oldest kept one if none is that old.
  const Entry* found = nullptr;
  for (std::size_t k = 1; k <= size_; ++k) {
    const Entry& e = ring_[(head_ + kRing - k) % kRing];
    found = &e;
    if (time_s - e.time_s >= cfg_.window_s) break;
  }
  return found;
}

CompassDisturbanceDetector::Verdict CompassDisturbanceDetector::update(
    double time_s, const Eigen::Vector2d& reading, double gyro_angle_rad, const Model& m) {
  // Residual of the change since entry e against what the rotation explains.
  auto residual = [&](const Entry& e, double& sigma) {
    const double turn = gyro_angle_rad - e.gyro_angle_rad;
    const double psi_e = m.psi_rad - turn;
    const Eigen::Vector2d predicted(m.amp_x * (m.cos_psi - std::cos(psi_e)),
                                    m.amp_y * (m.sin_psi - std::sin(psi_e)));
    const double amp = 0.5 * (m.amp_x + m.amp_y);
    const double model_err = std::abs(turn) * (m.amp_sd + amp * m.heading_sd_rad);
    sigma = std::sqrt(2.0 * m.noise_sd * m.noise_sd + model_err * model_err);
    return Eigen::Vector2d(reading - e.reading - predicted);
  };
  double sigma = 0.0;
  if (!disturbed_) {
    const Entry* e = entryBefore(time_s);
    if (e) {
      const Eigen::Vector2d r = residual(*e, sigma);
      if (r.norm() > cfg_.onset_sigmas * sigma) {
        disturbed_ = true;
        ref_ = *e;
        recent_mean_ = r;
        recent_var_ = 0.0;
        return Verdict::kDisturbed;
      }
    }
    push({time_s, reading, gyro_angle_rad});
    return Verdict::kClean;
  }
  const Eigen::Vector2d r = residual(ref_, sigma);
  if (r.norm() < cfg_.end_sigmas * sigma) {
    disturbed_ = false;
    push({time_s, reading, gyro_angle_rad});
    return Verdict::kClean;
  }
  // Mean and spread of the last few seconds (exponential, ~2 s at 10 Hz). A new body
  // magnetization is a steady shift; overlapping disturbances wander.
  const Eigen::Vector2d dev = r - recent_mean_;
  recent_mean_ += 0.05 * dev;
  recent_var_ += 0.05 * (dev.squaredNorm() - recent_var_);
  if (time_s - ref_.time_s >= cfg_.persist_s) {
    const double steady = 3.0 * std::sqrt(2.0) * m.noise_sd;
    if (recent_var_ <= steady * steady) {
      reset();
      return Verdict::kMagnetizationChange;
    }
  }
  return Verdict::kDisturbed;
}

}  // namespace nav::fusion
