#pragma once
/// @file gyro_clock.hpp
/// The engine's clock: the gyro's timestamps (or, without a gyro, the other sensors'). It
/// decides what an instant is to the filter: a step to integrate over, a sample out of order to
/// skip, or a time jump (a gap over TimeConfig::max_time_jump_s, or a step back further than
/// max_disorder_s) over which nothing is integrated; and, while the gyro is silent, when the
/// other sensors' instants bridge its gap (Engine::bridgeGyroGap). The engine acts on what it
/// says; the clock changes no estimate.
///
/// Real-time rules: O(1), no allocation, no exceptions.

#include <cstdint>
#include <optional>

#include "nav/fusion/engine_config.hpp"

namespace nav::fusion {

/// What the clock made of an instant.
struct ClockStep {
  enum class Kind : std::uint8_t {
    kNone,        ///< nothing to integrate (not a gap to bridge; the same instant; the first)
    kInvalid,     ///< the time is not a number: nothing done
    kOutOfOrder,  ///< older than the clock by up to max_disorder_s: skip the sample
    kJump,        ///< a time jump: nothing is integrated over it
    kStep,        ///< integrate over dt_s
  };
  Kind kind = Kind::kNone;
  double dt_s = 0.0;
  double previous_s = 0.0;  ///< the clock before this instant
};

class GyroClock {
 public:
  GyroClock(const TimeConfig& time, double max_gyro_step_s)
      : cfg_(time), max_gyro_step_s_(max_gyro_step_s) {}

  /// A gyro sample at `time_s`: out of order, a jump, or a step (the clock moves to it; a
  /// bridged gap ends).
  ClockStep gyro(double time_s);
  /// Another sensor's instant while the gyro may be silent: a step once no gyro sample has come
  /// for 1.5 of its usual intervals (a gap begins, counted by gapsBridged()), a jump during a
  /// bridged gap, else nothing (a slower sensor between two gyro samples).
  ClockStep bridge(double time_s);
  /// An instant of an input without any gyro: the first sets the clock (kNone), an earlier
  /// one within max_disorder_s is out of order, the same one is kNone, else a jump or a step.
  ClockStep withoutGyro(double time_s);

  /// The clock, once an instant has set it.
  const std::optional<double>& now() const { return now_s_; }
  /// A sample at `time_s` older than the clock by more than `max_age_s`.
  bool stale(double time_s, double max_age_s) const {
    return now_s_ && time_s < *now_s_ - max_age_s;
  }
  /// The gyro is silent and the other sensors' instants step the filter.
  bool bridging() const { return bridging_; }
  std::size_t gapsBridged() const { return gaps_bridged_; }

 private:
  /// A jump over `dt`, or nothing when it is none.
  bool isJump(double dt) const { return dt > cfg_.max_time_jump_s || dt < 0.0; }
  ClockStep moveTo(double time_s, ClockStep::Kind kind, double dt);

  TimeConfig cfg_;
  double max_gyro_step_s_;
  std::optional<double> now_s_;
  bool bridging_ = false;
  double gyro_interval_s_ = 0.0;  ///< the gyro's usual sample interval (a running mean)
  std::size_t gaps_bridged_ = 0;
};

}  // namespace nav::fusion
