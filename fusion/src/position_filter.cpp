#include "nav/fusion/position_filter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace nav::fusion {

PositionFilter::PositionFilter(const PositionFilterConfig& cfg) : cfg_(cfg) {
  P_(kOdoScale, kOdoScale) = cfg_.initial_odo_scale_sd * cfg_.initial_odo_scale_sd;
}

void PositionFilter::initialize(const EastNorth& p, double sd_m) {
  x_(kEast) = p.east_m;
  x_(kNorth) = p.north_m;
  P_.topLeftCorner<2, 2>().setZero();
  P_.block<2, 1>(0, kOdoScale).setZero();
  P_.block<1, 2>(kOdoScale, 0).setZero();
  P_(kEast, kEast) = P_(kNorth, kNorth) = sd_m * sd_m;
  initialized_ = true;
  distance_since_fix_m_ = 0.0;
}

double PositionFilter::positionSdM() const {
  const Eigen::Matrix2d Pp = P_.topLeftCorner<2, 2>();
  const double tr = Pp.trace();
  const double det = Pp.determinant();
  const double l_max = 0.5 * tr + std::sqrt(std::max(0.25 * tr * tr - det, 0.0));
  return std::sqrt(std::max(l_max, 0.0));
}

void PositionFilter::inflate(double sd_m) {
  if (!initialized_ || !(sd_m > 0.0)) return;
  P_(kEast, kEast) += sd_m * sd_m;
  P_(kNorth, kNorth) += sd_m * sd_m;
}

void PositionFilter::predict(double distance_m, double heading_rad, double heading_var_rad2,
                             double dt_s) {
  if (!initialized_) return;
  const double s = x_(kOdoScale);
  const double se = std::sin(heading_rad), ce = std::cos(heading_rad);
  x_(kEast) += s * distance_m * se;
  x_(kNorth) += s * distance_m * ce;
  // F = I + [d sin; d cos; 0] e_scale^T.
  PositionMatrix F = PositionMatrix::Identity();
  F(kEast, kOdoScale) = distance_m * se;
  F(kNorth, kOdoScale) = distance_m * ce;
  P_ = (F * P_ * F.transpose()).eval();
  // Along track: distance noise. Across: the heading error, which is nearly constant over a
  // stretch, so its effect grows linearly with the distance since the last fix: the variance
  // increment is d(D^2 var) = 2 D dD var.
  const double d = std::abs(distance_m) * s;
  const double along = cfg_.distance_noise_frac * d;
  const double across_var = (2.0 * distance_since_fix_m_ * d + d * d) * heading_var_rad2;
  distance_since_fix_m_ += d;
  const Eigen::Vector2d u(se, ce), v(ce, -se);
  P_.topLeftCorner<2, 2>() += along * along * u * u.transpose() + across_var * v * v.transpose();
  if (d > 0.0) {
    const double q = cfg_.position_walk_m_sqrt_s * cfg_.position_walk_m_sqrt_s * dt_s;
    P_(kEast, kEast) += q;
    P_(kNorth, kNorth) += q;
  }
  P_(kOdoScale, kOdoScale) += cfg_.odo_scale_walk_sqrt_s * cfg_.odo_scale_walk_sqrt_s * dt_s;
}

MeasurementStatus PositionFilter::updateGps(const EastNorth& p, double sigma_m) {
  if (!std::isfinite(p.east_m) || !std::isfinite(p.north_m) || !(sigma_m > 0.0)) {
    return MeasurementStatus::kRejectedInvalid;
  }
  if (!initialized_) {
    initialize(p, sigma_m);
    return MeasurementStatus::kInitialized;
  }
  const Eigen::Vector2d y(p.east_m - x_(kEast), p.north_m - x_(kNorth));
  if (fusePosition(y, sigma_m) == MeasurementStatus::kRejectedGate) {
    ++counters_.gps_rejected_outlier;
    if (++consecutive_rejections_ < cfg_.gps_reset_after_rejections) {
      return MeasurementStatus::kRejectedGate;
    }
    // GPS has disagreed for a while: dead reckoning is what went wrong.
    ++counters_.gps_resets;
    consecutive_rejections_ = 0;
    initialize(p, sigma_m);
    return MeasurementStatus::kInitialized;
  }
  consecutive_rejections_ = 0;
  distance_since_fix_m_ = 0.0;
  ++counters_.gps_fused;
  return MeasurementStatus::kFused;
}

MeasurementStatus PositionFilter::updateOffset(const Eigen::Vector2d& correction, double sd_m) {
  if (!initialized_ || !correction.allFinite() || !(sd_m > 0.0)) {
    return MeasurementStatus::kRejectedInvalid;
  }
  const MeasurementStatus st = fusePosition(correction, sd_m);
  if (st == MeasurementStatus::kFused) distance_since_fix_m_ = 0.0;
  return st;
}

MeasurementStatus PositionFilter::fusePosition(const Eigen::Vector2d& y, double sd_m) {
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sd_m * sd_m;
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
  if (y.dot(S.ldlt().solve(y)) > cfg_.gps_gate_chi2) return MeasurementStatus::kRejectedGate;
  // H = [I2 0]; K = P H^T S^-1; Joseph form.
  const Eigen::Matrix<double, 3, 2> PHt = P_.leftCols<2>();
  const Eigen::Matrix<double, 3, 2> K = PHt * S.inverse();
  x_ += K * y;
  Eigen::Matrix<double, 2, 3> H = Eigen::Matrix<double, 2, 3>::Zero();
  H(0, kEast) = H(1, kNorth) = 1.0;
  const PositionMatrix A = PositionMatrix::Identity() - K * H;
  P_ = (A * P_ * A.transpose() + K * R * K.transpose()).eval();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return MeasurementStatus::kFused;
}

MeasurementStatus PositionFilter::updateAcrossRoad(const EastNorth& on_road,
                                                   double road_bearing_rad, double sd_m) {
  if (!initialized_ || !std::isfinite(on_road.east_m) || !(sd_m > 0.0)) {
    return MeasurementStatus::kRejectedInvalid;
  }
  // h = n . (p - on_road) with n the road's right normal (cos b, -sin b); measured 0.
  Eigen::Matrix<double, 1, 3> H = Eigen::Matrix<double, 1, 3>::Zero();
  H(0, kEast) = std::cos(road_bearing_rad);
  H(0, kNorth) = -std::sin(road_bearing_rad);
  const double y =
      -(H(0, kEast) * (x_(kEast) - on_road.east_m) + H(0, kNorth) * (x_(kNorth) - on_road.north_m));
  const double r = sd_m * sd_m;
  const PositionVector PHt = P_ * H.transpose();
  const double S = H.dot(PHt) + r;
  if (y * y / S > cfg_.gps_gate_chi2) return MeasurementStatus::kRejectedGate;
  const PositionVector K = PHt / S;
  x_ += K * y;
  const PositionMatrix A = PositionMatrix::Identity() - K * H;
  P_ = (A * P_ * A.transpose() + K * r * K.transpose()).eval();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return MeasurementStatus::kFused;
}

MeasurementStatus PositionFilter::updateGpsSpeed(double gps_speed_mps, double measured_speed_mps) {
  if (!std::isfinite(gps_speed_mps) || !std::isfinite(measured_speed_mps) ||
      gps_speed_mps < cfg_.gps_speed_min_mps || measured_speed_mps < cfg_.gps_speed_min_mps) {
    return MeasurementStatus::kRejectedInvalid;
  }
  // z = scale * measured speed; H = [0 0 measured].
  const double y = gps_speed_mps - x_(kOdoScale) * measured_speed_mps;
  const double r = cfg_.gps_speed_sd_mps * cfg_.gps_speed_sd_mps;
  const PositionVector PHt = P_.col(kOdoScale) * measured_speed_mps;
  const double S = measured_speed_mps * PHt(kOdoScale) + r;
  if (y * y / S > cfg_.gps_speed_gate_chi2) {
    ++counters_.gps_speed_rejected;
    return MeasurementStatus::kRejectedGate;
  }
  const PositionVector K = PHt / S;
  x_ += K * y;
  Eigen::Matrix<double, 1, 3> H = Eigen::Matrix<double, 1, 3>::Zero();
  H(0, kOdoScale) = measured_speed_mps;
  const PositionMatrix A = PositionMatrix::Identity() - K * H;
  P_ = (A * P_ * A.transpose() + K * r * K.transpose()).eval();
  ++counters_.gps_speed_fused;
  return MeasurementStatus::kFused;
}

}  // namespace nav::fusion
