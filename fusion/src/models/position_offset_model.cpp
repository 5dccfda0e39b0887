#include "nav/fusion/models/position_offset_model.hpp"

namespace nav::fusion::models {

Eigen::Vector2d positionPrediction(const NavVector& x) { return {x(kEast), x(kNorth)}; }

NavJacobian<2> positionJacobian() {
  NavJacobian<2> H = NavJacobian<2>::Zero();
  H(0, kEast) = 1.0;
  H(1, kNorth) = 1.0;
  return H;
}

Measurement<2> positionOffsetMeasurement(const Eigen::Vector2d& correction, double sd_m) {
  Measurement<2> m;
  m.innovation = correction;  // (estimate + correction) - estimate
  m.H = positionJacobian();
  m.R = Eigen::Matrix2d::Identity() * (sd_m * sd_m);
  return m;
}

}  // namespace nav::fusion::models
