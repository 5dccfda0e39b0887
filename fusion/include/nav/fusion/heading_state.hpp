#pragma once
/// @file heading_state.hpp
/// State vector of the heading EKF (Hoshino et al., section 3.7, eq. 17) with named indices.

#include <Eigen/Core>

namespace nav::fusion {

/// Indices into the heading filter's state. The first six are the paper's
/// [theta, b, mx, my, rx*Hi, ry*Hi]; the seventh is the optional gyro scale error,
/// the eighth the bias drift rate (eq. 6 becomes b(n+1) = b(n) + T db(n)).
enum HeadingIndex : int {
  kTheta = 0,      ///< true heading, rad, clockwise from north
  kGyroBias = 1,   ///< gyro bias b, rad/s (eq. 6)
  kMagOffX = 2,    ///< body magnetization mx, compass units (eq. 8)
  kMagOffY = 3,    ///< body magnetization my (eq. 9)
  kMagAmpX = 4,    ///< rx * Hi, ellipse semi-axis along x (eq. 10; only the product is observable)
  kMagAmpY = 5,    ///< ry * Hi (eq. 11)
  kGyroScale = 6,  ///< scale error e of eq. 4: true rate = (measured - b) * (1 + e)
  kGyroBiasRate = 7,  ///< drift rate of b, rad/s^2 (temperature drift; extends eq. 6)
  kHeadingStateSize = 8
};

using HeadingVector = Eigen::Matrix<double, kHeadingStateSize, 1>;
using HeadingMatrix = Eigen::Matrix<double, kHeadingStateSize, kHeadingStateSize>;

}  // namespace nav::fusion
