// The engine's clock (gyro_clock.hpp).
#include "nav/fusion/gyro_clock.hpp"

#include <cmath>

namespace nav::fusion {

ClockStep GyroClock::moveTo(double time_s, ClockStep::Kind kind, double dt) {
  ClockStep s;
  s.kind = kind;
  s.dt_s = dt;
  s.previous_s = now_s_.value_or(time_s);
  now_s_ = time_s;
  return s;
}

ClockStep GyroClock::gyro(double time_s) {
  if (now_s_ && time_s < *now_s_ && time_s >= *now_s_ - cfg_.max_disorder_s) {
    return {ClockStep::Kind::kOutOfOrder, 0.0, *now_s_};
  }
  const double dt = now_s_ ? time_s - *now_s_ : 0.0;
  if (isJump(dt)) return moveTo(time_s, ClockStep::Kind::kJump, dt);
  bridging_ = false;
  if (dt > 0.0 && dt <= max_gyro_step_s_) {
    gyro_interval_s_ = gyro_interval_s_ > 0.0 ? 0.9 * gyro_interval_s_ + 0.1 * dt : dt;
  }
  return moveTo(time_s, ClockStep::Kind::kStep, dt);
}

ClockStep GyroClock::bridge(double time_s) {
  if (!now_s_ || !std::isfinite(time_s)) return {ClockStep::Kind::kInvalid, 0.0, 0.0};
  const double dt = time_s - *now_s_;
  if (dt <= 0.0) return {ClockStep::Kind::kNone, 0.0, *now_s_};
  if (dt > cfg_.max_time_jump_s) {
    // The clock jumped (during the gap too): nothing is integrated over it, as for the gyro.
    if (!bridging_) return {ClockStep::Kind::kNone, 0.0, *now_s_};
    return moveTo(time_s, ClockStep::Kind::kJump, dt);
  }
  if (!bridging_) {
    // A slower sensor between two gyro samples, or a gap the clock treats as a jump.
    const double late_after_s = gyro_interval_s_ > 0.0 ? 1.5 * gyro_interval_s_ : max_gyro_step_s_;
    if (dt < late_after_s) return {ClockStep::Kind::kNone, 0.0, *now_s_};
    bridging_ = true;
    ++gaps_bridged_;
  }
  return moveTo(time_s, ClockStep::Kind::kStep, dt);
}

ClockStep GyroClock::withoutGyro(double time_s) {
  if (!std::isfinite(time_s)) return {ClockStep::Kind::kInvalid, 0.0, 0.0};
  if (!now_s_) return moveTo(time_s, ClockStep::Kind::kNone, 0.0);
  const double dt = time_s - *now_s_;
  if (dt < 0.0 && dt >= -cfg_.max_disorder_s) return {ClockStep::Kind::kOutOfOrder, 0.0, *now_s_};
  if (dt == 0.0) return {ClockStep::Kind::kNone, 0.0, *now_s_};
  return moveTo(time_s, isJump(dt) ? ClockStep::Kind::kJump : ClockStep::Kind::kStep, dt);
}

}  // namespace nav::fusion
