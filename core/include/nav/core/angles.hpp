#pragma once
/// @file angles.hpp
/// Angle conversions and wrapping. Files and flags use degrees; code uses radians unless a
/// name ends in `_deg`.

#include <numbers>

namespace nav {

inline constexpr double kPi = std::numbers::pi;

/// Degrees to radians.
constexpr double degToRad(double deg) { return deg * (kPi / 180.0); }
/// Radians to degrees.
constexpr double radToDeg(double rad) { return rad * (180.0 / kPi); }

/// Wraps an angle in degrees to [0, 360).
double wrap360Deg(double deg);
/// Wraps an angle in degrees to (-180, 180].
double wrap180Deg(double deg);
/// Wraps an angle in radians to [0, 2 pi).
double wrapTwoPi(double rad);
/// Wraps an angle in radians to (-pi, pi].
double wrapPi(double rad);

}  // namespace nav
