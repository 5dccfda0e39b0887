#include "nav/fusion/nav_filter.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/compass_model.hpp"
#include "nav/fusion/state_starts.hpp"

namespace nav::fusion {
namespace {
constexpr double kMinAmpFrac = 0.05;  // semi-axes stay positive
constexpr double kMaxGyroScale = 0.2;
constexpr double kMinOdoScale = 0.5, kMaxOdoScale = 1.5;
}  // namespace

NavFilter::NavFilter(const ProcessConfig& cfg) : cfg_(cfg) {
  x_(kOdoScale) = 1.0;
  active_.gyro_scale = cfg.gyro.estimate_scale;
  active_.bias_rate = cfg.gyro.bias_rate_walk_dps2_sqrt_s > 0.0;
  P_(kGyroBias, kGyroBias) = std::pow(degToRad(cfg.gyro.initial_bias_sd_dps), 2);
  if (active_.bias_rate) {
    P_(kGyroBiasRate, kGyroBiasRate) = std::pow(degToRad(cfg.gyro.initial_bias_rate_sd_dps2), 2);
  }
  if (active_.gyro_scale) P_(kGyroScale, kGyroScale) = std::pow(cfg.gyro.initial_scale_sd, 2);
  P_(kOdoScale, kOdoScale) = std::pow(cfg.odometer.initial_scale_sd, 2);
  P_(kCourseOffset, kCourseOffset) = std::pow(degToRad(cfg.vehicle.course_offset_sd_deg), 2);
}

StateMask NavFilter::inactive() const {
  StateMask m = StateMask::consider();
  if (!active_.heading) m = m.with(StateMask::of({kTheta}));
  if (!active_.compass) m = m.with(StateMask::compassCalibration());
  if (!active_.gyro_scale) m = m.with(StateMask::of({kGyroScale}));
  if (!active_.bias_rate) m = m.with(StateMask::of({kGyroBiasRate}));
  if (!active_.position) m = m.with(StateMask::of({kEast, kNorth, kGpsBiasEast, kGpsBiasNorth}));
  return m;
}

void NavFilter::predict(const MotionStep& step) {
  last_ = propagate(x_, step, active_, cfg_, gps_bias_var_m2_);
  rotation_rad_ += last_.turn_rad;
  if (step.dt_s > 0.0) {
    raw_rotation_rad_ += step.yaw_rate_rad_s * step.dt_s;
    elapsed_s_ += step.dt_s;
  }
  propagateCovariance(P_, last_);
  checkHealth(++predicts_ % kFullCheckInterval == 0);
}

void NavFilter::start(const StateStart& s) {
  for (int a = 0; a < s.started; ++a) {
    P_.row(s.index[a]).setZero();
    P_.col(s.index[a]).setZero();
  }
  for (int a = 0; a < s.count; ++a) {
    if (a < s.started) x_(s.index[a]) = s.value(a);
    for (int b = 0; b < s.count; ++b) {
      if (a < s.started || b < s.started) P_(s.index[a], s.index[b]) = s.covariance(a, b);
    }
  }
  if (s.activates_heading) active_.heading = true;
  if (s.activates_position) active_.position = true;
  if (s.activates_compass) active_.compass = true;
  clampState();
}

void NavFilter::startHeading(double theta_rad, double var_rad2) {
  start(headingStart(theta_rad, var_rad2));
}

void NavFilter::startPosition(double east_m, double north_m, double sd_m) {
  start(positionStart(east_m, north_m, sd_m, gps_bias_var_m2_));
}

void NavFilter::deactivateCompass() {
  for (int i = kMagOffX; i <= kMagAmpY; ++i) {
    P_.row(i).setZero();
    P_.col(i).setZero();
  }
  active_.compass = false;
}

void NavFilter::widen(const Widening& w) {
  if (w.kind == Widening::Kind::kBiasHistory) {
    widenBiasHistory(w.var, w.span_s);
  } else {
    widen(w.state, w.var);
  }
}

void NavFilter::widen(NavIndex i, double var) {
  if (var > 0.0) P_(i, i) += var;
}

void NavFilter::widenBiasHistory(double var, double span_s) {
  if (!(var > 0.0)) return;
  P_(kGyroBias, kGyroBias) += var;
  if (!active_.heading) return;
  const double one_e = 1.0 + (active_.gyro_scale ? x_(kGyroScale) : 0.0);
  const double t = std::max(span_s, 0.0) / one_e;
  P_(kTheta, kTheta) += var * t * t / 3.0;
  P_(kTheta, kGyroBias) -= var * t / 2.0;
  P_(kGyroBias, kTheta) = P_(kTheta, kGyroBias);
}

void NavFilter::widenPosition(double var_m2) {
  if (!(var_m2 > 0.0)) return;
  P_(kEast, kEast) += var_m2;
  P_(kNorth, kNorth) += var_m2;
}

void NavFilter::shiftPosition(double de_m, double dn_m) {
  x_(kEast) += de_m;
  x_(kNorth) += dn_m;
}

void NavFilter::turnHeading(double delta_rad) {
  if (active_.heading) x_(kTheta) = wrapPi(x_(kTheta) + delta_rad);
}

double NavFilter::rotationSince(const RotationMark& mark) const {
  const double raw = raw_rotation_rad_ - mark.raw_rad;
  const double elapsed = elapsed_s_ - mark.elapsed_s;
  const double one_e = 1.0 + (active_.gyro_scale ? x_(kGyroScale) : 0.0);
  return (raw - x_(kGyroBias) * elapsed) / one_e;
}

double NavFilter::headingSdRad() const { return std::sqrt(std::max(P_(kTheta, kTheta), 0.0)); }

double NavFilter::positionSdM() const {
  const Eigen::Matrix2d Pp = P_.block<2, 2>(kEast, kEast);
  const double tr = Pp.trace();
  const double det = Pp.determinant();
  const double l_max = 0.5 * tr + std::sqrt(std::max(0.25 * tr * tr - det, 0.0));
  return std::sqrt(std::max(l_max, 0.0));
}

void NavFilter::clampState() {
  x_(kTheta) = wrapPi(x_(kTheta));
  if (active_.compass) {
    const double amp = models::compassAmplitude(x_);
    x_(kMagAmpX) = std::max(x_(kMagAmpX), kMinAmpFrac * amp);
    x_(kMagAmpY) = std::max(x_(kMagAmpY), kMinAmpFrac * amp);
  }
  x_(kGyroScale) = std::clamp(x_(kGyroScale), -kMaxGyroScale, kMaxGyroScale);
  x_(kOdoScale) = std::clamp(x_(kOdoScale), kMinOdoScale, kMaxOdoScale);
}

}  // namespace nav::fusion
