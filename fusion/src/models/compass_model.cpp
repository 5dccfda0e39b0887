#include "nav/fusion/models/compass_model.hpp"

#include <algorithm>
#include <cmath>

namespace nav::fusion::models {

Eigen::Vector2d compassPrediction(const NavVector& x, double declination_rad) {
  const double psi_m = x(kTheta) - declination_rad;
  // eqs. 18-19
  return {x(kMagAmpX) * std::cos(psi_m) + x(kMagOffX), x(kMagAmpY) * std::sin(psi_m) + x(kMagOffY)};
}

NavJacobian<2> compassJacobian(const NavVector& x, double declination_rad) {
  const double psi_m = x(kTheta) - declination_rad;
  const double c = std::cos(psi_m), s = std::sin(psi_m);
  NavJacobian<2> H = NavJacobian<2>::Zero();
  H(0, kTheta) = -x(kMagAmpX) * s;
  H(0, kMagOffX) = 1.0;
  H(0, kMagAmpX) = c;
  H(1, kTheta) = x(kMagAmpY) * c;
  H(1, kMagOffY) = 1.0;
  H(1, kMagAmpY) = s;
  return H;
}

Measurement<2> compassMeasurement(const NavVector& x, const Eigen::Vector2d& reading,
                                  double declination_rad, double noise_sd) {
  Measurement<2> m;
  m.innovation = reading - compassPrediction(x, declination_rad);
  m.H = compassJacobian(x, declination_rad);
  m.R = Eigen::Matrix2d::Identity() * (noise_sd * noise_sd);
  return m;
}

double compassMagneticHeading(const NavVector& x, const Eigen::Vector2d& reading) {
  // eq. 3 with the calibration removed: cos psi = (Vx - mx) / (rx Hi), sin psi = (Vy - my) / (ry Hi).
  return std::atan2((reading.y() - x(kMagOffY)) / x(kMagAmpY),
                    (reading.x() - x(kMagOffX)) / x(kMagAmpX));
}

double compassNormalisedRadius(const NavVector& x, const Eigen::Vector2d& reading) {
  const double u = (reading.x() - x(kMagOffX)) / x(kMagAmpX);
  const double v = (reading.y() - x(kMagOffY)) / x(kMagAmpY);
  return std::hypot(u, v);
}

Eigen::Vector2d compassChangeOverTurn(const NavVector& x, double declination_rad, double turn_rad) {
  NavVector before = x;
  before(kTheta) = x(kTheta) - turn_rad;
  return compassPrediction(x, declination_rad) - compassPrediction(before, declination_rad);
}

double compassAmplitude(const NavVector& x) {
  return std::max(0.5 * (std::abs(x(kMagAmpX)) + std::abs(x(kMagAmpY))), 1e-9);
}

}  // namespace nav::fusion::models
