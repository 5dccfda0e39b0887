#include "nav/fusion/process_model.hpp"

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/compass_model.hpp"

namespace nav::fusion {
namespace {

double sq(double v) { return v * v; }

/// eq. 17 with eq. 4's scale and eq. 6's drift: theta += (Omega_o - b) / (1 + e) T.
void propagateHeading(NavVector& x, const MotionStep& step, const ActiveStates& active,
                      const GyroConfig& g, Propagation& p) {
  const double dt = step.dt_s;
  const double one_e = 1.0 + (active.gyro_scale ? x(kGyroScale) : 0.0);
  const double w_minus_b = step.yaw_rate_rad_s - x(kGyroBias);
  p.turn_rad = step.still ? 0.0 : w_minus_b / one_e * dt;
  if (active.bias_rate) {
    x(kGyroBias) += x(kGyroBiasRate) * dt;
    p.F.add(kGyroBias, kGyroBiasRate, dt);
    if (g.bias_rate_time_constant_s > 0.0) {
      const double keep = std::exp(-dt / g.bias_rate_time_constant_s);
      x(kGyroBiasRate) *= keep;
      p.F.add(kGyroBiasRate, kGyroBiasRate, keep - 1.0);
    }
    p.Q.diagonal(kGyroBiasRate) = sq(degToRad(g.bias_rate_walk_dps2_sqrt_s)) * dt;
  }
  p.Q.diagonal(kGyroBias) = sq(degToRad(g.bias_walk_dps_sqrt_s)) * dt;
  if (!active.heading || step.still) return;
  x(kTheta) = wrapPi(x(kTheta) + p.turn_rad);
  p.F.add(kTheta, kGyroBias, -dt / one_e);
  if (active.gyro_scale) {
    p.F.add(kTheta, kGyroScale, -w_minus_b / (one_e * one_e) * dt);
    p.Q.diagonal(kGyroScale) = sq(g.scale_walk_sqrt_s) * dt;
  }
  p.Q.diagonal(kTheta) =
      sq(degToRad(g.noise_dps) * dt) + sq(degToRad(g.heading_walk_dps_sqrt_hz)) * dt;
}

/// Dead reckoning along the mid-step course: p += s d (sin c, cos c), c = theta_mid + delta.
void propagatePosition(NavVector& x, const MotionStep& step, const ActiveStates& active,
                       const OdometerConfig& o, Propagation& p) {
  const double d = step.distance_m * step.plane_scale;
  const double s = x(kOdoScale);
  p.Q.diagonal(kOdoScale) = sq(o.scale_walk_sqrt_s) * step.dt_s;
  if (!active.position || d == 0.0) return;
  const double walk = sq(o.position_walk_m_sqrt_s) * step.dt_s;
  if (!active.heading) {
    // Direction unknown: the car moved |s d| somewhere.
    p.Q.position += (sq(s * d) + walk) * Eigen::Matrix2d::Identity();
    return;
  }
  // theta was advanced already: the mid-step heading is half a turn back.
  const double mid = x(kTheta) - 0.5 * p.turn_rad + x(kCourseOffset);
  const double se = std::sin(mid), ce = std::cos(mid);
  x(kEast) += s * d * se;
  x(kNorth) += s * d * ce;
  // d theta_mid / d theta = 1 and d theta_mid / d(b, e) = half of d theta' / d(b, e).
  p.F.add(kEast, kTheta, s * d * ce);
  p.F.add(kNorth, kTheta, -s * d * se);
  p.F.add(kEast, kCourseOffset, s * d * ce);
  p.F.add(kNorth, kCourseOffset, -s * d * se);
  p.F.add(kEast, kOdoScale, d * se);
  p.F.add(kNorth, kOdoScale, d * ce);
  const int entries = p.F.size;
  for (int k = 0; k < entries; ++k) {
    if (p.F.row[k] != kTheta) continue;
    p.F.add(kEast, p.F.col[k], 0.5 * s * d * ce * p.F.value[k]);
    p.F.add(kNorth, p.F.col[k], -0.5 * s * d * se * p.F.value[k]);
  }
  const Eigen::Vector2d u(se, ce);
  p.Q.position +=
      sq(o.distance_noise_frac * s * d) * u * u.transpose() + walk * Eigen::Matrix2d::Identity();
}

void propagateGpsBias(NavVector& x, double dt, double tau_s, double var_m2, Propagation& p) {
  const double phi = std::exp(-dt / tau_s);
  x(kGpsBiasEast) *= phi;
  x(kGpsBiasNorth) *= phi;
  p.F.add(kGpsBiasEast, kGpsBiasEast, phi - 1.0);
  p.F.add(kGpsBiasNorth, kGpsBiasNorth, phi - 1.0);
  p.Q.diagonal(kGpsBiasEast) = p.Q.diagonal(kGpsBiasNorth) = (1.0 - phi * phi) * var_m2;
}

}  // namespace

double trueYawRate(const NavVector& x, double measured_rad_s) {
  return (measured_rad_s - x(kGyroBias)) / (1.0 + x(kGyroScale));
}

NavMatrix SparseTransition::dense() const {
  NavMatrix F = NavMatrix::Identity();
  for (int k = 0; k < size; ++k) F(row[k], col[k]) += value[k];
  return F;
}

Propagation propagate(NavVector& x, const MotionStep& step, const ActiveStates& active,
                      const ProcessConfig& cfg, double gps_bias_var_m2) {
  Propagation p;
  if (!(step.dt_s > 0.0)) return p;
  propagateHeading(x, step, active, cfg.gyro, p);
  propagatePosition(x, step, active, cfg.odometer, p);
  if (active.position) {
    propagateGpsBias(x, step.dt_s, cfg.gps_error.bias_time_constant_s, gps_bias_var_m2, p);
  }
  if (active.compass && !step.still) {
    const double amp = models::compassAmplitude(x);
    const double qm = sq(cfg.compass_drift.offset_walk_frac_sqrt_s * amp) * step.dt_s;
    const double qa = sq(cfg.compass_drift.amp_walk_frac_sqrt_s * amp) * step.dt_s;
    p.Q.diagonal(kMagOffX) = p.Q.diagonal(kMagOffY) = qm;
    p.Q.diagonal(kMagAmpX) = p.Q.diagonal(kMagAmpY) = qa;
  }
  return p;
}

void propagateCovariance(NavMatrix& P, const Propagation& p) {
  const SparseTransition& D = p.F;
  // F P = P + D P: every changed row from the rows of the P before (P is symmetric: its rows
  // are its contiguous columns).
  std::array<Eigen::Matrix<double, kNavStateSize, 1>, SparseTransition::kMaxEntries> rows;
  for (int k = 0; k < D.size; ++k) rows[k] = D.value[k] * P.col(D.col[k]);
  for (int k = 0; k < D.size; ++k) P.row(D.row[k]) += rows[k].transpose();
  // (F P) F^T = F P + (F P) D^T: every changed column from the columns of F P.
  std::array<Eigen::Matrix<double, kNavStateSize, 1>, SparseTransition::kMaxEntries> cols;
  for (int k = 0; k < D.size; ++k) cols[k] = D.value[k] * P.col(D.col[k]);
  for (int k = 0; k < D.size; ++k) P.col(D.row[k]) += cols[k];
  for (int k = 0; k < D.size; ++k) P.row(D.row[k]) = P.col(D.row[k]).transpose();
  P.diagonal() += p.Q.diagonal;
  P.block<2, 2>(kEast, kEast) += p.Q.position;
}

}  // namespace nav::fusion
