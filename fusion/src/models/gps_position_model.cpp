#include "nav/fusion/models/gps_position_model.hpp"

namespace nav::fusion::models {

Eigen::Vector2d gpsPositionPrediction(const NavVector& x) {
  return {x(kEast) + x(kGpsBiasEast), x(kNorth) + x(kGpsBiasNorth)};
}

NavJacobian<2> gpsPositionJacobian() {
  NavJacobian<2> H = NavJacobian<2>::Zero();
  H(0, kEast) = H(0, kGpsBiasEast) = 1.0;
  H(1, kNorth) = H(1, kGpsBiasNorth) = 1.0;
  return H;
}

Measurement<2> gpsPositionMeasurement(const NavVector& x, const EastNorth& fix,
                                      double white_sd_m) {
  Measurement<2> m;
  m.innovation = Eigen::Vector2d(fix.east_m, fix.north_m) - gpsPositionPrediction(x);
  m.H = gpsPositionJacobian();
  m.R = Eigen::Matrix2d::Identity() * (white_sd_m * white_sd_m);
  return m;
}

}  // namespace nav::fusion::models
