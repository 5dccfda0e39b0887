#include "nav/fusion/compass_calibration.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

int compassSector(double psi_m_rad) {
  return static_cast<int>(std::floor(wrapTwoPi(psi_m_rad) / (kPi / 6.0))) % 12;
}

void CompassCalibration::startLearning() {
  state_ = CompassCalibrationState::kLearning;
  sectors_.fill(false);
  sectors_seen_ = 0;
  kept_.fill({});
  kept_count_ = 0;
  next_slot_.fill(0);
  first_reject_s_.reset();
}

void CompassCalibration::restoreCalibrated() {
  startLearning();
  state_ = CompassCalibrationState::kCalibrated;
}

void CompassCalibration::noteFused(double time_s, double psi_m_rad, const Eigen::Vector2d& reading,
                                   double raw_rotation_rad, double elapsed_s) {
  if (state_ != CompassCalibrationState::kLearning) return;
  const int s = compassSector(psi_m_rad);
  if (!sectors_[s]) {
    sectors_[s] = true;
    ++sectors_seen_;
  }
  // Slots of sector s: s * kKeptPerSector ... +kKeptPerSector-1, filled round robin.
  const std::size_t slot = static_cast<std::size_t>(s * kKeptPerSector + next_slot_[s]);
  next_slot_[s] = (next_slot_[s] + 1) % kKeptPerSector;
  if (!kept_[slot].used) ++kept_count_;
  kept_[slot] = {time_s, reading, raw_rotation_rad, elapsed_s, s, true};
}

void CompassCalibration::dropKept(const std::array<bool, kSectors * kKeptPerSector>& drop) {
  std::array<int, kSectors> left{};
  kept_count_ = 0;
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    if (drop[i]) kept_[i] = {};
    if (kept_[i].used) {
      ++left[kept_[i].sector];
      ++kept_count_;
    }
  }
  sectors_seen_ = 0;
  for (int s = 0; s < kSectors; ++s) {
    sectors_[s] = sectors_[s] && left[s] > 0;
    if (sectors_[s]) ++sectors_seen_;
  }
}

void CompassCalibration::complete(double time_s) {
  state_ = CompassCalibrationState::kCalibrated;
  if (!calibrated_at_s_) calibrated_at_s_ = time_s;
}

bool CompassCalibration::noteRejected(double time_s) {
  if (!first_reject_s_) {
    first_reject_s_ = time_s;
    return false;
  }
  if (time_s - *first_reject_s_ <= cfg_.recalibrate_after_s) return false;
  first_reject_s_.reset();
  return true;
}

bool CompassCalibration::relearnTooSoon(double time_s) const {
  return last_relearn_s_ && time_s - *last_relearn_s_ < cfg_.relearn_min_interval_s;
}

void CompassCalibration::forgetTimers() {
  first_reject_s_.reset();
  last_relearn_s_.reset();
}

}  // namespace nav::fusion
