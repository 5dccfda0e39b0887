#pragma once
/// @file step_recorder.hpp
/// An observer of the engine's filter steps, for what looks back over a drive (the RTS smoother
/// of `run --smooth`). Live use has none; the engine calls it only when one is set.

#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

class StepRecorder {
 public:
  virtual ~StepRecorder() = default;
  /// Before a gyro step's prediction: the filter holds the last step's filtered state.
  virtual void beforePredict(const NavFilter& filter) = 0;
  /// After the prediction of the step at `time_s` over `step`.
  virtual void afterPredict(double time_s, const MotionStep& step, const NavFilter& filter) = 0;
  /// No prediction joins the next step to the last (a time jump, a re-centred frame).
  virtual void chainBreak() = 0;
};

}  // namespace nav::fusion
