#include "nav/fusion/compass_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {

constexpr std::size_t kSlots = CompassCalibration::kSectors * CompassCalibration::kKeptPerSector;
constexpr std::size_t kMinReadings = 6;

/// What the fit needs of each kept reading.
struct Sample {
  Eigen::Vector2d z;
  double raw_since_rad;  ///< raw gyro rotation since the reading
  double time_since_s;
  bool use;
};

struct Problem {
  std::array<Sample, kSlots> samples{};
  std::size_t count = 0;
  double declination_rad = 0.0;
  double one_e = 1.0;
  double noise_var = 1.0;
  double bias_prior = 0.0, bias_prior_var = 1.0;
  bool heading_prior = false;
  double theta_prior = 0.0, theta_prior_var = 1.0;

  double psi(const Sample& s, double theta, double bias) const {
    return theta - declination_rad - (s.raw_since_rad - bias * s.time_since_s) / one_e;
  }
};

/// For a heading and bias, the closed-form calibration and the cost (residual over noise
/// plus the priors); infinite when the semi-axes come out non-positive.
double calibrationFor(const Problem& p, double theta, double bias, Eigen::Vector4d& cal) {
  Eigen::Matrix2d Nx = Eigen::Matrix2d::Zero(), Ny = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bx = Eigen::Vector2d::Zero(), by = Eigen::Vector2d::Zero();
  double zz = 0.0;
  for (std::size_t i = 0; i < p.count; ++i) {
    const Sample& s = p.samples[i];
    if (!s.use) continue;
    const double psi = p.psi(s, theta, bias);
    const Eigen::Vector2d ax(std::cos(psi), 1.0), ay(std::sin(psi), 1.0);
    Nx += ax * ax.transpose();
    Ny += ay * ay.transpose();
    bx += ax * s.z.x();
    by += ay * s.z.y();
    zz += s.z.squaredNorm();
  }
  const Eigen::Vector2d qx = Nx.ldlt().solve(bx), qy = Ny.ldlt().solve(by);
  if (!(qx(0) > 0.0) || !(qy(0) > 0.0) || !qx.allFinite() || !qy.allFinite()) {
    return std::numeric_limits<double>::infinity();
  }
  cal << qx(1), qy(1), qx(0), qy(0);  // mx, my, rx Hi, ry Hi
  double cost = (zz - qx.dot(bx) - qy.dot(by)) / p.noise_var;
  cost += std::pow(bias - p.bias_prior, 2) / p.bias_prior_var;
  if (p.heading_prior) cost += std::pow(wrapPi(theta - p.theta_prior), 2) / p.theta_prior_var;
  return cost;
}

/// The global minimum over a grid of headings and biases.
CompassFitVector gridSearch(const Problem& p, const CompassFitConfig& cfg) {
  CompassFitVector best = CompassFitVector::Zero();
  double best_cost = std::numeric_limits<double>::infinity();
  const double bias_sd = std::sqrt(p.bias_prior_var);
  // With a heading prior the heading is the filter's; else every heading is tried.
  const int steps =
      p.heading_prior ? 1 : static_cast<int>(std::lround(360.0 / cfg.heading_step_deg));
  for (int k = -cfg.bias_steps; k <= cfg.bias_steps; ++k) {
    const double bias = p.bias_prior + k * bias_sd;
    for (int h = 0; h < steps; ++h) {
      const double theta = p.heading_prior ? p.theta_prior : degToRad(h * cfg.heading_step_deg);
      Eigen::Vector4d cal;
      const double cost = calibrationFor(p, theta, bias, cal);
      if (cost < best_cost) {
        best_cost = cost;
        best << theta, bias, cal;
      }
    }
  }
  return best;
}

/// Gauss-Newton steps on all six; returns the normal matrix at the end and the cost.
CompassFitMatrix gaussNewton(const Problem& p, CompassFitVector& x, int iterations, double& chi2) {
  CompassFitMatrix N;
  for (int it = 0; it <= iterations; ++it) {
    N.setZero();
    CompassFitVector g = CompassFitVector::Zero();
    chi2 = 0.0;
    for (std::size_t i = 0; i < p.count; ++i) {
      const Sample& s = p.samples[i];
      if (!s.use) continue;
      const double psi = p.psi(s, x(0), x(1));
      const double c = std::cos(psi), sn = std::sin(psi);
      const Eigen::Vector2d r = s.z - Eigen::Vector2d(x(4) * c + x(2), x(5) * sn + x(3));
      Eigen::Matrix<double, 2, 6> J = Eigen::Matrix<double, 2, 6>::Zero();
      const double dpsi_db = s.time_since_s / p.one_e;
      J(0, 0) = -x(4) * sn;
      J(0, 1) = J(0, 0) * dpsi_db;
      J(0, 2) = 1.0;
      J(0, 4) = c;
      J(1, 0) = x(5) * c;
      J(1, 1) = J(1, 0) * dpsi_db;
      J(1, 3) = 1.0;
      J(1, 5) = sn;
      N += J.transpose() * J / p.noise_var;
      g += J.transpose() * r / p.noise_var;
      chi2 += r.squaredNorm() / p.noise_var;
    }
    N(1, 1) += 1.0 / p.bias_prior_var;
    g(1) += (p.bias_prior - x(1)) / p.bias_prior_var;
    if (p.heading_prior) {
      N(0, 0) += 1.0 / p.theta_prior_var;
      g(0) += wrapPi(p.theta_prior - x(0)) / p.theta_prior_var;
    }
    if (it == iterations) break;
    const CompassFitVector step = N.ldlt().solve(g);
    if (!step.allFinite()) break;
    x += step;
  }
  return N;
}

/// Marks the readings whose residual fails the gate; returns how many changed.
std::size_t markOutliers(Problem& p, const CompassFitVector& x, double chi2_gate) {
  std::size_t changed = 0;
  for (std::size_t i = 0; i < p.count; ++i) {
    Sample& s = p.samples[i];
    const double psi = p.psi(s, x(0), x(1));
    const Eigen::Vector2d r =
        s.z - Eigen::Vector2d(x(4) * std::cos(psi) + x(2), x(5) * std::sin(psi) + x(3));
    const bool use = r.squaredNorm() / p.noise_var <= chi2_gate;
    if (use != s.use) ++changed;
    s.use = use;
  }
  return changed;
}

Problem makeProblem(const CompassCalibration& cal, const NavFilter& filter, double declination_rad,
                    double noise_sd, bool heading_prior, std::array<std::size_t, kSlots>& slot_of) {
  Problem p;
  const NavFilter::RotationMark now = filter.rotationMark();
  for (std::size_t i = 0; i < cal.kept().size(); ++i) {
    const KeptCompassReading& k = cal.kept()[i];
    if (!k.used) continue;
    slot_of[p.count] = i;
    p.samples[p.count++] = {k.reading, now.raw_rad - k.raw_rotation_rad,
                            now.elapsed_s - k.elapsed_s, true};
  }
  const NavVector& x = filter.state();
  const NavMatrix& P = filter.covariance();
  p.declination_rad = declination_rad;
  p.one_e = 1.0 + (filter.active().gyro_scale ? x(kGyroScale) : 0.0);
  p.noise_var = noise_sd * noise_sd;
  p.bias_prior = x(kGyroBias);
  p.bias_prior_var = std::max(P(kGyroBias, kGyroBias), 1e-12);
  p.heading_prior = heading_prior;
  p.theta_prior = x(kTheta);
  p.theta_prior_var = std::max(P(kTheta, kTheta), 1e-12);
  return p;
}

}  // namespace

CompassFit fitCompass(const CompassCalibration& cal, const NavFilter& filter,
                      double declination_rad, double noise_sd, bool heading_prior,
                      const CompassFitConfig& cfg) {
  CompassFit fit;
  std::array<std::size_t, kSlots> slot_of{};
  Problem p = makeProblem(cal, filter, declination_rad, noise_sd, heading_prior, slot_of);
  if (p.count < kMinReadings) return fit;
  CompassFitVector x = gridSearch(p, cfg);
  double chi2 = 0.0;
  CompassFitMatrix N;
  for (int round = 0; round < cfg.rounds; ++round) {
    N = gaussNewton(p, x, cfg.gauss_newton_iterations, chi2);
    if (markOutliers(p, x, cfg.outlier_chi2) == 0) break;
  }
  N = gaussNewton(p, x, 0, chi2);
  for (std::size_t i = 0; i < p.count; ++i) {
    fit.outlier[slot_of[i]] = !p.samples[i].use;
    if (p.samples[i].use) {
      ++fit.used;
    } else {
      ++fit.outliers;
    }
  }
  if (fit.used < kMinReadings || !x.allFinite() || !(x(4) > 0.0) || !(x(5) > 0.0)) return fit;
  const double dof = std::max(1.0, 2.0 * static_cast<double>(fit.used) - 6.0);
  fit.covariance = N.ldlt().solve(CompassFitMatrix::Identity()) * std::max(1.0, chi2 / dof);
  x(0) = wrapPi(x(0));
  fit.x = x;
  fit.ok = fit.covariance.allFinite();
  return fit;
}

}  // namespace nav::fusion
