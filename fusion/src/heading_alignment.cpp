#include "nav/fusion/heading_alignment.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

void HeadingAlignment::reset() { *this = HeadingAlignment(cfg_); }

bool HeadingAlignment::expired(double time_s) const {
  return t0_s_ && time_s - *t0_s_ > cfg_.max_window_s;
}

void HeadingAlignment::addMotion(double time_s, double turn_rad, double distance_m) {
  if (!t0_s_) t0_s_ = time_s;
  const double tau = time_s - *t0_s_;
  const double mid = phi_rad_ + 0.5 * turn_rad;
  const double se = std::sin(mid), ce = std::cos(mid);
  d_ += distance_m * Eigen::Vector2d(se, ce);
  // phi_true = phi - db tau: d/d(db) of (sin, cos) is -tau (cos, -sin).
  g_ += distance_m * -tau * Eigen::Vector2d(ce, -se);
  phi_rad_ += turn_rad;
  distance_m_ += std::abs(distance_m);
  turned_abs_rad_ += std::abs(turn_rad);
  time_s_ = time_s;
}

void HeadingAlignment::addFix(double time_s, const EastNorth& fix, double sigma_m,
                              double prior_bias_sd_rad_s) {
  if (!(sigma_m > 0.0)) return;
  if (!t0_s_) {
    t0_s_ = time_s;
    time_s_ = time_s;
  }
  if (fixes_ == 0) origin_ = fix;
  const Eigen::Vector2d z(fix.east_m - origin_.east_m, fix.north_m - origin_.north_m);
  Vector6 ae, an;
  ae << 1.0, 0.0, d_.x(), d_.y(), g_.x(), g_.y();
  an << 0.0, 1.0, d_.y(), -d_.x(), g_.y(), -g_.x();
  const double w = 1.0 / (sigma_m * sigma_m);
  normal_ += w * (ae * ae.transpose() + an * an.transpose());
  rhs_ += w * (ae * z.x() + an * z.y());
  zwz_ += w * z.squaredNorm();
  weight_sum_ += w;
  prior_bias_sd_ = prior_bias_sd_rad_s;
  ++fixes_;
}

HeadingAlignment::Matrix6 HeadingAlignment::normalWithPrior() const {
  Matrix6 N = normal_;
  // The bias correction's prior: (c db, s db) ~ N(0, sd(b)^2), |(c, s)| being about 1.
  if (prior_bias_sd_ > 0.0) {
    const double p = 1.0 / (prior_bias_sd_ * prior_bias_sd_);
    N(4, 4) += p;
    N(5, 5) += p;
  }
  return N;
}

std::optional<HeadingAlignment::Vector6> HeadingAlignment::parameters() const {
  if (fixes_ < 4) return std::nullopt;
  const Eigen::LDLT<Matrix6> ldlt(normalWithPrior());
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return std::nullopt;
  const Vector6 q = ldlt.solve(rhs_);
  if (!q.allFinite() || std::hypot(q(2), q(3)) < 1e-6) return std::nullopt;
  return q;
}

Eigen::Vector4d HeadingAlignment::stateNow(const Vector6& q) const {
  const double c = q(2), s = q(3);
  const double db = (q(4) * c + q(5) * s) / (c * c + s * s);
  const double tau = t0_s_ ? time_s_ - *t0_s_ : 0.0;
  const double theta = std::atan2(s, c) + phi_rad_ - db * tau;
  const double e = origin_.east_m + q(0) + c * d_.x() + s * d_.y() + q(4) * g_.x() + q(5) * g_.y();
  const double n = origin_.north_m + q(1) + c * d_.y() - s * d_.x() + q(4) * g_.y() - q(5) * g_.x();
  return {theta, db, e, n};
}

double HeadingAlignment::residualChi2() const {
  const auto q = parameters();
  if (!q) return 0.0;
  return std::max(0.0, zwz_ - 2.0 * q->dot(rhs_) + q->dot(normalWithPrior() * *q));
}

std::optional<AlignmentSolution> HeadingAlignment::fit() const {
  const auto q = parameters();
  if (!q) return std::nullopt;
  const Matrix6 C = normalWithPrior().ldlt().solve(Matrix6::Identity());
  // Jacobian of the state now with respect to the parameters, by central differences.
  Eigen::Matrix<double, 4, 6> J;
  for (int k = 0; k < 6; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs((*q)(k)));
    Vector6 a = *q, b = *q;
    a(k) += h;
    b(k) -= h;
    Eigen::Vector4d diff = stateNow(a) - stateNow(b);
    diff(0) = wrapPi(diff(0));
    J.col(k) = diff / (2.0 * h);
  }
  const int dof = std::max(1, degreesOfFreedom());
  const double variance_factor = std::max(1.0, residualChi2() / dof);
  AlignmentSolution sol;
  const Eigen::Vector4d x = stateNow(*q);
  sol.heading_rad = wrapPi(x(0));
  sol.bias_correction_rad_s = x(1);
  sol.position = {x(2), x(3)};
  sol.covariance = J * C * J.transpose() * variance_factor * cfg_.sd_inflation * cfg_.sd_inflation;
  sol.scale = std::hypot((*q)(2), (*q)(3));
  sol.residual_sigma_ratio = std::sqrt(variance_factor);
  sol.distance_m = distance_m_;
  sol.fixes = fixes_;
  return sol;
}

std::optional<AlignmentSolution> HeadingAlignment::solve() const {
  if (fixes_ < cfg_.min_fixes || distance_m_ < cfg_.min_distance_m) return std::nullopt;
  auto sol = fit();
  if (!sol || sol->scale < cfg_.min_scale || sol->scale > cfg_.max_scale) return std::nullopt;
  const double sd_deg = radToDeg(std::sqrt(std::max(sol->covariance(0, 0), 0.0)));
  if (!(sd_deg <= cfg_.max_heading_sd_deg)) return std::nullopt;
  return sol;
}

}  // namespace nav::fusion
