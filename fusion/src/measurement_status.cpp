#include "nav/fusion/measurement_status.hpp"

#include "nav/fusion/compass_calibration.hpp"

namespace nav::fusion {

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

const char* compassStatusName(MeasurementStatus s) {
  switch (s) {
    case MeasurementStatus::kInitialized:
      return "fused";  // a reading that started the heading steered it
    case MeasurementStatus::kNotInitialized:
    case MeasurementStatus::kRejectedInconsistent:
      return "ignored";
    default:
      return measurementStatusName(s);
  }
}

const char* gpsStatusName(MeasurementStatus s) {
  switch (s) {
    case MeasurementStatus::kRejectedGate:
    case MeasurementStatus::kRejectedMagnitude:
    case MeasurementStatus::kRejectedDisturbance:
      return "rejected";
    case MeasurementStatus::kCalibrationOnly:
    case MeasurementStatus::kHeldUnobservable:
    case MeasurementStatus::kNotInitialized:
      return "ignored";
    default:
      return measurementStatusName(s);
  }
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
