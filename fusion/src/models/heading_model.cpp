#include "nav/fusion/models/heading_model.hpp"

#include "nav/core/angles.hpp"

namespace nav::fusion::models {

double headingPrediction(const NavVector& x) { return x(kTheta); }

NavJacobian<1> headingJacobian() {
  NavJacobian<1> H = NavJacobian<1>::Zero();
  H(0, kTheta) = 1.0;
  return H;
}

Measurement<1> headingMeasurement(const NavVector& x, double heading_rad, double sd_rad) {
  Measurement<1> m;
  m.innovation(0) = wrapPi(heading_rad - headingPrediction(x));
  m.H = headingJacobian();
  m.R(0, 0) = sd_rad * sd_rad;
  return m;
}

double coursePrediction(const NavVector& x) { return x(kTheta) + x(kCourseOffset); }

NavJacobian<1> courseJacobian() {
  NavJacobian<1> H = NavJacobian<1>::Zero();
  H(0, kTheta) = 1.0;
  H(0, kCourseOffset) = 1.0;
  return H;
}

Measurement<1> courseMeasurement(const NavVector& x, double course_rad, double sd_rad) {
  Measurement<1> m;
  m.innovation(0) = wrapPi(course_rad - coursePrediction(x));
  m.H = courseJacobian();
  m.R(0, 0) = sd_rad * sd_rad;
  return m;
}

}  // namespace nav::fusion::models
