#pragma once
/// @file kalman_update.hpp
/// The one Kalman measurement update every measurement of the navigator goes through: a
/// chi-square gate on the innovation, the gain, the Joseph-form covariance update (valid for
/// any gain, so also for a gain masked to the states an update may move: a Schmidt "consider"
/// update), and a symmetrised P. Nothing else applies a measurement to P.
///
/// Real-time rules: fixed sizes, no allocation, no exceptions.

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "nav/fusion/nav_state.hpp"

namespace nav::fusion {

/// A linearised measurement: innovation y = z - h(x) (angles wrapped), Jacobian H = dh/dx at x,
/// and noise covariance R.
template <int M>
struct Measurement {
  Eigen::Matrix<double, M, 1> innovation = Eigen::Matrix<double, M, 1>::Zero();
  NavJacobian<M> H = NavJacobian<M>::Zero();
  Eigen::Matrix<double, M, M> R = Eigen::Matrix<double, M, M>::Identity();
};

/// No gate: every innovation passes.
inline constexpr double kNoGate = std::numeric_limits<double>::infinity();

enum class UpdateOutcome : std::uint8_t {
  kFused,             ///< applied
  kRejectedGate,      ///< the innovation's Mahalanobis distance squared exceeded the gate
  kRejectedSingular,  ///< S not positive definite, or a non-finite number: nothing applied
};

struct UpdateResult {
  UpdateOutcome outcome = UpdateOutcome::kRejectedSingular;
  double nis = std::numeric_limits<double>::quiet_NaN();  ///< y^T S^-1 y
  /// The diagonal of S = H P H^T + R (its first three; NaN where the update did not get so far).
  std::array<double, 3> innovation_variance{std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::quiet_NaN()};
  bool fused() const { return outcome == UpdateOutcome::kFused; }
};

namespace detail {

/// H P, using only H's nonzero entries (measurement Jacobians are sparse). P is symmetric, so
/// its rows are its (contiguous) columns.
template <int M>
NavJacobian<M> timesCovariance(const NavJacobian<M>& H, const NavMatrix& P) {
  NavJacobian<M> HP = NavJacobian<M>::Zero();
  for (int j = 0; j < kNavStateSize; ++j) {
    for (int i = 0; i < M; ++i) {
      if (H(i, j) != 0.0) HP.row(i) += H(i, j) * P.col(j).transpose();
    }
  }
  return HP;
}

/// (H P) H^T, again from H's nonzero entries.
template <int M>
Eigen::Matrix<double, M, M> timesJacobianTransposed(const NavJacobian<M>& HP,
                                                    const NavJacobian<M>& H) {
  Eigen::Matrix<double, M, M> S = Eigen::Matrix<double, M, M>::Zero();
  for (int j = 0; j < kNavStateSize; ++j) {
    for (int b = 0; b < M; ++b) {
      if (H(b, j) != 0.0) S.col(b) += HP.col(j) * H(b, j);
    }
  }
  return S;
}

/// S^-1 of a symmetric S, closed form up to 2x2 (the common case), LDLT beyond; false when S is
/// not positive definite.
template <int M>
bool invertSymmetric(const Eigen::Matrix<double, M, M>& S, Eigen::Matrix<double, M, M>& inv) {
  if constexpr (M == 1) {
    if (!(S(0, 0) > 0.0)) return false;
    inv(0, 0) = 1.0 / S(0, 0);
    return true;
  } else if constexpr (M == 2) {
    const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    if (!(S(0, 0) > 0.0) || !(det > 0.0)) return false;
    inv << S(1, 1) / det, -S(0, 1) / det, -S(1, 0) / det, S(0, 0) / det;
    return true;
  } else {
    const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return false;
    inv = ldlt.solve(Eigen::Matrix<double, M, M>::Identity());
    return true;
  }
}

}  // namespace detail

/// Innovation covariance S = H P H^T + R.
template <int M>
Eigen::Matrix<double, M, M> innovationCovariance(const NavMatrix& P, const Measurement<M>& m) {
  return detail::timesJacobianTransposed<M>(detail::timesCovariance<M>(m.H, P), m.H) + m.R;
}

/// Normalised innovation squared y^T S^-1 y, or NaN when S is not positive definite.
template <int M>
double normalisedInnovation(const NavMatrix& P, const Measurement<M>& m) {
  Eigen::Matrix<double, M, M> inv;
  if (!detail::invertSymmetric<M>(innovationCovariance(P, m), inv)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return m.innovation.dot(inv * m.innovation);
}

/// Applies `m` to (x, P) if its normalised innovation squared is within `gate_chi2`. Only the
/// states in `movable` are corrected; the others keep their value and their covariance with the
/// moved states is updated consistently (Joseph form). P stays symmetric.
template <int M>
UpdateResult kalmanUpdate(NavVector& x, NavMatrix& P, const Measurement<M>& m, double gate_chi2,
                          StateMask movable = StateMask::all()) {
  UpdateResult r;
  if (!m.innovation.allFinite() || !m.H.allFinite() || !m.R.allFinite()) return r;
  const NavJacobian<M> HP = detail::timesCovariance<M>(m.H, P);
  const Eigen::Matrix<double, M, M> S = detail::timesJacobianTransposed<M>(HP, m.H) + m.R;
  for (int i = 0; i < M && i < 3; ++i) r.innovation_variance[i] = S(i, i);
  Eigen::Matrix<double, M, M> S_inv;
  if (!detail::invertSymmetric<M>(S, S_inv)) return r;
  r.nis = m.innovation.dot(S_inv * m.innovation);
  if (!(r.nis <= gate_chi2)) {
    r.outcome =
        std::isfinite(r.nis) ? UpdateOutcome::kRejectedGate : UpdateOutcome::kRejectedSingular;
    return r;
  }
  // K = P H^T S^-1 (S symmetric: K^T = S^-1 H P).
  Eigen::Matrix<double, kNavStateSize, M> K = (S_inv * HP).transpose();
  if (!movable.isAll()) {
    for (int i = 0; i < kNavStateSize; ++i) {
      if (!movable.contains(i)) K.row(i).setZero();
    }
  }
  x += K * m.innovation;
  // Joseph form expanded: (I - K H) P (I - K H)^T + K R K^T = P - K HP - (K HP)^T + K S K^T,
  // evaluated on the lower triangle and mirrored (P stays exactly symmetric).
  const Eigen::Matrix<double, kNavStateSize, M> KS = K.lazyProduct(S);
  for (int j = 0; j < kNavStateSize; ++j) {
    for (int i = j; i < kNavStateSize; ++i) {
      double d = 0.0;
      for (int a = 0; a < M; ++a) d += KS(i, a) * K(j, a) - K(i, a) * HP(a, j) - K(j, a) * HP(a, i);
      P(i, j) += d;
      P(j, i) = P(i, j);
    }
  }
  r.outcome = UpdateOutcome::kFused;
  return r;
}

}  // namespace nav::fusion
