#include "nav/fusion/models/gps_speed_model.hpp"

namespace nav::fusion::models {

double gpsSpeedPrediction(const NavVector& x, double measured_speed_mps) {
  return x(kOdoScale) * measured_speed_mps;
}

NavJacobian<1> gpsSpeedJacobian(double measured_speed_mps) {
  NavJacobian<1> H = NavJacobian<1>::Zero();
  H(0, kOdoScale) = measured_speed_mps;
  return H;
}

Measurement<1> gpsSpeedMeasurement(const NavVector& x, double gps_speed_mps,
                                   double measured_speed_mps, double sd_mps) {
  Measurement<1> m;
  m.innovation(0) = gps_speed_mps - gpsSpeedPrediction(x, measured_speed_mps);
  m.H = gpsSpeedJacobian(measured_speed_mps);
  m.R(0, 0) = sd_mps * sd_mps;
  return m;
}

}  // namespace nav::fusion::models
