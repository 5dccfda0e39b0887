#include "nav/fusion/measurement_status.hpp"

#include "nav/fusion/compass_calibration.hpp"

namespace nav::fusion {

const char* compassStatusName(MeasurementStatus s) {
  switch (s) {
    case MeasurementStatus::kFused:
    case MeasurementStatus::kInitialized:
      return "fused";
    case MeasurementStatus::kCalibrationOnly:
      return "calibration";
    case MeasurementStatus::kRejectedGate:
      return "gated";
    case MeasurementStatus::kRejectedMagnitude:
      return "magnitude";
    case MeasurementStatus::kRejectedDisturbance:
      return "disturbed";
    case MeasurementStatus::kHeldUnobservable:
      return "held";
    case MeasurementStatus::kRejectedInvalid:
      return "invalid";
    case MeasurementStatus::kNotInitialized:
    case MeasurementStatus::kRejectedInconsistent:
      break;
  }
  return "ignored";
}

const char* gpsStatusName(MeasurementStatus s) {
  switch (s) {
    case MeasurementStatus::kFused:
      return "fused";
    case MeasurementStatus::kInitialized:
      return "started";
    case MeasurementStatus::kRejectedGate:
    case MeasurementStatus::kRejectedMagnitude:
    case MeasurementStatus::kRejectedDisturbance:
      return "rejected";
    case MeasurementStatus::kRejectedInconsistent:
      return "inconsistent";
    case MeasurementStatus::kRejectedInvalid:
      return "invalid";
    case MeasurementStatus::kCalibrationOnly:
    case MeasurementStatus::kHeldUnobservable:
    case MeasurementStatus::kNotInitialized:
      break;
  }
  return "ignored";
}

const char* measurementStatusName(MeasurementStatus s) {
  switch (s) {
    case MeasurementStatus::kFused:
      return "fused";
    case MeasurementStatus::kCalibrationOnly:
      return "calibration";
    case MeasurementStatus::kInitialized:
      return "started";
    case MeasurementStatus::kRejectedGate:
      return "gated";
    case MeasurementStatus::kRejectedMagnitude:
      return "magnitude";
    case MeasurementStatus::kRejectedDisturbance:
      return "disturbed";
    case MeasurementStatus::kHeldUnobservable:
      return "held";
    case MeasurementStatus::kRejectedInvalid:
      return "invalid";
    case MeasurementStatus::kRejectedInconsistent:
      return "inconsistent";
    case MeasurementStatus::kNotInitialized:
      break;
  }
  return "none";
}

const char* compassStateName(CompassCalibrationState s) {
  switch (s) {
    case CompassCalibrationState::kLearning:
      return "learning";
    case CompassCalibrationState::kCalibrated:
      return "calibrated";
    case CompassCalibrationState::kUnseen:
      break;
  }
  return "unseen";
}

}  // namespace nav::fusion
