#include "nav/fusion/models/across_road_model.hpp"

#include <cmath>

namespace nav::fusion::models {

double acrossRoadPrediction(const NavVector& x, const EastNorth& on_road, double bearing_rad) {
  return std::cos(bearing_rad) * (x(kEast) - on_road.east_m) -
         std::sin(bearing_rad) * (x(kNorth) - on_road.north_m);
}

NavJacobian<1> acrossRoadJacobian(double bearing_rad) {
  NavJacobian<1> H = NavJacobian<1>::Zero();
  H(0, kEast) = std::cos(bearing_rad);
  H(0, kNorth) = -std::sin(bearing_rad);
  return H;
}

Measurement<1> acrossRoadMeasurement(const NavVector& x, const EastNorth& on_road,
                                     double bearing_rad, double sd_m) {
  Measurement<1> m;
  m.innovation(0) = 0.0 - acrossRoadPrediction(x, on_road, bearing_rad);
  m.H = acrossRoadJacobian(bearing_rad);
  m.R(0, 0) = sd_m * sd_m;
  return m;
}

}  // namespace nav::fusion::models
