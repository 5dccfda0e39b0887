#pragma once
/// @file nav_state.hpp
/// The state of the one coupled navigation EKF: the paper's heading states (Hoshino et al.,
/// section 3.7, eq. 17), the gyro's scale error and bias drift, the dead-reckoning position and
/// odometer scale, and the GPS receiver's slowly varying position error. One filter over all of
/// them, so that a GPS fix corrects the heading, the gyro bias and scale and the odometer scale
/// through their correlation with the position.

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>

namespace nav::fusion {

/// Named indices into the state. Angles in radians, positions in metres in the engine's local
/// east/north frame, compass quantities in the compass's own unit.
enum NavIndex : int {
  kTheta = 0,         ///< theta: true heading, rad, clockwise from north (eq. 17)
  kGyroBias = 1,      ///< b: gyro bias, rad/s (eq. 6)
  kMagOffX = 2,       ///< mx: body magnetization along x (eq. 8)
  kMagOffY = 3,       ///< my: body magnetization along y (eq. 9)
  kMagAmpX = 4,       ///< rx*Hi: ellipse semi-axis along x (eq. 10; only the product is observable)
  kMagAmpY = 5,       ///< ry*Hi (eq. 11)
  kGyroScale = 6,     ///< e of eq. 4: Omega_o = (1 + e) Omega_i + b
  kGyroBiasRate = 7,  ///< db: drift rate of b, rad/s^2 (extends eq. 6: b(n+1) = b(n) + T db(n))
  kEast = 8,          ///< position east of the frame's origin, m
  kNorth = 9,         ///< position north of the frame's origin, m
  kOdoScale = 10,     ///< true distance / measured distance
  kGpsBiasEast = 11,  ///< time-correlated GPS position error east, m (first-order Gauss-Markov)
  kGpsBiasNorth = 12,
  /// delta: the car's course over ground minus its heading (slip, and the mounting of whatever
  /// defines "heading"), rad. A consider state: never estimated (its value stays 0), its
  /// uncertainty carried, so that a heading known only from the car's motion (GPS course, GPS
  /// positions, the road) is as uncertain as this offset makes it.
  kCourseOffset = 13,
  kNavStateSize = 14
};

using NavVector = Eigen::Matrix<double, kNavStateSize, 1>;
using NavMatrix = Eigen::Matrix<double, kNavStateSize, kNavStateSize>;
template <int M>
using NavJacobian = Eigen::Matrix<double, M, kNavStateSize>;

/// A set of states, as a bit mask over NavIndex: which states an update may move.
class StateMask {
 public:
  constexpr StateMask() = default;
  static constexpr StateMask all() { return StateMask((1u << kNavStateSize) - 1u); }
  static constexpr StateMask none() { return StateMask(0u); }
  static constexpr StateMask of(std::initializer_list<NavIndex> states) {
    std::uint32_t bits = 0;
    for (NavIndex i : states) bits |= 1u << i;
    return StateMask(bits);
  }
  /// The heading and gyro states (theta, b, e, db).
  static constexpr StateMask headingAndGyro() {
    return of({kTheta, kGyroBias, kGyroScale, kGyroBiasRate});
  }
  /// The consider states: never moved by an update.
  static constexpr StateMask consider() { return of({kCourseOffset}); }
  /// The compass calibration states (mx, my, rx Hi, ry Hi).
  static constexpr StateMask compassCalibration() {
    return of({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY});
  }
  constexpr bool contains(int i) const { return (bits_ >> i) & 1u; }
  constexpr StateMask without(StateMask other) const { return StateMask(bits_ & ~other.bits_); }
  constexpr StateMask with(StateMask other) const { return StateMask(bits_ | other.bits_); }
  constexpr bool isAll() const { return bits_ == all().bits_; }

 private:
  constexpr explicit StateMask(std::uint32_t bits) : bits_(bits) {}
  std::uint32_t bits_ = (1u << kNavStateSize) - 1u;
};

}  // namespace nav::fusion
