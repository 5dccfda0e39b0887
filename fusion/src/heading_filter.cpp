#include "nav/fusion/heading_filter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {
constexpr double kMinAmpFrac = 0.05;  // semi-axes stay positive
constexpr double kMaxGyroScale = 0.2;
}  // namespace

HeadingFilter::HeadingFilter(const HeadingFilterConfig& cfg)
    : cfg_(cfg), declination_rad_(degToRad(cfg.declination_deg)), disturbance_(cfg.disturbance) {}

void HeadingFilter::setDeclinationDeg(double d) {
  cfg_.declination_deg = d;
  declination_rad_ = degToRad(d);
}

double HeadingFilter::amplitude() const {
  return std::max(0.5 * (std::abs(x_(kMagAmpX)) + std::abs(x_(kMagAmpY))), 1e-9);
}

bool HeadingFilter::offsetsKnown() const {
  const double lim = cfg_.calibrated_offset_sd_frac * amplitude();
  return compass_seen_ && P_(kMagOffX, kMagOffX) < lim * lim && P_(kMagOffY, kMagOffY) < lim * lim;
}

double HeadingFilter::headingDeg() const { return wrap360Deg(radToDeg(x_(kTheta))); }
double HeadingFilter::headingSdDeg() const { return radToDeg(std::sqrt(P_(kTheta, kTheta))); }
double HeadingFilter::gyroBiasDps() const { return radToDeg(x_(kGyroBias)); }
double HeadingFilter::gyroBiasRateDps2() const { return radToDeg(x_(kGyroBiasRate)); }

void HeadingFilter::propagateRankOne(int row, const HeadingVector& f) {
  // F = I + e_row f^T:  F P F^T = P + e_row g^T + g e_row^T + (f^T g) e_row e_row^T, g = P f.
  const HeadingVector g = P_ * f;
  const double c = f.dot(g);
  P_.row(row) += g.transpose();
  P_.col(row) += g;
  P_(row, row) += c;
}

void HeadingFilter::initializeHeading(double heading_deg, double sd_deg) {
  if (!initialized_) {
    const double bias_sd = degToRad(cfg_.initial_gyro_bias_sd_dps);
    P_(kGyroBias, kGyroBias) = bias_sd * bias_sd;
    if (cfg_.gyro_bias_rate_walk_dps2_sqrt_s > 0.0) {
      const double rate_sd = degToRad(cfg_.initial_gyro_bias_rate_sd_dps2);
      P_(kGyroBiasRate, kGyroBiasRate) = rate_sd * rate_sd;
    }
    if (cfg_.estimate_gyro_scale) {
      P_(kGyroScale, kGyroScale) = cfg_.initial_gyro_scale_sd * cfg_.initial_gyro_scale_sd;
    }
  }
  x_(kTheta) = wrapPi(degToRad(heading_deg));
  P_.row(kTheta).setZero();
  P_.col(kTheta).setZero();
  P_(kTheta, kTheta) = degToRad(sd_deg) * degToRad(sd_deg);
  initialized_ = true;
  external_heading_ = true;
}

void HeadingFilter::setGyroBias(double bias_dps, double sd_dps) {
  x_(kGyroBias) = degToRad(bias_dps);
  P_.row(kGyroBias).setZero();
  P_.col(kGyroBias).setZero();
  P_(kGyroBias, kGyroBias) = degToRad(sd_dps) * degToRad(sd_dps);
}

void HeadingFilter::setGyroScale(double scale_error, double sd) {
  if (!cfg_.estimate_gyro_scale) return;
  x_(kGyroScale) = scale_error;
  P_.row(kGyroScale).setZero();
  P_.col(kGyroScale).setZero();
  P_(kGyroScale, kGyroScale) = sd * sd;
}

void HeadingFilter::setCompassCalibration(double off_x, double off_y, double amp_x, double amp_y,
                                          double offset_sd, double amp_sd) {
  x_(kMagOffX) = off_x;
  x_(kMagOffY) = off_y;
  x_(kMagAmpX) = amp_x;
  x_(kMagAmpY) = amp_y;
  for (int i = kMagOffX; i <= kMagAmpY; ++i) {
    P_.row(i).setZero();
    P_.col(i).setZero();
    const double sd = i <= kMagOffY ? offset_sd : amp_sd;
    P_(i, i) = sd * sd;
  }
  compass_seen_ = true;
  coverage_ok_ = true;  // a saved calibration was observed on an earlier drive
}

void HeadingFilter::initializeFromCompass(double mag_x, double mag_y) {
  // Default calibration: no body magnetization, a circle through the first reading.
  const double amp = std::max(std::hypot(mag_x, mag_y), 1e-9);
  x_(kMagOffX) = 0.0;
  x_(kMagOffY) = 0.0;
  x_(kMagAmpX) = amp;
  x_(kMagAmpY) = amp;
  const double off_sd = cfg_.initial_mag_offset_sd_frac * amp;
  const double amp_sd = cfg_.initial_mag_amp_sd_frac * amp;
  for (int i = kMagOffX; i <= kMagAmpY; ++i) {
    P_.row(i).setZero();
    P_.col(i).setZero();
  }
  P_(kMagOffX, kMagOffX) = P_(kMagOffY, kMagOffY) = off_sd * off_sd;
  P_(kMagAmpX, kMagAmpX) = P_(kMagAmpY, kMagAmpY) = amp_sd * amp_sd;
  compass_seen_ = true;
  coverage_ok_ = false;
  sectors_.fill(false);
  sectors_seen_ = 0;
  if (!initialized_) {
    // eq. 3 with the default calibration, plus declination. The heading's error is the
    // calibration's error seen through atan2: J = d theta / d[mx, my, ax, ay] at the default,
    // so P_theta,cal = J P_cal and the heading stays honestly uncertain until turns make the
    // calibration observable.
    const double psi_m = std::atan2(mag_y, mag_x);
    initializeHeading(radToDeg(psi_m + declination_rad_), 0.0);
    external_heading_ = false;
    const double u = mag_x / amp, v = mag_y / amp;  // u^2 + v^2 = 1
    Eigen::Matrix<double, 1, 4> J;
    J << v / amp, -u / amp, u * v / amp, -u * v / amp;
    const Eigen::Matrix4d Pc = P_.block<4, 4>(kMagOffX, kMagOffX);
    const Eigen::Matrix<double, 1, 4> JPc = J * Pc;
    P_.block<1, 4>(kTheta, kMagOffX) = JPc;
    P_.block<4, 1>(kMagOffX, kTheta) = JPc.transpose();
    const double noise = cfg_.compass_noise_frac;  // rad, as a fraction of the radius
    P_(kTheta, kTheta) = JPc.dot(J) + noise * noise;
  }
}

void HeadingFilter::reopenOffsets() {
  const double off_sd = cfg_.initial_mag_offset_sd_frac * amplitude();
  P_.row(kMagOffX).setZero();
  P_.col(kMagOffX).setZero();
  P_.row(kMagOffY).setZero();
  P_.col(kMagOffY).setZero();
  P_(kMagOffX, kMagOffX) = P_(kMagOffY, kMagOffY) = off_sd * off_sd;
}

void HeadingFilter::restartCalibration() {
  const double amp = amplitude();
  const double amp_sd = cfg_.initial_mag_amp_sd_frac * amp;
  reopenOffsets();
  for (int i : {kMagAmpX, kMagAmpY}) {
    P_.row(i).setZero();
    P_.col(i).setZero();
    P_(i, i) = amp_sd * amp_sd;
  }
  coverage_ok_ = false;
  sectors_.fill(false);
  sectors_seen_ = 0;
  disturbance_.reset();
  ++counters_.compass_recalibrations;
}

void HeadingFilter::markSector(double magnetic_heading_rad) {
  const auto i =
      static_cast<std::size_t>(std::floor(wrapTwoPi(magnetic_heading_rad) / (kPi / 6.0))) % 12;
  if (!sectors_[i]) {
    sectors_[i] = true;
    ++sectors_seen_;
  }
  if (sectors_seen_ >= cfg_.calibration_sectors) coverage_ok_ = true;
}

void HeadingFilter::clampState() {
  x_(kTheta) = wrapPi(x_(kTheta));
  const double amp = amplitude();
  x_(kMagAmpX) = std::max(x_(kMagAmpX), kMinAmpFrac * amp);
  x_(kMagAmpY) = std::max(x_(kMagAmpY), kMinAmpFrac * amp);
  x_(kGyroScale) = std::clamp(x_(kGyroScale), -kMaxGyroScale, kMaxGyroScale);
}

void HeadingFilter::predict(double dt_s, double yaw_rate_dps, bool stationary) {
  ++counters_.predictions;
  if (!initialized_ || !(dt_s > 0.0)) return;
  const double w_meas = degToRad(yaw_rate_dps);
  if (dt_s > cfg_.max_gyro_dt_s) {
    // A gap: the turn during it is unknown. Widen the heading by the turn the last rate implies.
    ++counters_.gyro_gaps;
    const double unknown = 0.5 * std::abs(w_meas) * dt_s + degToRad(1.0);
    P_(kTheta, kTheta) += unknown * unknown;
    return;
  }

  if (stationary) {
    // Zero-rate update: at standstill the gyro reads its bias.
    ++counters_.zero_rate_updates;
    const double r = degToRad(cfg_.zero_rate_sd_dps);
    applyScalarUpdate(kGyroBias, w_meas - x_(kGyroBias), r * r);
  }

  // Bias drift (extension of eq. 6): b(n+1) = b(n) + T db(n).
  if (cfg_.gyro_bias_rate_walk_dps2_sqrt_s > 0.0) {
    x_(kGyroBias) += x_(kGyroBiasRate) * dt_s;
    HeadingVector fb = HeadingVector::Zero();
    fb(kGyroBiasRate) = dt_s;
    propagateRankOne(kGyroBias, fb);
    const double qd = degToRad(cfg_.gyro_bias_rate_walk_dps2_sqrt_s);
    P_(kGyroBiasRate, kGyroBiasRate) += qd * qd * dt_s;
  }
  // eq. 17: theta(n+1) = theta(n) + (Omega_o - b) T, with the optional scale error of eq. 4.
  // F = I + e_theta f^T, so F P F^T is updated in O(n).
  const double scale = cfg_.estimate_gyro_scale ? 1.0 + x_(kGyroScale) : 1.0;
  const double w_corr = w_meas - x_(kGyroBias);
  HeadingVector f = HeadingVector::Zero();
  if (!stationary) {
    x_(kTheta) = wrapPi(x_(kTheta) + w_corr * scale * dt_s);
    gyro_angle_rad_ += w_corr * scale * dt_s;
    f(kGyroBias) = -scale * dt_s;
    if (cfg_.estimate_gyro_scale) f(kGyroScale) = w_corr * dt_s;
  }
  propagateRankOne(kTheta, f);

  // Process noise Q (diagonal).
  const double gyro_noise = degToRad(cfg_.gyro_noise_dps) * dt_s;
  const double walk = degToRad(cfg_.heading_walk_dps_sqrt_hz);
  const double bias_walk = degToRad(cfg_.gyro_bias_walk_dps_sqrt_s);
  if (!stationary) P_(kTheta, kTheta) += gyro_noise * gyro_noise + walk * walk * dt_s;
  P_(kGyroBias, kGyroBias) += bias_walk * bias_walk * dt_s;
  if (!stationary && compass_seen_) {
    // Calibration drifts only while driving; at standstill it must not wander.
    const double amp = amplitude();
    const double qm = cfg_.mag_offset_walk_frac_sqrt_s * amp;
    const double qa = cfg_.mag_amp_walk_frac_sqrt_s * amp;
    P_(kMagOffX, kMagOffX) += qm * qm * dt_s;
    P_(kMagOffY, kMagOffY) += qm * qm * dt_s;
    P_(kMagAmpX, kMagAmpX) += qa * qa * dt_s;
    P_(kMagAmpY, kMagAmpY) += qa * qa * dt_s;
  }
  if (cfg_.estimate_gyro_scale && !stationary) {
    P_(kGyroScale, kGyroScale) += cfg_.gyro_scale_walk_sqrt_s * cfg_.gyro_scale_walk_sqrt_s * dt_s;
  }
}

template <int M>
void HeadingFilter::applyUpdate(const Eigen::Matrix<double, M, 1>& innovation,
                                const Eigen::Matrix<double, M, kHeadingStateSize>& HP,
                                const Eigen::Matrix<double, M, M>& S, bool calibration_only) {
  Eigen::Matrix<double, kHeadingStateSize, M> K = HP.transpose() * S.inverse();
  if (calibration_only) {
    // Schmidt ("consider") update: the heading and gyro states are not moved by this reading.
    K.row(kTheta).setZero();
    K.row(kGyroBias).setZero();
    K.row(kGyroScale).setZero();
    K.row(kGyroBiasRate).setZero();
  }
  x_ += K * innovation;
  // Joseph form, expanded: (I-KH) P (I-KH)^T + K R K^T = P - K HP - (K HP)^T + K S K^T.
  // It holds for any gain, including the Schmidt gain above. With the optimal gain
  // K HP = K S K^T, and it reduces exactly to P - K S K^T, which is cheaper and symmetric.
  const Eigen::Matrix<double, kHeadingStateSize, M> KS = K * S;
  if (calibration_only) {
    const HeadingMatrix KHP = K * HP;
    P_ += KS * K.transpose() - KHP - KHP.transpose();
  } else {
    P_.noalias() -= KS * K.transpose();
  }
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  clampState();
}

void HeadingFilter::applyScalarUpdate(int index, double innovation, double r) {
  const Eigen::Matrix<double, 1, kHeadingStateSize> HP = P_.row(index);
  applyUpdate<1>(Eigen::Matrix<double, 1, 1>(innovation), HP,
                 Eigen::Matrix<double, 1, 1>(HP(0, index) + r), false);
}

MeasurementStatus HeadingFilter::updateCompass(double time_s, double mag_x, double mag_y) {
  if (!std::isfinite(mag_x) || !std::isfinite(mag_y) || (mag_x == 0.0 && mag_y == 0.0)) {
    return MeasurementStatus::kRejectedInvalid;
  }
  if (!compass_seen_) {
    const bool was_initialized = initialized_;
    initializeFromCompass(mag_x, mag_y);
    if (!was_initialized) return MeasurementStatus::kInitialized;
  }

  const double psi_m = x_(kTheta) - declination_rad_;
  const double c = std::cos(psi_m);
  const double s = std::sin(psi_m);
  // eqs. 18-19: Vx = rx Hi cos(theta) + mx, Vy = ry Hi sin(theta) + my.
  const Eigen::Vector2d z(mag_x, mag_y);
  const Eigen::Vector2d h(x_(kMagAmpX) * c + x_(kMagOffX), x_(kMagAmpY) * s + x_(kMagOffY));
  // Jacobian rows: dVx = -ax sin dtheta + dmx + cos dax; dVy = ay cos dtheta + dmy + sin day.
  const double hx_theta = -x_(kMagAmpX) * s;
  const double hy_theta = x_(kMagAmpY) * c;
  Eigen::Matrix<double, 2, kHeadingStateSize> HP;
  HP.row(0) = hx_theta * P_.row(kTheta) + P_.row(kMagOffX) + c * P_.row(kMagAmpX);
  HP.row(1) = hy_theta * P_.row(kTheta) + P_.row(kMagOffY) + s * P_.row(kMagAmpY);
  auto hpht = [&](int i, double h_theta_j, int off_j, double h_amp_j, int amp_j) {
    return HP(i, kTheta) * h_theta_j + HP(i, off_j) + HP(i, amp_j) * h_amp_j;
  };
  const double sigma = cfg_.compass_noise_frac * amplitude();
  const bool calibrated = compassCalibrated();
  const double r_sigma = calibrated ? sigma : sigma * cfg_.uncalibrated_noise_factor;
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * (r_sigma * r_sigma);

  const Eigen::Vector2d y = z - h;
  Eigen::Matrix2d S;
  S(0, 0) = hpht(0, hx_theta, kMagOffX, c, kMagAmpX) + R(0, 0);
  S(0, 1) = hpht(0, hy_theta, kMagOffY, s, kMagAmpY);
  S(1, 0) = S(0, 1);
  S(1, 1) = hpht(1, hy_theta, kMagOffY, s, kMagAmpY) + R(1, 1);
  const double d2 = y.dot(S.inverse() * y);
  bool magnitude_ok = true;
  if (calibrated) {
    const double rx = (mag_x - x_(kMagOffX)) / x_(kMagAmpX);
    const double ry = (mag_y - x_(kMagOffY)) / x_(kMagAmpY);
    magnitude_ok = std::abs(std::sqrt(rx * rx + ry * ry) - 1.0) <= cfg_.magnitude_gate_frac;
  }

  // Magnetic disturbances and body-magnetization changes, from jumps the rotation can't explain.
  if (calibrated) {
    const CompassDisturbanceDetector::Model model{
        psi_m,
        c,
        s,
        x_(kMagAmpX),
        x_(kMagAmpY),
        sigma,
        std::sqrt(std::max(P_(kMagAmpX, kMagAmpX), P_(kMagAmpY, kMagAmpY))),
        std::sqrt(P_(kTheta, kTheta))};
    switch (disturbance_.update(time_s, z, gyro_angle_rad_, model)) {
      case CompassDisturbanceDetector::Verdict::kDisturbed:
        if (magnitude_ok && d2 <= cfg_.compass_gate_chi2) {
          disturbance_.endDisturbance(time_s, z, gyro_angle_rad_);  // fits the model again
          break;
        }
        ++counters_.compass_rejected_disturbance;
        return MeasurementStatus::kRejectedDisturbance;
      case CompassDisturbanceDetector::Verdict::kMagnetizationChange:
        if (last_relearn_s_ >= 0.0 && time_s - last_relearn_s_ < cfg_.relearn_min_interval_s) {
          // Shifts one after another are no magnet: the calibration itself is off. Learn it
          // again from turns while the gyro (and the GPS course) carry the heading.
          restartCalibration();
          last_relearn_s_ = -1.0;
          first_gate_reject_s_ = -1.0;
          return MeasurementStatus::kCalibrationOnly;
        }
        last_relearn_s_ = time_s;
        // The new magnetization is the old one plus the shift of the last seconds.
        x_(kMagOffX) += disturbance_.persistentShift()(0);
        x_(kMagOffY) += disturbance_.persistentShift()(1);
        for (int i : {kMagOffX, kMagOffY}) {
          P_.row(i).setZero();
          P_.col(i).setZero();
          P_(i, i) = 4.0 * sigma * sigma;
        }
        ++counters_.compass_relearned;
        first_gate_reject_s_ = -1.0;
        return MeasurementStatus::kCalibrationOnly;
      case CompassDisturbanceDetector::Verdict::kClean:
        break;
    }
  }

  if (!calibrated && std::abs(gyro_angle_rad_ - gyro_angle_at_fusion_rad_) <
                         degToRad(cfg_.uncalibrated_min_turn_deg)) {
    ++counters_.compass_held_unobservable;
    return MeasurementStatus::kHeldUnobservable;
  }
  const bool steer_heading = calibrated || !external_heading_;
  auto reject = [&](MeasurementStatus why) {
    if (why == MeasurementStatus::kRejectedGate) ++counters_.compass_rejected_gate;
    if (why == MeasurementStatus::kRejectedMagnitude) ++counters_.compass_rejected_magnitude;
    if (first_gate_reject_s_ < 0.0) {
      first_gate_reject_s_ = time_s;
    } else if (time_s - first_gate_reject_s_ > cfg_.recalibrate_after_s) {
      restartCalibration();  // the gyro holds the heading while the compass is learned again
      first_gate_reject_s_ = -1.0;
    }
    return why;
  };
  if (!magnitude_ok) return reject(MeasurementStatus::kRejectedMagnitude);
  if (steer_heading && d2 > cfg_.compass_gate_chi2) return reject(MeasurementStatus::kRejectedGate);
  first_gate_reject_s_ = -1.0;
  applyUpdate<2>(y, HP, S, !steer_heading);
  gyro_angle_at_fusion_rad_ = gyro_angle_rad_;
  markSector(x_(kTheta) - declination_rad_);
  if (compassCalibrated() && counters_.calibrated_at_s < 0.0) counters_.calibrated_at_s = time_s;
  if (steer_heading) {
    ++counters_.compass_fused;
    return MeasurementStatus::kFused;
  }
  ++counters_.compass_calibration_only;
  return MeasurementStatus::kCalibrationOnly;
}

MeasurementStatus HeadingFilter::updateGpsCourse(double course_deg, double speed_mps,
                                                 bool reverse) {
  if (!std::isfinite(course_deg) || !std::isfinite(speed_mps) ||
      speed_mps < cfg_.gps_course_min_speed_mps) {
    return MeasurementStatus::kRejectedInvalid;
  }
  const double sd_deg =
      std::max(cfg_.gps_course_min_sd_deg, radToDeg(std::atan2(cfg_.gps_speed_sd_mps, speed_mps)));
  const double heading_deg = course_deg + (reverse ? 180.0 : 0.0);
  if (!initialized_) {
    initializeHeading(heading_deg, sd_deg);
    ++counters_.heading_resets;
    return MeasurementStatus::kInitialized;
  }
  if (!external_heading_) {
    // The heading so far rests on the compass alone. If the course contradicts it, the compass
    // calibration was wrong: restart the heading from the course and learn the compass again.
    const double y = wrapPi(degToRad(heading_deg) - x_(kTheta));
    const double S = P_(kTheta, kTheta) + degToRad(sd_deg) * degToRad(sd_deg);
    if (y * y / S > cfg_.gps_course_gate_chi2) {
      initializeHeading(heading_deg, sd_deg);
      coverage_ok_ = false;
      sectors_.fill(false);
      sectors_seen_ = 0;
      reopenOffsets();
      ++counters_.heading_resets;
      return MeasurementStatus::kInitialized;
    }
  }
  const MeasurementStatus st = updateHeading(heading_deg, sd_deg);
  if (st == MeasurementStatus::kFused) {
    ++counters_.course_fused;
    course_rejections_ = 0;
    return st;
  }
  ++counters_.course_rejected;
  if (st == MeasurementStatus::kRejectedGate &&
      ++course_rejections_ >= cfg_.course_rejections_to_reset) {
    // The course, independent of magnetics, disagrees again and again: trust it, and learn the
    // compass's offsets again rather than stay locked on a wrong heading.
    initializeHeading(heading_deg, sd_deg);
    if (compass_seen_) restartCalibration();
    ++counters_.heading_resets;
    course_rejections_ = 0;
    return MeasurementStatus::kInitialized;
  }
  return st;
}

MeasurementStatus HeadingFilter::updateHeading(double heading_deg, double sd_deg) {
  if (!std::isfinite(heading_deg) || !(sd_deg > 0.0)) return MeasurementStatus::kRejectedInvalid;
  if (!initialized_) return MeasurementStatus::kNotInitialized;
  const double r = degToRad(sd_deg);
  const double y = wrapPi(degToRad(heading_deg) - x_(kTheta));
  const double S = P_(kTheta, kTheta) + r * r;
  if (y * y / S > cfg_.gps_course_gate_chi2) return MeasurementStatus::kRejectedGate;
  applyScalarUpdate(kTheta, y, r * r);
  external_heading_ = true;
  return MeasurementStatus::kFused;
}

void HeadingFilter::resetClock() {
  disturbance_.reset();
  first_gate_reject_s_ = -1.0;
  last_relearn_s_ = -1.0;
}

void HeadingFilter::widenHeading(double sd_deg) {
  if (!initialized_ || !(sd_deg > 0.0)) return;
  const double sd = degToRad(sd_deg);
  P_(kTheta, kTheta) += sd * sd;
}

}  // namespace nav::fusion
