#include "nav/fusion/models/road_tangent_model.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion::models {

double roadTangentPrediction(const NavVector& x, const RoadTangent& road) {
  const double along_m = std::sin(road.bearing_rad) * (x(kEast) - road.on_road.east_m) +
                         std::cos(road.bearing_rad) * (x(kNorth) - road.on_road.north_m);
  const double bearing_here = road.bearing_rad + road.curvature_rad_per_m * along_m;
  return wrapPi(x(kTheta) + x(kCourseOffset) - bearing_here);
}

NavJacobian<1> roadTangentJacobian(const RoadTangent& road) {
  NavJacobian<1> H = NavJacobian<1>::Zero();
  H(0, kTheta) = 1.0;
  H(0, kCourseOffset) = 1.0;
  H(0, kEast) = -road.curvature_rad_per_m * std::sin(road.bearing_rad);
  H(0, kNorth) = -road.curvature_rad_per_m * std::cos(road.bearing_rad);
  return H;
}

Measurement<1> roadTangentMeasurement(const NavVector& x, const RoadTangent& road, double sd_rad) {
  Measurement<1> m;
  m.innovation(0) = wrapPi(0.0 - roadTangentPrediction(x, road));
  m.H = roadTangentJacobian(road);
  m.R(0, 0) = sd_rad * sd_rad;
  return m;
}

}  // namespace nav::fusion::models
