#include "nav/fusion/rts_smoother.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/process_model.hpp"

namespace nav::fusion {
namespace {

double ellipseMajorSd(const NavMatrix& P) {
  const Eigen::Matrix2d Pp = P.block<2, 2>(kEast, kEast);
  const double tr = Pp.trace();
  const double det = Pp.determinant();
  return std::sqrt(std::max(0.5 * tr + std::sqrt(std::max(0.25 * tr * tr - det, 0.0)), 0.0));
}

SmoothedState smoothedFrom(const NavVector& x, const NavMatrix& P, bool heading, bool position) {
  SmoothedState s;
  s.x = x;
  s.heading_sd_rad = std::sqrt(std::max(P(kTheta, kTheta), 0.0));
  s.position_sd_m = ellipseMajorSd(P);
  s.heading_known = heading;
  s.position_known = position;
  return s;
}

}  // namespace

RtsSmoother::Packed RtsSmoother::pack(const NavMatrix& P) {
  Packed p{};
  int k = 0;
  for (int i = 0; i < kNavStateSize; ++i) {
    for (int j = i; j < kNavStateSize; ++j) p[k++] = P(i, j);
  }
  return p;
}

NavMatrix RtsSmoother::unpack(const Packed& p) {
  NavMatrix P;
  int k = 0;
  for (int i = 0; i < kNavStateSize; ++i) {
    for (int j = i; j < kNavStateSize; ++j) P(i, j) = P(j, i) = p[k++];
  }
  return P;
}

void RtsSmoother::beforePredict(const NavFilter& filter) {
  if (nodes_.empty() || nodes_.back().closed) return;
  Node& n = nodes_.back();
  n.x_filt = filter.state();
  n.P_filt = pack(filter.covariance());
  n.heading_known = filter.headingKnown();
  n.position_known = filter.positionKnown();
  n.closed = true;
}

void RtsSmoother::afterPredict(double time_s, const MotionStep& step, const NavFilter& filter) {
  Node n;
  n.time_s = time_s;
  n.step = step;
  n.x_pred = filter.state();
  n.P_pred = pack(filter.covariance());
  n.F = filter.lastPropagation().F;
  n.chain_start = break_pending_ || nodes_.empty() || !nodes_.back().closed;
  n.x_filt = n.x_pred;
  n.P_filt = n.P_pred;
  n.heading_known = filter.headingKnown();
  n.position_known = filter.positionKnown();
  break_pending_ = false;
  nodes_.push_back(n);
}

void RtsSmoother::backwardStep(std::size_t k, NavVector& xs, NavMatrix& Ps) const {
  const Node& now = nodes_[k];
  const Node& next = nodes_[k + 1];
  const NavMatrix F = next.F.dense();
  const NavMatrix Pf = unpack(now.P_filt);
  NavMatrix Pp = unpack(next.P_pred);
  // States not yet started have zero variance: a tiny jitter keeps Pp invertible; their rows
  // of Pf are zero, so they get no gain.
  for (int i = 0; i < kNavStateSize; ++i) Pp(i, i) += 1e-12 * Pp(i, i) + 1e-300;
  NavMatrix CT = Pp.ldlt().solve(F * Pf);  // C^T = Pp^-1 F Pf
  CT.col(kCourseOffset).setZero();         // a consider state: the backward pass does not move it
  NavVector dx = xs - next.x_pred;
  dx(kTheta) = wrapPi(dx(kTheta));
  xs = now.x_filt + CT.transpose() * dx;
  xs(kTheta) = wrapPi(xs(kTheta));
  Ps = Pf + CT.transpose() * (Ps - unpack(next.P_pred)) * CT;
  Ps = (0.5 * (Ps + Ps.transpose())).eval();
}

std::vector<SmoothedState> RtsSmoother::smooth() const {
  std::vector<SmoothedState> out(nodes_.size());
  if (nodes_.empty()) return out;
  std::size_t k = nodes_.size();
  NavVector xs;
  NavMatrix Ps;
  while (k-- > 0) {
    const Node& n = nodes_[k];
    const bool segment_end = k + 1 == nodes_.size() || nodes_[k + 1].chain_start ||
                             !nodes_[k + 1].heading_known || !n.heading_known;
    if (segment_end) {
      xs = n.x_filt;
      Ps = unpack(n.P_filt);
    } else {
      backwardStep(k, xs, Ps);
    }
    out[k] = smoothedFrom(xs, Ps, n.heading_known, n.position_known);
  }
  // Carry heading and position back over the steps before the heading was known.
  std::size_t first = 0;
  for (std::size_t i = 0; i <= nodes_.size(); ++i) {
    if (i == nodes_.size() || (i > first && nodes_[i].chain_start)) {
      first = i;
      continue;
    }
    if (nodes_[i].heading_known && i > first && !nodes_[i - 1].heading_known) {
      carryBack(first, i, out);
    }
  }
  return out;
}

void RtsSmoother::carryBack(std::size_t first, std::size_t k0,
                            std::vector<SmoothedState>& out) const {
  const NavVector& ref = out[k0].x;
  const double bias_sd = std::sqrt(std::max(unpack(nodes_[k0].P_filt)(kGyroBias, kGyroBias), 0.0));
  double var_theta = out[k0].heading_sd_rad * out[k0].heading_sd_rad;
  double var_pos = out[k0].position_sd_m * out[k0].position_sd_m;
  for (std::size_t k = k0; k > first; --k) {
    const MotionStep& s = nodes_[k].step;  // the step from node k-1 to node k
    const NavVector& after = out[k].x;
    SmoothedState before = out[k - 1];
    before.x(kTheta) = after(kTheta);
    before.x(kEast) = after(kEast);
    before.x(kNorth) = after(kNorth);
    const double turn = s.still ? 0.0 : trueYawRate(ref, s.yaw_rate_rad_s) * s.dt_s;
    const double mid = after(kTheta) - 0.5 * turn;
    const double d = s.distance_m * s.plane_scale * ref(kOdoScale);
    before.x(kTheta) = wrapPi(after(kTheta) - turn);
    before.x(kEast) -= d * std::sin(mid);
    before.x(kNorth) -= d * std::cos(mid);
    var_theta +=
        std::pow(bias_sd * s.dt_s, 2) + std::pow(degToRad(process_.gyro.noise_dps) * s.dt_s, 2);
    var_pos += var_theta * d * d + std::pow(process_.odometer.distance_noise_frac * d, 2);
    before.heading_sd_rad = std::sqrt(var_theta);
    before.position_sd_m = std::sqrt(var_pos);
    before.heading_known = true;
    before.position_known = out[k0].position_known;
    out[k - 1] = before;
  }
}

}  // namespace nav::fusion
