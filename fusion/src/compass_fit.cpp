#include "nav/fusion/compass_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {

constexpr std::size_t kMinReadings = 6;
constexpr double kInf = std::numeric_limits<double>::infinity();
using FitJacobian = Eigen::Matrix<double, 2, kCompassFitSize>;

/// N += w J^T J and g += w J^T r over the nonzeros of J's rows (at most eight of twelve: the
/// turn's four, an offset, a semi-axis and the steps): the fit's inner loop.
void addInformation(const FitJacobian& J, const Eigen::Vector2d& r, double w, CompassFitMatrix& N,
                    CompassFitVector* g) {
  for (int row = 0; row < 2; ++row) {
    int idx[kCompassFitSize];
    double val[kCompassFitSize];
    int n = 0;
    for (int c = 0; c < kCompassFitSize; ++c) {
      if (J(row, c) != 0.0) {
        idx[n] = c;
        val[n++] = J(row, c);
      }
    }
    for (int a = 0; a < n; ++a) {
      const double wa = w * val[a];
      for (int b = 0; b < n; ++b) N(idx[a], idx[b]) += wa * val[b];
      if (g) (*g)(idx[a]) += wa * r(row);
    }
  }
}

/// The gyro's turn from reading j to now at parameters x (eq. 7 summed, with eq. 4's scale and
/// the bias's drift), and its derivatives by b, e and db.
struct Turn {
  double rad, d_bias, d_scale, d_rate;
};

Turn turnSince(double raw_since_rad, double time_since_s, const CompassFitVector& x) {
  const double one_e = 1.0 + x(kFitScale);
  const double T = time_since_s;
  const double num = raw_since_rad - x(kFitBias) * T + 0.5 * x(kFitBiasRate) * T * T;
  return {num / one_e, -T / one_e, -num / (one_e * one_e), 0.5 * T * T / one_e};
}

/// The sum of the steps that came after the reading.
Eigen::Vector2d stepsOf(const CompassFitSample& s, const CompassFitVector& x) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < kCompassFitMaxSteps; ++k) {
    if (s.before_steps & (1u << k)) sum += x.segment<2>(kFitStep0 + 2 * k);
  }
  return sum;
}

/// One reading's residual and (when J is given) its Jacobian at x; sets psi.
Eigen::Vector2d residualAt(const CompassFitProblem& p, const CompassFitSample& s,
                           const CompassFitVector& x, double& psi, FitJacobian* J) {
  const Turn t = turnSince(s.raw_since_rad, s.time_since_s, x);
  psi = x(kFitTheta) - p.declination_rad - t.rad;
  const double c = std::cos(psi), sn = std::sin(psi);
  const Eigen::Vector2d r =
      s.z - Eigen::Vector2d(x(kFitAmpX) * c + x(kFitOffX), x(kFitAmpY) * sn + x(kFitOffY)) -
      stepsOf(s, x);
  if (J) {
    J->setZero();
    const double hx_psi = -x(kFitAmpX) * sn, hy_psi = x(kFitAmpY) * c;
    // psi = theta - D - turn: d psi / d theta = 1, d psi / d q = -d turn / d q.
    const double dpsi[4] = {1.0, -t.d_bias, -t.d_scale, -t.d_rate};
    const int at[4] = {kFitTheta, kFitBias, kFitScale, kFitBiasRate};
    for (int k = 0; k < 4; ++k) {
      (*J)(0, at[k]) = hx_psi * dpsi[k];
      (*J)(1, at[k]) = hy_psi * dpsi[k];
    }
    (*J)(0, kFitOffX) = 1.0;
    (*J)(0, kFitAmpX) = c;
    (*J)(1, kFitOffY) = 1.0;
    (*J)(1, kFitAmpY) = sn;
    for (int k = 0; k < kCompassFitMaxSteps; ++k) {
      if (!(s.before_steps & (1u << k))) continue;
      (*J)(0, kFitStep0 + 2 * k) = 1.0;
      (*J)(1, kFitStep0 + 2 * k + 1) = 1.0;
    }
  }
  return r;
}

/// The priors' part of the cost, and of the normal matrix and gradient when given.
double addPriors(const CompassFitPriors& pr, const CompassFitVector& x, CompassFitMatrix* N,
                 CompassFitVector* g) {
  double cost = 0.0;
  for (int k = 1; k < kCompassFitSize; ++k) {
    const double d = x(k) - pr.mean(k);
    cost += d * d / pr.var(k);
    if (N) (*N)(k, k) += 1.0 / pr.var(k);
    if (g) (*g)(k) -= d / pr.var(k);
  }
  if (pr.heading) {
    const Turn t = turnSince(pr.heading_raw_since_rad, pr.heading_time_since_s, x);
    const double d = wrapPi(x(kFitTheta) - t.rad - pr.heading_rad);
    Eigen::Matrix<double, 1, kCompassFitSize> J = Eigen::Matrix<double, 1, kCompassFitSize>::Zero();
    J(kFitTheta) = 1.0;
    J(kFitBias) = -t.d_bias;
    J(kFitScale) = -t.d_scale;
    J(kFitBiasRate) = -t.d_rate;
    cost += d * d / pr.heading_var;
    if (N) *N += J.transpose() * J / pr.heading_var;
    if (g) *g -= J.transpose() * d / pr.heading_var;
  }
  return cost;
}

constexpr int kConsidered[1] = {kFitScale};
constexpr int kNumConsidered = 1;

/// The considered parameter (the gyro's scale) takes no step.
void holdConsidered(CompassFitMatrix& N, CompassFitVector& g) {
  for (int c : kConsidered) {
    N.row(c).setZero();
    N.col(c).setZero();
    N(c, c) = 1.0;
    g(c) = 0.0;
  }
}

/// The covariance of the estimated parameters with the considered ones' uncertainty carried
/// (a Schmidt "consider" covariance): N the information of the readings and the estimated
/// parameters' priors, V the considered parameters' prior variances.
///   C_aa = N_aa^-1 + K V K^T,  C_ac = -K V,  C_cc = V,   K = N_aa^-1 N_ac.
CompassFitMatrix considerCovariance(const CompassFitMatrix& N, const CompassFitPriors& pr) {
  using Cols = Eigen::Matrix<double, kCompassFitSize, kNumConsidered>;
  CompassFitMatrix Naa = N;
  Cols Nac = Cols::Zero();
  for (int k = 0; k < kNumConsidered; ++k) Nac.col(k) = N.col(kConsidered[k]);
  CompassFitVector g = CompassFitVector::Zero();
  holdConsidered(Naa, g);
  for (int k = 0; k < kNumConsidered; ++k) {
    for (int c : kConsidered) Nac(c, k) = 0.0;
  }
  CompassFitMatrix C = Naa.ldlt().solve(CompassFitMatrix::Identity());
  const Cols K = C * Nac;
  Eigen::Matrix<double, kNumConsidered, 1> V;
  for (int k = 0; k < kNumConsidered; ++k) V(k) = pr.var(kConsidered[k]);
  C += K * V.asDiagonal() * K.transpose();
  for (int k = 0; k < kNumConsidered; ++k) {
    const int c = kConsidered[k];
    C.col(c) = -K.col(k) * V(k);
    C.row(c) = C.col(c).transpose();
    C(c, c) = V(k);
  }
  return C;
}

/// How the readings' residuals are weighed: Cauchy (soft, to find the basin from afar) or
/// trimmed (a reading beyond the outlier gate costs the gate and pulls nothing: the final
/// solution and every comparison of costs).
enum class Loss { kCauchy, kTrimmed };

/// One pass over the readings: the robust cost and, when given, the reweighted normal matrix
/// and gradient.
double accumulate(const CompassFitProblem& p, const CompassFitConfig& cfg,
                  const CompassFitVector& x, Loss loss, CompassFitMatrix* N, CompassFitVector* g) {
  const double var = p.noise_sd * p.noise_sd;
  const double c2 = cfg.cauchy_chi2;
  double cost = 0.0;
  FitJacobian J;
  for (std::size_t i = 0; i < p.count; ++i) {
    double psi = 0.0;
    const Eigen::Vector2d r = residualAt(p, p.samples[i], x, psi, N ? &J : nullptr);
    const double chi2 = r.squaredNorm() / var;
    double w = 0.0;
    if (loss == Loss::kCauchy) {
      cost += c2 * std::log1p(chi2 / c2);
      w = 1.0 / (1.0 + chi2 / c2);
    } else {
      cost += std::min(chi2, cfg.outlier_chi2);
      w = chi2 <= cfg.outlier_chi2 ? 1.0 : 0.0;
    }
    if (!N || w == 0.0) continue;
    addInformation(J, r, w / var, *N, g);
  }
  return cost + addPriors(p.priors, x, N, g);
}

/// Gauss-Newton from x under one loss (reweighted at every step); returns the cost at the end.
double gaussNewton(const CompassFitProblem& p, const CompassFitConfig& cfg, Loss loss,
                   int iterations, CompassFitVector& x) {
  CompassFitMatrix N = CompassFitMatrix::Zero();
  CompassFitVector g = CompassFitVector::Zero();
  double cost = accumulate(p, cfg, x, loss, &N, &g);
  for (int it = 0; it < iterations; ++it) {
    holdConsidered(N, g);
    const CompassFitVector step = N.ldlt().solve(g);
    // The Newton decrement g^T step is what the step can gain (in chi-square units): below a
    // hundredth the fit has converged.
    if (!step.allFinite() || g.dot(step) < 1e-2) break;
    // A step that does not lower the cost is halved (the model is far from linear over a wide
    // prior); the full step's pass gives the next iteration's N and g.
    CompassFitVector trial = x + step;
    trial(kFitTheta) = wrapPi(trial(kFitTheta));
    CompassFitMatrix Nt = CompassFitMatrix::Zero();
    CompassFitVector gt = CompassFitVector::Zero();
    const double c = accumulate(p, cfg, trial, loss, &Nt, &gt);
    if (c < cost) {
      x = trial;
      cost = c;
      N = Nt;
      g = gt;
      continue;
    }
    bool accepted = false;
    double t = 0.5;
    for (int h = 0; h < 5 && !accepted; ++h, t *= 0.5) {
      trial = x + t * step;
      trial(kFitTheta) = wrapPi(trial(kFitTheta));
      const double ch = accumulate(p, cfg, trial, loss, nullptr, nullptr);
      if (ch < cost) {
        x = trial;
        accepted = true;
      }
    }
    if (!accepted) break;
    N.setZero();
    g.setZero();
    cost = accumulate(p, cfg, x, loss, &N, &g);
  }
  return cost;
}

/// Cauchy to find the basin, then trimmed to settle in it; returns the trimmed cost.
double refine(const CompassFitProblem& p, const CompassFitConfig& cfg, CompassFitVector& x) {
  gaussNewton(p, cfg, Loss::kCauchy, cfg.rounds * cfg.gauss_newton_iterations, x);
  return gaussNewton(p, cfg, Loss::kTrimmed, cfg.gauss_newton_iterations, x);
}

/// For one bias on the grid: per reading the part of psi that does not depend on theta, as its
/// cosine and sine, summed the ways the closed form needs (readings less their steps' priors).
struct BiasSums {
  double C = 0, S = 0, CC = 0, SS = 0, CS = 0;  ///< sums of cos d, sin d and their products
  double Czx = 0, Szx = 0, Czy = 0, Szy = 0;    ///< ... times the readings
  double zx = 0, zy = 0, zz_x = 0, zz_y = 0;
};

BiasSums biasSums(const CompassFitProblem& p, const CompassFitVector& x) {
  BiasSums b;
  for (std::size_t i = 0; i < p.count; ++i) {
    const CompassFitSample& s = p.samples[i];
    const double d = -p.declination_rad - turnSince(s.raw_since_rad, s.time_since_s, x).rad;
    const double c = std::cos(d), sn = std::sin(d);
    const Eigen::Vector2d z = s.z - stepsOf(s, x);
    b.C += c;
    b.S += sn;
    b.CC += c * c;
    b.SS += sn * sn;
    b.CS += c * sn;
    b.Czx += c * z.x();
    b.Szx += sn * z.x();
    b.Czy += c * z.y();
    b.Szy += sn * z.y();
    b.zx += z.x();
    b.zy += z.y();
    b.zz_x += z.x() * z.x();
    b.zz_y += z.y() * z.y();
  }
  return b;
}

/// The closed form of one axis: minimises sum (z - a u - m)^2 / var + priors over (a, m), from
/// the sums of u, u^2, u z, z and z^2; returns the cost and sets a, m.
double axisFit(double n, double su, double suu, double suz, double sz, double szz, double var,
               double a0, double va, double m0, double vm, double& a, double& m) {
  Eigen::Matrix2d N;
  N << suu / var + 1.0 / va, su / var, su / var, n / var + 1.0 / vm;
  const Eigen::Vector2d rhs(suz / var + a0 / va, sz / var + m0 / vm);
  const Eigen::Vector2d q = N.ldlt().solve(rhs);
  a = q(0);
  m = q(1);
  return szz / var + a0 * a0 / va + m0 * m0 / vm - q.dot(rhs);
}

/// The least-squares minimum over the grid of headings and biases (the other parameters but
/// the calibration at their priors).
CompassFitVector gridSearch(const CompassFitProblem& p, const CompassFitConfig& cfg) {
  const CompassFitPriors& pr = p.priors;
  const double var = p.noise_sd * p.noise_sd;
  const double n = static_cast<double>(p.count);
  CompassFitVector best = pr.mean;
  double best_cost = kInf;
  const int steps = static_cast<int>(std::lround(360.0 / cfg.heading_step_deg));
  for (int k = -cfg.bias_steps; k <= cfg.bias_steps; ++k) {
    CompassFitVector x = pr.mean;
    x(kFitBias) = pr.mean(kFitBias) + k * std::sqrt(pr.var(kFitBias));
    const BiasSums b = biasSums(p, x);
    for (int h = 0; h < steps; ++h) {
      const double theta = degToRad(h * cfg.heading_step_deg);
      const double ct = std::cos(theta), st = std::sin(theta);
      // cos(theta + d) = ct cos d - st sin d; sin(theta + d) = st cos d + ct sin d.
      const double su_x = ct * b.C - st * b.S;
      const double suu_x = ct * ct * b.CC - 2.0 * ct * st * b.CS + st * st * b.SS;
      const double suz_x = ct * b.Czx - st * b.Szx;
      const double su_y = st * b.C + ct * b.S;
      const double suu_y = st * st * b.CC + 2.0 * ct * st * b.CS + ct * ct * b.SS;
      const double suz_y = st * b.Czy + ct * b.Szy;
      double ax = 0, mx = 0, ay = 0, my = 0;
      double cost = axisFit(n, su_x, suu_x, suz_x, b.zx, b.zz_x, var, pr.mean(kFitAmpX),
                            pr.var(kFitAmpX), pr.mean(kFitOffX), pr.var(kFitOffX), ax, mx);
      cost += axisFit(n, su_y, suu_y, suz_y, b.zy, b.zz_y, var, pr.mean(kFitAmpY), pr.var(kFitAmpY),
                      pr.mean(kFitOffY), pr.var(kFitOffY), ay, my);
      if (!(ax > 0.0) || !(ay > 0.0)) continue;
      x(kFitTheta) = theta;
      x(kFitOffX) = mx;
      x(kFitOffY) = my;
      x(kFitAmpX) = ax;
      x(kFitAmpY) = ay;
      // The bias and heading priors (the calibration's are in the closed form).
      cost += std::pow(x(kFitBias) - pr.mean(kFitBias), 2) / pr.var(kFitBias);
      if (pr.heading) {
        const double turned = turnSince(pr.heading_raw_since_rad, pr.heading_time_since_s, x).rad;
        cost += std::pow(wrapPi(theta - turned - pr.heading_rad), 2) / pr.heading_var;
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = x;
      }
    }
  }
  return best;
}

/// No single stretch of readings may decide the fit: the covariance is the one the fit would
/// have without the block (readings within block_s of its first) whose loss widens the heading
/// most. One turn through a burst is
/// then no calibration until a second turn agrees; with many turns, losing one changes little.
/// `N`: the normal matrix of all inlying readings and the priors. Returns the covariance
/// (before the noise scaling), or N's inverse when there is a single block.
CompassFitMatrix leaveOneBlockOut(const CompassFitProblem& p, const CompassFitConfig& cfg,
                                  const CompassFit& fit, const CompassFitMatrix& N) {
  const CompassFitMatrix all = considerCovariance(N, p.priors);
  if (!(cfg.block_s > 0.0)) return all;
  const double var = p.noise_sd * p.noise_sd;
  CompassFitMatrix worst = all;
  double worst_var = all(kFitTheta, kFitTheta);
  std::size_t i = 0;
  FitJacobian J;
  int blocks = 0;
  while (i < p.count) {
    // One block: its information.
    CompassFitMatrix I = CompassFitMatrix::Zero();
    const double start = p.samples[i].time_since_s;  // oldest first: time_since_s falls
    std::size_t used = 0;
    for (; i < p.count && start - p.samples[i].time_since_s <= cfg.block_s; ++i) {
      if (fit.outlier[i]) continue;
      double psi = 0.0;
      const Eigen::Vector2d r = residualAt(p, p.samples[i], fit.x, psi, &J);
      addInformation(J, r, 1.0 / var, I, nullptr);
      ++used;
    }
    if (used == 0) continue;
    ++blocks;
    const CompassFitMatrix C = considerCovariance(N - I, p.priors);
    if (!C.allFinite()) continue;
    if (C(kFitTheta, kFitTheta) > worst_var) {
      worst_var = C(kFitTheta, kFitTheta);
      worst = C;
    }
  }
  return blocks > 1 ? worst : all;
}

/// The outliers, the covariance and the coverage of a converged fit.
CompassFit finish(const CompassFitProblem& p, const CompassFitConfig& cfg,
                  const CompassFitVector& x, double cost) {
  CompassFit fit;
  fit.x = x;
  fit.x(kFitTheta) = wrapPi(x(kFitTheta));
  fit.cost = cost;
  const double var = p.noise_sd * p.noise_sd;
  CompassFitMatrix N = CompassFitMatrix::Zero();
  CompassFitVector g = CompassFitVector::Zero();
  double inlier_chi2 = 0.0;
  FitJacobian J;
  for (std::size_t i = 0; i < p.count; ++i) {
    double psi = 0.0;
    const Eigen::Vector2d r = residualAt(p, p.samples[i], fit.x, psi, &J);
    const double chi2 = r.squaredNorm() / var;
    fit.psi_rad[i] = static_cast<float>(wrapTwoPi(psi));
    fit.outlier[i] = chi2 > cfg.outlier_chi2;
    if (fit.outlier[i]) {
      ++fit.outliers;
      continue;
    }
    ++fit.used;
    inlier_chi2 += chi2;
    addInformation(J, r, 1.0 / var, N, nullptr);
  }
  addPriors(p.priors, fit.x, &N, &g);
  if (fit.used < kMinReadings || !fit.x.allFinite() || !(fit.x(kFitAmpX) > 0.0) ||
      !(fit.x(kFitAmpY) > 0.0)) {
    return fit;
  }
  // Residuals larger than the stated noise: the data say the noise is larger.
  const double dof = std::max(1.0, 2.0 * static_cast<double>(fit.used) - 8.0);
  fit.covariance = leaveOneBlockOut(p, cfg, fit, N) * std::max(1.0, inlier_chi2 / dof);
  fit.covariance = 0.5 * (fit.covariance + fit.covariance.transpose());
  fit.ok = fit.covariance.allFinite() && fit.covariance.diagonal().minCoeff() > 0.0;
  return fit;
}

}  // namespace

double compassFitCost(const CompassFitProblem& p, const CompassFitConfig& cfg,
                      const CompassFitVector& x) {
  return accumulate(p, cfg, x, Loss::kTrimmed, nullptr, nullptr);
}

double compassPriorCost(const CompassFitPriors& priors, const CompassFitVector& x) {
  return addPriors(priors, x, nullptr, nullptr);
}

CompassFit fitCompass(const CompassFitProblem& p, const CompassFitConfig& cfg,
                      const CompassFitVector* warm_start, bool grid) {
  if (p.count < kMinReadings || !(p.noise_sd > 0.0)) return {};
  CompassFitVector best = CompassFitVector::Zero();
  double best_cost = kInf;
  if (warm_start && warm_start->allFinite()) {
    best = *warm_start;
    best_cost = refine(p, cfg, best);
  }
  if (grid || !warm_start) {
    CompassFitVector x = gridSearch(p, cfg);
    const double cost = refine(p, cfg, x);
    if (cost < best_cost) {
      best = x;
      best_cost = cost;
    }
  }
  if (!std::isfinite(best_cost)) return {};
  return finish(p, cfg, best, best_cost);
}

}  // namespace nav::fusion
