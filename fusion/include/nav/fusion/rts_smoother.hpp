#pragma once
/// @file rts_smoother.hpp
/// A Rauch-Tung-Striebel smoother for replays (`navigator run --smooth`): it records the
/// forward filter's predicted and filtered states at every gyro step, then runs backwards:
///   C_k = P_k|k F_k+1^T P_k+1|k^-1,
///   x_k|N = x_k|k + C_k (x_k+1|N - x_k+1|k),  P_k|N = P_k|k + C_k (P_k+1|N - P_k+1|k) C_k^T.
/// A chain break (a time jump, a re-centred frame) starts a new segment. Before the heading was
/// known (a car aligning from the GPS motion) the smoothed heading and position are carried
/// back from the first step that knew them by dead reckoning backwards with the smoothed gyro
/// bias and scale, so the whole drive gets a heading.
///
/// Offline only: it keeps about 1.9 kB per gyro step (70 MB per hour at 10 Hz) and allocates.

#include <array>
#include <cstddef>
#include <vector>

#include "nav/fusion/step_recorder.hpp"

namespace nav::fusion {

/// A smoothed state at one gyro step.
struct SmoothedState {
  NavVector x = NavVector::Zero();
  double heading_sd_rad = 0.0;
  double position_sd_m = 0.0;
  bool heading_known = false;
  bool position_known = false;
};

class RtsSmoother final : public StepRecorder {
 public:
  /// `process`: the forward filter's process model (for the noise carried back).
  explicit RtsSmoother(const ProcessConfig& process) : process_(process) {}
  void beforePredict(const NavFilter& filter) override;
  void afterPredict(double time_s, const MotionStep& step, const NavFilter& filter) override;
  void chainBreak() override { break_pending_ = true; }
  /// Closes the last step with the filter's final state.
  void finish(const NavFilter& filter) { beforePredict(filter); }
  /// Steps recorded so far.
  std::size_t steps() const { return nodes_.size(); }
  /// The backward pass: one smoothed state per recorded step.
  std::vector<SmoothedState> smooth() const;

 private:
  static constexpr int kPacked = kNavStateSize * (kNavStateSize + 1) / 2;
  using Packed = std::array<double, kPacked>;
  static Packed pack(const NavMatrix& P);
  static NavMatrix unpack(const Packed& p);
  struct Node {
    double time_s = 0.0;
    MotionStep step;
    NavVector x_pred, x_filt;
    Packed P_pred{}, P_filt{};
    SparseTransition F;
    bool chain_start = true;
    bool heading_known = false;
    bool position_known = false;
    bool closed = false;
  };
  /// One backward RTS step from node k+1's smoothed state to node k's.
  void backwardStep(std::size_t k, NavVector& xs, NavMatrix& Ps) const;
  /// Dead reckoning backwards over nodes [first, k0) from node k0's smoothed state.
  void carryBack(std::size_t first, std::size_t k0, std::vector<SmoothedState>& out) const;
  ProcessConfig process_;
  std::vector<Node> nodes_;
  bool break_pending_ = true;
};

}  // namespace nav::fusion
