#include "nav/core/angles.hpp"

#include <cmath>

namespace nav {

double wrap360Deg(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0.0) r += 360.0;
  // fmod of a tiny negative number plus 360 can round to exactly 360.
  return r >= 360.0 ? 0.0 : r;
}

double wrap180Deg(double deg) {
  double r = wrap360Deg(deg);
  return r > 180.0 ? r - 360.0 : r;
}

double wrapTwoPi(double rad) {
  // Fast path for the common case of an angle a turn or two out of range.
  if (rad >= 0.0 && rad < 2.0 * kPi) return rad;
  if (rad >= -2.0 * kPi && rad < 0.0) {
    const double r = rad + 2.0 * kPi;
    return r >= 2.0 * kPi ? 0.0 : r;
  }
  if (rad >= 2.0 * kPi && rad < 4.0 * kPi) return rad - 2.0 * kPi;
  double r = std::fmod(rad, 2.0 * kPi);
  if (r < 0.0) r += 2.0 * kPi;
  return r >= 2.0 * kPi ? 0.0 : r;
}

double wrapPi(double rad) {
  if (rad > -kPi && rad <= kPi) return rad;
  double r = wrapTwoPi(rad);
  return r > kPi ? r - 2.0 * kPi : r;
}

}  // namespace nav
