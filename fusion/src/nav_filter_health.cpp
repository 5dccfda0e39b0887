// The filter's guard against itself: a state or covariance that is no longer a number, or a
// covariance that lost its positive definiteness (rounding over hours, an input at the edge
// of its range), is found and the broken part started again, so that no row of the track
// and no saved state is ever NaN.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "nav/core/angles.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {
namespace {

double sq(double v) { return v * v; }

/// Symmetric within rounding: |P_ij - P_ji| small against the variances.
bool symmetric(const NavMatrix& P) {
  for (int i = 0; i < kNavStateSize; ++i) {
    for (int j = i + 1; j < kNavStateSize; ++j) {
      const double tol = 1e-9 * std::sqrt(std::abs(P(i, i) * P(j, j))) + 1e-300;
      if (std::abs(P(i, j) - P(j, i)) > tol) return false;
    }
  }
  return true;
}

}  // namespace

bool NavFilter::covarianceHealthy() const {
  if (!x_.allFinite() || !P_.allFinite() || !symmetric(P_)) return false;
  // States not started hold zero rows: give them a unit variance so that the factorisation
  // judges the live ones.
  NavMatrix M = P_;
  for (int i = 0; i < kNavStateSize; ++i) {
    if (M(i, i) == 0.0) M(i, i) = 1.0;
  }
  const Eigen::LLT<NavMatrix> llt(M);
  return llt.info() == Eigen::Success;
}

void NavFilter::checkHealth(bool full) {
  bool ok = x_.allFinite() && P_.allFinite() && (P_.diagonal().array() >= 0.0).all();
  if (ok && full) ok = covarianceHealthy();
  if (!ok) recover();
}

void NavFilter::recover() {
  ++recoveries_;
  const NavVector prior = priorVariances();
  const auto bad = [this](int i) { return !std::isfinite(x_(i)) || !std::isfinite(P_(i, i)); };
  const auto any_bad = [&bad](std::initializer_list<int> states) {
    return std::any_of(states.begin(), states.end(), bad);
  };
  // A group that is no number stops; it restarts from its next measurement.
  if (bad(kTheta)) active_.heading = false;
  if (any_bad({kEast, kNorth, kGpsBiasEast, kGpsBiasNorth})) active_.position = false;
  if (any_bad({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY})) active_.compass = false;

  NavVector var = P_.diagonal();
  for (int i = 0; i < kNavStateSize; ++i) {
    if (!std::isfinite(x_(i))) {
      x_(i) = i == kOdoScale ? 1.0 : 0.0;
      var(i) = prior(i);
    }
    if (!std::isfinite(var(i)) || var(i) < 0.0) var(i) = prior(i);
  }
  const StateMask stopped = inactive().without(StateMask::consider());
  for (int i = 0; i < kNavStateSize; ++i) {
    if (stopped.contains(i)) var(i) = x_(i) = 0.0;
  }
  P_ = var.asDiagonal();
  clampState();
}

NavVector NavFilter::priorVariances() const {
  const GyroConfig& g = cfg_.gyro;
  NavVector prior = NavVector::Zero();
  prior(kGyroBias) = sq(degToRad(g.initial_bias_sd_dps));
  prior(kGyroBiasRate) = active_.bias_rate ? sq(degToRad(g.initial_bias_rate_sd_dps2)) : 0.0;
  prior(kGyroScale) = active_.gyro_scale ? sq(g.initial_scale_sd) : 0.0;
  prior(kOdoScale) = sq(cfg_.odometer.initial_scale_sd);
  prior(kCourseOffset) = sq(degToRad(cfg_.vehicle.course_offset_sd_deg));
  return prior;
}

}  // namespace nav::fusion
