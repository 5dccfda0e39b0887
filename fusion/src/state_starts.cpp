// How states start (state_starts.hpp).
#include "nav/fusion/state_starts.hpp"

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

StateStart headingStart(double theta_rad, double var_rad2) {
  return StateStart::of<1>({kTheta}, Eigen::Matrix<double, 1, 1>(wrapPi(theta_rad)),
                           Eigen::Matrix<double, 1, 1>(var_rad2))
      .activating(true, false, false);
}

StateStart headingFromCourse(const NavFilter& filter, double course_rad, double var_rad2) {
  const double vd = filter.covariance()(kCourseOffset, kCourseOffset);
  StateStart s = headingStart(course_rad, var_rad2 + vd);
  StateStart::Vector with_heading = StateStart::Vector::Zero();
  with_heading(0) = -vd;
  s.addContext(kCourseOffset, with_heading, vd);
  return s;
}

StateStart positionStart(double east_m, double north_m, double sd_m, double gps_bias_var_m2) {
  const double c = gps_bias_var_m2;
  const Eigen::Vector4d v(east_m, north_m, 0.0, 0.0);
  const Eigen::Matrix4d P = Eigen::Vector4d(sd_m * sd_m, sd_m * sd_m, c, c).asDiagonal();
  return StateStart::of<4>({kEast, kNorth, kGpsBiasEast, kGpsBiasNorth}, v, P)
      .activating(false, true, false);
}

StateStart positionFromFix(const EastNorth& fix, double white_var_m2, double gps_bias_var_m2) {
  const double c = gps_bias_var_m2;
  StateStart s = positionStart(fix.east_m, fix.north_m, std::sqrt(white_var_m2 + c), c);
  s.covariance(0, 2) = s.covariance(2, 0) = -c;
  s.covariance(1, 3) = s.covariance(3, 1) = -c;
  return s;
}

StateStart alignmentStart(const NavFilter& filter, const AlignmentSolution& sol) {
  const double c = filter.gpsBiasVariance();
  const double vd = filter.covariance()(kCourseOffset, kCourseOffset);
  const double bias = filter.state()(kGyroBias) + sol.bias_correction_rad_s;
  Eigen::Matrix<double, 7, 7> P = Eigen::Matrix<double, 7, 7>::Zero();
  P.topLeftCorner<4, 4>() = sol.covariance;  // theta, b, east, north
  P(0, 0) += vd;
  P(0, 6) = P(6, 0) = -vd;
  P(6, 6) = vd;
  P(2, 2) += c;
  P(3, 3) += c;
  P(4, 4) = P(5, 5) = c;
  P(2, 4) = P(4, 2) = P(3, 5) = P(5, 3) = -c;
  Eigen::Matrix<double, 7, 1> v;
  v << sol.heading_rad, bias, sol.position.east_m, sol.position.north_m, 0.0, 0.0, 0.0;
  return StateStart::of<7>(
             {kTheta, kGyroBias, kEast, kNorth, kGpsBiasEast, kGpsBiasNorth, kCourseOffset}, v, P)
      .activating(true, true, false);
}

StateStart compassCalibrationStart(const Eigen::Vector4d& cal, const Eigen::Matrix4d& cov) {
  return StateStart::of<4>({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY}, cal, cov)
      .activating(false, false, true);
}

StateStart compassCalibrationReopened(const NavFilter& filter, double offset_sd, double amp_sd) {
  const NavVector& x = filter.state();
  const Eigen::Vector4d cal(x(kMagOffX), x(kMagOffY), x(kMagAmpX), x(kMagAmpY));
  const Eigen::Matrix4d P = Eigen::Vector4d(offset_sd * offset_sd, offset_sd * offset_sd,
                                            amp_sd * amp_sd, amp_sd * amp_sd)
                                .asDiagonal();
  StateStart s = compassCalibrationStart(cal, P);
  s.activates_compass = filter.compassActive();  // reopening does not make the states live
  return s;
}

}  // namespace nav::fusion
