#pragma once
/// @file measurement_status.hpp
/// What became of a measurement offered to the engine, and a proposed measurement: what an aid
/// asks the filter to fuse (the model's linearisation, the gate, the states it may move).

#include <cstddef>
#include <cstdint>

#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion {

enum class MeasurementStatus : std::uint8_t {
  kFused,                 ///< used to correct the state
  kCalibrationOnly,       ///< compass: used for calibration states only (heading from elsewhere)
  kInitialized,           ///< started (or restarted) a state from this measurement
  kRejectedGate,          ///< innovation outside the chi-square gate
  kRejectedMagnitude,     ///< compass field magnitude off the estimated ellipse
  kRejectedDisturbance,   ///< compass inside a detected magnetic disturbance
  kHeldUnobservable,      ///< compass before calibration, the car has not turned since the last
  kRejectedInvalid,       ///< NaN, out of range, or not applicable (too slow for a course)
  kNotInitialized,        ///< the state it measures is not started yet: ignored
  kRejectedInconsistent,  ///< GPS: refused by the consensus of the fixes (fix_consensus.hpp)
};

/// TRACK.csv's word for a compass reading's fate: `fused`, `calibration` (calibration states
/// only), `gated` (innovation gate), `magnitude` (field strength off the ellipse), `disturbed`,
/// `held` (unobservable), `invalid`, `ignored` (its state not started).
const char* compassStatusName(MeasurementStatus s);
/// TRACK.csv's word for a GPS fix's fate: `fused`, `started` (the position started from it),
/// `rejected` (innovation gate), `inconsistent` (refused by the consensus of the fixes: a jump),
/// `invalid`, `ignored`.
const char* gpsStatusName(MeasurementStatus s);

/// The one word of an aid's status record (--json's `aids`): `fused`, `calibration`,
/// `started`, `gated`, `magnitude`, `disturbed`, `held`, `invalid`, `inconsistent`, `none`.
const char* measurementStatusName(MeasurementStatus s);

/// A measurement an aid proposes; the engine applies it through NavFilter::apply.
template <int M>
struct Proposal {
  Measurement<M> measurement;
  double gate_chi2 = kNoGate;
  StateMask movable = StateMask::all();
};

/// What an aid keeps of its proposals: how many were fused and rejected, and the last
/// normalised innovation squared.
struct AidRecord {
  std::size_t fused = 0;
  std::size_t rejected = 0;
  double last_nis = 0.0;
  void note(const UpdateResult& r) {
    if (r.fused()) {
      ++fused;
    } else {
      ++rejected;
    }
    if (r.nis == r.nis) last_nis = r.nis;
  }
};

/// The status of a proposal after the filter has seen it.
inline MeasurementStatus statusOf(const UpdateResult& r) {
  if (r.fused()) return MeasurementStatus::kFused;
  return r.outcome == UpdateOutcome::kRejectedGate ? MeasurementStatus::kRejectedGate
                                                   : MeasurementStatus::kRejectedInvalid;
}

}  // namespace nav::fusion
