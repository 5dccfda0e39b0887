#pragma once
/// @file kalman_update.hpp
/// The one Kalman measurement update every measurement of the navigator goes through: a
/// chi-square gate on the innovation, the gain, the Joseph-form covariance update (valid for
/// any gain, so also for a gain masked to the states an update may move: a Schmidt "consider"
/// update), and a symmetrised P. Nothing else applies a measurement to P.
///
/// Real-time rules: fixed sizes, no allocation, no exceptions.

#include <Eigen/Dense>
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
  kFused,          ///< applied
  kRejectedGate,   ///< the innovation's Mahalanobis distance squared exceeded the gate
  kRejectedSingular,  ///< S not positive definite, or a non-finite number: nothing applied
};

struct UpdateResult {
  UpdateOutcome outcome = UpdateOutcome::kRejectedSingular;
  double nis = std::numeric_limits<double>::quiet_NaN();  ///< y^T S^-1 y
  bool fused() const { return outcome == UpdateOutcome::kFused; }
};

/// Innovation covariance S = H P H^T + R.
template <int M>
Eigen::Matrix<double, M, M> innovationCovariance(const NavMatrix& P, const Measurement<M>& m) {
  const NavJacobian<M> HP = m.H * P;
  return HP * m.H.transpose() + m.R;
}

/// Normalised innovation squared y^T S^-1 y, or NaN when S is not positive definite.
template <int M>
double normalisedInnovation(const NavMatrix& P, const Measurement<M>& m) {
  const Eigen::Matrix<double, M, M> S = innovationCovariance(P, m);
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return m.innovation.dot(ldlt.solve(m.innovation));
}

/// Applies `m` to (x, P) if its normalised innovation squared is within `gate_chi2`. Only the
/// states in `movable` are corrected; the others keep their value and their covariance with the
/// moved states is updated consistently (Joseph form). P stays symmetric.
template <int M>
UpdateResult kalmanUpdate(NavVector& x, NavMatrix& P, const Measurement<M>& m, double gate_chi2,
                          StateMask movable = StateMask::all()) {
  UpdateResult r;
  if (!m.innovation.allFinite() || !m.H.allFinite() || !m.R.allFinite()) return r;
  const NavJacobian<M> HP = m.H * P;
  const Eigen::Matrix<double, M, M> S = HP * m.H.transpose() + m.R;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return r;
  r.nis = m.innovation.dot(ldlt.solve(m.innovation));
  if (!(r.nis <= gate_chi2)) {
    r.outcome = std::isfinite(r.nis) ? UpdateOutcome::kRejectedGate
                                     : UpdateOutcome::kRejectedSingular;
    return r;
  }
  // K = P H^T S^-1 (S symmetric: K^T = S^-1 H P).
  Eigen::Matrix<double, kNavStateSize, M> K = ldlt.solve(HP).transpose();
  if (!movable.isAll()) {
    for (int i = 0; i < kNavStateSize; ++i) {
      if (!movable.contains(i)) K.row(i).setZero();
    }
  }
  x += K * m.innovation;
  // Joseph form expanded: (I - K H) P (I - K H)^T + K R K^T = P - K HP - (K HP)^T + K S K^T.
  const NavMatrix KHP = K * HP;
  const Eigen::Matrix<double, kNavStateSize, M> KS = K * S;
  P += KS * K.transpose() - KHP - KHP.transpose();
  P = (0.5 * (P + P.transpose())).eval();
  r.outcome = UpdateOutcome::kFused;
  return r;
}

}  // namespace nav::fusion
