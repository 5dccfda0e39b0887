#include "nav/fusion/models/zero_rate_model.hpp"

namespace nav::fusion::models {

double zeroRatePrediction(const NavVector& x) { return x(kGyroBias); }

NavJacobian<1> zeroRateJacobian() {
  NavJacobian<1> H = NavJacobian<1>::Zero();
  H(0, kGyroBias) = 1.0;
  return H;
}

Measurement<1> zeroRateMeasurement(const NavVector& x, double mean_rate_rad_s, double sd_rad_s) {
  Measurement<1> m;
  m.innovation(0) = mean_rate_rad_s - zeroRatePrediction(x);
  m.H = zeroRateJacobian();
  m.R(0, 0) = sd_rad_s * sd_rad_s;
  return m;
}

}  // namespace nav::fusion::models
