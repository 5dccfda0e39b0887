#pragma once
/// @file aid_decision.hpp
/// The one contract between an aid and the engine, after PX4 EKF2's aid sources. An aid reads
/// the filter (never changes it) and returns an AidDecision:
///  - refuse, with the reason (MeasurementStatus);
///  - start states: their values and covariance (StateStart);
///  - fuse a proposal (its measurement, gate and the states it may move);
///  - widen states (Widening), then offer the same proposal again.
/// Engine::apply is the one place that turns a decision into a change of the filter, and it
/// keeps the aid's AidStatus: the last innovation, its variance, the test ratio, fused or
/// refused and why, and when the aid last fused. After a fused or refused proposal the aid is
/// told the filter's verdict (its `afterUpdate`), which may return a follow-up decision: a
/// restart (start states) or a widening.
///
/// Real-time rules: fixed-size values, no allocation, no exceptions.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/nav_state.hpp"

namespace nav::fusion {

/// States to start (or restart) with given values and covariance. The first `started` of
/// `index` start: their value is set and their covariance with every state not listed is
/// dropped. The rest of `index` (up to `count`) are context: they keep their value and their
/// correlations, only their covariance with the started states is set from `covariance`.
struct StateStart {
  static constexpr int kMaxStates = 7;
  using Vector = Eigen::Matrix<double, kMaxStates, 1>;
  using Matrix = Eigen::Matrix<double, kMaxStates, kMaxStates>;
  std::array<NavIndex, kMaxStates> index{};
  int started = 0;
  int count = 0;
  /// Only the first `count` entries (and count x count block) are read; the rest is left
  /// unset (a decision is built every step: no cost for what it does not use).
  Vector value;
  Matrix covariance;
  /// States that are live once started (ActiveStates): a start may also stop the compass
  /// calibration states (their covariance dropped).
  bool activates_heading = false;
  bool activates_position = false;
  bool activates_compass = false;

  /// `K` states started at `values` with covariance `cov`.
  template <int K>
  static StateStart of(const std::array<NavIndex, K>& idx,
                       const Eigen::Matrix<double, K, 1>& values,
                       const Eigen::Matrix<double, K, K>& cov) {
    static_assert(K <= kMaxStates);
    StateStart s;
    for (int a = 0; a < K; ++a) s.index[a] = idx[a];
    s.started = s.count = K;
    s.value.template head<K>() = values;
    s.covariance.template topLeftCorner<K, K>() = cov;
    return s;
  }
  /// Adds a context state (see above) whose covariance with the started ones is `cov_row`
  /// (in the order of `index`) and whose own variance is `var`.
  void addContext(NavIndex i, const Eigen::Matrix<double, kMaxStates, 1>& cov_row, double var) {
    index[count] = i;
    covariance.row(count) = cov_row.transpose();
    covariance.col(count) = cov_row;
    covariance(count, count) = var;
    ++count;
  }
  StateStart& activating(bool heading, bool position, bool compass) {
    activates_heading = heading;
    activates_position = position;
    activates_compass = compass;
    return *this;
  }
};

/// A widening of the filter's uncertainty, when an aid finds the filter overconfident.
struct Widening {
  enum class Kind : std::uint8_t {
    kState,        ///< `var` added to one state's variance
    kBiasHistory,  ///< the gyro bias wrong by sqrt(var) over `span_s` (NavFilter::widenBiasHistory)
  };
  Kind kind = Kind::kState;
  NavIndex state = kTheta;
  double var = 0.0;
  double span_s = 0.0;
};

enum class AidAction : std::uint8_t {
  kNone,    ///< nothing to do (no measurement this time, or nothing follows a verdict)
  kRefuse,  ///< refused before the filter saw it; `status` says why
  kStart,   ///< start `start`'s states
  kFuse,    ///< apply `proposal`
  kWiden,   ///< apply `widening`, then `proposal` again
};

/// What an aid decided about one measurement (see the file's comment).
template <int M>
struct AidDecision {
  AidAction action = AidAction::kNone;
  /// The measurement's fate as TRACK.csv tells it: the reason of a refusal, kInitialized for a
  /// start, kFused for a proposal (the filter's verdict replaces it).
  MeasurementStatus status = MeasurementStatus::kRejectedInvalid;
  std::optional<Proposal<M>> proposal;  ///< kFuse, kWiden
  /// kStart: the states to start, kept by the aid that decided (it outlives the decision,
  /// which the engine applies at once): a decision is built every step and stays small.
  const StateStart* start = nullptr;
  Widening widening;  ///< kWiden

  /// Nothing for the filter, nothing to record.
  static AidDecision none() {
    AidDecision d;
    d.status = MeasurementStatus::kNotInitialized;
    return d;
  }
  /// Nothing for the filter, but the aid decided the measurement's fate itself (`status`): a
  /// compass reading kept for the learning fit, say.
  static AidDecision handled(MeasurementStatus status) {
    AidDecision d;
    d.status = status;
    return d;
  }
  static AidDecision refuse(MeasurementStatus why) {
    AidDecision d;
    d.action = AidAction::kRefuse;
    d.status = why;
    return d;
  }
  static AidDecision fuse(const Proposal<M>& p) {
    AidDecision d;
    d.action = AidAction::kFuse;
    d.status = MeasurementStatus::kFused;
    d.proposal = p;
    return d;
  }
  /// `s` must outlive the decision (an aid's member).
  static AidDecision startStates(const StateStart& s) {
    AidDecision d;
    d.action = AidAction::kStart;
    d.status = MeasurementStatus::kInitialized;
    d.start = &s;
    return d;
  }
  static AidDecision widen(const Widening& w, const Proposal<M>& again) {
    AidDecision d;
    d.action = AidAction::kWiden;
    d.status = MeasurementStatus::kFused;
    d.widening = w;
    d.proposal = again;
    return d;
  }
};

/// The status every aid keeps, the same for all (PX4's estimator_aid_source): what became of
/// its last measurement and how often it fused, was refused, started states or widened them.
struct AidStatus {
  static constexpr int kMaxDim = 3;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  /// Components of the last proposal's innovation y = z - h(x) (first `dim`; NaN beyond).
  std::array<double, kMaxDim> innovation{kNaN, kNaN, kNaN};
  /// The diagonal of its innovation covariance S = H P H^T + R.
  std::array<double, kMaxDim> innovation_variance{kNaN, kNaN, kNaN};
  int dim = 0;
  /// Normalised innovation squared over the gate (y^T S^-1 y / gate): above 1, refused by the
  /// gate; NaN without a gate or a proposal.
  double test_ratio = kNaN;
  bool fused = false;  ///< the last decision fused a measurement
  /// The last decision's outcome (kNotInitialized before any).
  MeasurementStatus last = MeasurementStatus::kNotInitialized;
  double time_last_decision_s = kNaN;
  double time_last_fused_s = kNaN;  ///< NaN until it fused
  std::size_t fused_count = 0, refused_count = 0, started_count = 0, widened_count = 0;

  /// A proposal the filter has seen (the verdict `r`).
  template <int M>
  void noteUpdate(double time_s, const Proposal<M>& p, const UpdateResult& r) {
    dim = M < kMaxDim ? M : kMaxDim;
    for (int i = 0; i < kMaxDim; ++i) {
      innovation[i] = i < M ? p.measurement.innovation(i) : kNaN;
      innovation_variance[i] = i < M ? r.innovation_variance[i] : kNaN;
    }
    test_ratio = p.gate_chi2 < kNoGate ? r.nis / p.gate_chi2 : kNaN;
    noteOutcome(time_s, statusOf(r));
  }
  /// Refused before the filter saw it, or decided by the aid itself.
  void noteDecided(double time_s, MeasurementStatus s) { noteOutcome(time_s, s); }
  void noteStarted(double time_s) { noteOutcome(time_s, MeasurementStatus::kInitialized); }
  void noteWidened() { ++widened_count; }
  /// The aid's own verdict on the last measurement, where it differs from the filter's (a
  /// compass reading fused into the calibration only, a fix that restarted the position): the
  /// last outcome and its count replaced.
  void relabel(MeasurementStatus s);

 private:
  void noteOutcome(double time_s, MeasurementStatus s);
  void count(MeasurementStatus s, bool up);
  double fused_before_last_s_ = kNaN;  ///< time_last_fused_s before the last outcome
};

}  // namespace nav::fusion
