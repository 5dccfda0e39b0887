#include "nav/fusion/compass_calibration.hpp"

namespace nav::fusion {

void CompassCalibration::startLearning() {
  state_ = CompassCalibrationState::kLearning;
  first_reject_s_.reset();
}

void CompassCalibration::restoreCalibrated() {
  startLearning();
  state_ = CompassCalibrationState::kCalibrated;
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
