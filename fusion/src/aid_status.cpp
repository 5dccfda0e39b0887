// The status record every aid keeps (aid_decision.hpp).
#include "nav/fusion/aid_decision.hpp"

namespace nav::fusion {
namespace {

bool fusedStatus(MeasurementStatus s) {
  return s == MeasurementStatus::kFused || s == MeasurementStatus::kCalibrationOnly;
}

void step(std::size_t& n, bool up) {
  if (up) {
    ++n;
  } else if (n > 0) {
    --n;
  }
}

}  // namespace

void AidStatus::count(MeasurementStatus s, bool up) {
  if (fusedStatus(s)) {
    step(fused_count, up);
  } else if (s == MeasurementStatus::kInitialized) {
    step(started_count, up);
  } else if (s != MeasurementStatus::kNotInitialized) {
    step(refused_count, up);
  }
}

void AidStatus::noteOutcome(double time_s, MeasurementStatus s) {
  fused_before_last_s_ = time_last_fused_s;
  last = s;
  fused = fusedStatus(s);
  time_last_decision_s = time_s;
  if (fused) time_last_fused_s = time_s;
  count(s, true);
}

void AidStatus::relabel(MeasurementStatus s) {
  if (s == last) return;
  count(last, false);
  count(s, true);
  last = s;
  fused = fusedStatus(s);
  time_last_fused_s = fused ? time_last_decision_s : fused_before_last_s_;
}

}  // namespace nav::fusion
