#include "nav/fusion/compass_aid.hpp"

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/compass_fit.hpp"
#include "nav/fusion/models/compass_model.hpp"

namespace nav::fusion {
namespace {

/// d theta / d (mx, my, rx Hi, ry Hi) of eq. 3 at state `x`, by central differences.
Eigen::Matrix<double, 1, 4> headingSensitivity(const NavVector& x, const Eigen::Vector2d& z) {
  Eigen::Matrix<double, 1, 4> J;
  const double amp = models::compassAmplitude(x);
  for (int k = 0; k < 4; ++k) {
    const double h = 1e-6 * amp;
    NavVector a = x, b = x;
    a(kMagOffX + k) += h;
    b(kMagOffX + k) -= h;
    J(k) = wrapPi(models::compassMagneticHeading(a, z) - models::compassMagneticHeading(b, z)) /
           (2.0 * h);
  }
  return J;
}

}  // namespace

CompassAid::CompassAid(const CompassConfig& cfg, double declination_deg)
    : cfg_(cfg),
      declination_rad_(degToRad(declination_deg)),
      calibration_(cfg.calibration),
      disturbance_(cfg.disturbance) {}

void CompassAid::setDeclinationDeg(double d) { declination_rad_ = degToRad(d); }

bool CompassAid::turnedSinceFusion(const NavFilter& filter) const {
  // The gyro's rotation since the last fused reading, with today's bias.
  return std::abs(filter.rotationSince(*rotation_at_fusion_)) >=
         degToRad(cfg_.uncalibrated_min_turn_deg);
}

bool CompassAid::teachesGyro(const NavFilter& filter) const {
  if (calibrated() || !cfg_.learning_keeps_gyro) return true;
  // Part-way through learning, once several sectors are seen and the offsets are roughly known.
  const double lim = cfg_.teach_gyro_offset_sd_frac * models::compassAmplitude(filter.state());
  const NavMatrix& P = filter.covariance();
  return calibration_.sectorsSeen() >= cfg_.teach_gyro_from_sectors &&
         P(kMagOffX, kMagOffX) < lim * lim && P(kMagOffY, kMagOffY) < lim * lim;
}

double CompassAid::noiseSd(const NavFilter& filter) const {
  const double sigma = cfg_.noise_frac * models::compassAmplitude(filter.state());
  return calibrated() ? sigma : sigma * cfg_.uncalibrated_noise_factor;
}

CompassAid::Step CompassAid::start(double time_s, const Eigen::Vector2d& z, NavFilter& filter) {
  // Default calibration: no body magnetization, a circle through the first reading.
  const double amp = std::max(z.norm(), 1e-9);
  const double off_sd = cfg_.initial_offset_sd_frac * amp;
  const double amp_sd = cfg_.initial_amp_sd_frac * amp;
  const Eigen::Vector4d cal(0.0, 0.0, amp, amp);
  const Eigen::Matrix4d Pc =
      Eigen::Vector4d(off_sd * off_sd, off_sd * off_sd, amp_sd * amp_sd, amp_sd * amp_sd)
          .asDiagonal();
  filter.startStates<4>({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY}, cal, Pc);
  filter.activateCompass();
  calibration_.startLearning();
  if (filter.headingKnown()) return {MeasurementStatus::kCalibrationOnly, std::nullopt};
  // eq. 3 with the default calibration, plus declination. The heading's error is the
  // calibration's error seen through atan2: P_theta,cal = J P_cal, so the heading stays honestly
  // uncertain until turns make the calibration observable.
  const NavVector& x = filter.state();
  const double theta = models::compassMagneticHeading(x, z) + declination_rad_;
  const Eigen::Matrix<double, 1, 4> J = headingSensitivity(x, z);
  const double noise = cfg_.noise_frac;  // rad, as a fraction of the radius
  Eigen::Matrix<double, 5, 5> P5 = Eigen::Matrix<double, 5, 5>::Zero();
  P5.block<4, 4>(1, 1) = Pc;
  P5.block<1, 4>(0, 1) = J * Pc;
  P5.block<4, 1>(1, 0) = (J * Pc).transpose();
  P5(0, 0) = (J * Pc).dot(J) + noise * noise;
  Eigen::Matrix<double, 5, 1> v;
  v << theta, cal;
  filter.startHeading(theta, P5(0, 0));
  filter.startStates<5>({kTheta, kMagOffX, kMagOffY, kMagAmpX, kMagAmpY}, v, P5);
  (void)time_s;
  return {MeasurementStatus::kInitialized, std::nullopt};
}

void CompassAid::forgetCalibrationTheFilterDropped(const NavFilter& filter) {
  if (calibration_.state() == CompassCalibrationState::kUnseen || filter.compassActive()) return;
  // The filter dropped its calibration states (they were no longer numbers): start afresh.
  calibration_ = CompassCalibration(cfg_.calibration);
  disturbance_.reset();
  rotation_at_fusion_.reset();
}

CompassAid::Step CompassAid::propose(double time_s, const Eigen::Vector2d& z, NavFilter& filter,
                                     bool external_heading, bool stopped) {
  if (!z.allFinite() || z.isZero()) return {MeasurementStatus::kRejectedInvalid, std::nullopt};
  forgetCalibrationTheFilterDropped(filter);
  if (calibration_.state() == CompassCalibrationState::kUnseen) {
    const Step s = start(time_s, z, filter);
    if (s.status == MeasurementStatus::kInitialized) return s;
  }
  Proposal<2> p;
  p.measurement = models::compassMeasurement(filter.state(), z, declination_rad_, noiseSd(filter));
  p.gate_chi2 = cfg_.gate_chi2;
  const bool magnitude_ok =
      !calibrated() || std::abs(models::compassNormalisedRadius(filter.state(), z) - 1.0) <=
                           cfg_.magnitude_gate_frac;
  if (auto s = screenDisturbance(time_s, z, filter, p, magnitude_ok)) return *s;
  if (!calibrated() && rotation_at_fusion_ && (stopped || !turnedSinceFusion(filter))) {
    ++counters_.held_unobservable;
    return {MeasurementStatus::kHeldUnobservable, std::nullopt};
  }
  if (!magnitude_ok) return reject(MeasurementStatus::kRejectedMagnitude, time_s, filter);
  pending_steer_ = calibrated() || !external_heading;
  // While it learns, the compass may steer the heading but not teach the gyro: a wrong early
  // calibration would otherwise become a wrong bias that outlives it.
  const StateMask gyro = StateMask::of({kGyroBias, kGyroBiasRate, kGyroScale});
  p.movable = !pending_steer_       ? StateMask::compassCalibration()
              : teachesGyro(filter) ? StateMask::all()
                                    : StateMask::all().without(gyro);
  return {MeasurementStatus::kFused, p};
}

std::optional<CompassAid::Step> CompassAid::screenDisturbance(double time_s,
                                                              const Eigen::Vector2d& z,
                                                              NavFilter& filter,
                                                              const Proposal<2>& p,
                                                              bool magnitude_ok) {
  const NavMatrix& P = filter.covariance();
  CompassDisturbanceContext c;
  c.state = &filter.state();
  c.declination_rad = declination_rad_;
  c.noise_sd = cfg_.noise_frac * models::compassAmplitude(filter.state());
  c.amp_sd = std::sqrt(std::max(P(kMagAmpX, kMagAmpX), P(kMagAmpY, kMagAmpY)));
  c.heading_sd_rad = filter.headingSdRad();
  switch (disturbance_.update(time_s, z, filter.rotationRad(), c)) {
    case CompassDisturbanceDetector::Verdict::kDisturbed:
      if (calibrated() && magnitude_ok &&
          normalisedInnovation(P, p.measurement) <= cfg_.gate_chi2) {
        disturbance_.endDisturbance(time_s, z, filter.rotationRad());  // fits the model again
        return std::nullopt;
      }
      ++counters_.rejected_disturbance;
      return Step{MeasurementStatus::kRejectedDisturbance, std::nullopt};
    case CompassDisturbanceDetector::Verdict::kMagnetizationChange:
      if (!calibrated()) {
        // While learning, a lasting shift is what learning absorbs: a new reference.
        disturbance_.endDisturbance(time_s, z, filter.rotationRad());
        ++counters_.rejected_disturbance;
        return Step{MeasurementStatus::kRejectedDisturbance, std::nullopt};
      }
      if (calibration_.relearnTooSoon(time_s)) {
        // Shifts one after another are no magnet: the calibration itself is off. Learn it
        // again from turns while the gyro (and GPS) carry the heading.
        restartCalibration(filter);
      } else {
        adoptMagnetizationChange(time_s, filter);
      }
      return Step{MeasurementStatus::kCalibrationOnly, std::nullopt};
    case CompassDisturbanceDetector::Verdict::kClean:
      break;
  }
  return std::nullopt;
}

MeasurementStatus CompassAid::record(double time_s, const Eigen::Vector2d& z, const UpdateResult& r,
                                     NavFilter& filter) {
  if (r.outcome == UpdateOutcome::kRejectedGate) {
    if (calibration_.state() == CompassCalibrationState::kLearning) {
      // While learning, the EKF may have strayed: the batch fit judges the reading, not the
      // gate. It is kept (its heading sector marked) as a fused one would be.
      calibration_.noteFused(time_s, filter.state()(kTheta) - declination_rad_, z,
                             filter.rotationMark().raw_rad, filter.rotationMark().elapsed_s);
      completeLearningIfReady(time_s, filter);
    }
    return reject(MeasurementStatus::kRejectedGate, time_s, filter).status;
  }
  if (!r.fused()) return MeasurementStatus::kRejectedInvalid;
  calibration_.noteAccepted();
  rotation_at_fusion_ = filter.rotationMark();
  calibration_.noteFused(time_s, filter.state()(kTheta) - declination_rad_, z,
                         rotation_at_fusion_->raw_rad, rotation_at_fusion_->elapsed_s);
  if (pending_steer_) {
    ++counters_.fused;
    last_fused_s_ = time_s;
  } else {
    ++counters_.calibration_only;
  }
  completeLearningIfReady(time_s, filter);
  return pending_steer_ ? MeasurementStatus::kFused : MeasurementStatus::kCalibrationOnly;
}

void CompassAid::completeLearningIfReady(double time_s, NavFilter& filter) {
  if (calibration_.state() != CompassCalibrationState::kLearning ||
      calibration_.sectorsSeen() < cfg_.calibration.check_from_sectors ||
      (last_fit_s_ && time_s - *last_fit_s_ < cfg_.fit_interval_s)) {
    return;
  }
  last_fit_s_ = time_s;
  // The kept readings are fitted as the calibration is learned (robustly: disturbed readings
  // are dropped), and the EKF is put on the fit when it has strayed from it.
  const double amp = models::compassAmplitude(filter.state());
  const CompassFit fit = fitCompass(calibration_, filter, declination_rad_, cfg_.noise_frac * amp,
                                    !pending_steer_, cfg_.fit);
  if (!fit.ok) return;
  if (fit.outliers > 0) {
    counters_.refit_outliers += fit.outliers;
    calibration_.dropKept(fit.outlier);
  }
  if (strayedFromFit(filter, fit)) {
    adoptFit(filter, fit);
    ++counters_.consistency_failures;
  }
  const double lim = cfg_.calibration.calibrated_offset_sd_frac * amp;
  const bool known = fit.covariance(2, 2) < lim * lim && fit.covariance(3, 3) < lim * lim;
  const bool clean = static_cast<double>(fit.outliers) <=
                     cfg_.calibration.max_outlier_fraction * static_cast<double>(fit.used);
  if (calibration_.coverageComplete() && known && clean) calibration_.complete(time_s);
}

bool CompassAid::strayedFromFit(const NavFilter& filter, const CompassFit& fit) const {
  const std::array<NavIndex, 6> idx{kTheta, kGyroBias, kMagOffX, kMagOffY, kMagAmpX, kMagAmpY};
  // A fit over enough sectors is the better estimate (the EKF's first readings were taken
  // with a wrong calibration, and it linearised there): the EKF must lie within the fit's own
  // uncertainty. Over fewer sectors the fit is still ill-conditioned: both uncertainties count.
  const bool trust_fit = calibration_.sectorsSeen() >= cfg_.fit_trusted_from_sectors;
  CompassFitVector d;
  CompassFitMatrix S;
  for (int a = 0; a < 6; ++a) {
    d(a) = filter.state()(idx[a]) - fit.x(a);
    for (int b = 0; b < 6; ++b) {
      S(a, b) = fit.covariance(a, b) + (trust_fit ? 0.0 : filter.covariance()(idx[a], idx[b]));
    }
  }
  d(0) = wrapPi(d(0));
  const double d2 = d.dot(S.ldlt().solve(d));
  return !(d2 <= cfg_.fit_gate_chi2);
}

void CompassAid::adoptFit(NavFilter& filter, const CompassFit& fit) {
  const double k2 = cfg_.fit_sd_inflation * cfg_.fit_sd_inflation;
  if (pending_steer_) {
    filter.startStates<6>({kTheta, kGyroBias, kMagOffX, kMagOffY, kMagAmpX, kMagAmpY}, fit.x,
                          fit.covariance * k2);
  } else {
    filter.startStates<4>({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY}, fit.x.tail<4>(),
                          fit.covariance.bottomRightCorner<4, 4>() * k2);
  }
}

CompassAid::Step CompassAid::reject(MeasurementStatus why, double time_s, NavFilter& filter) {
  if (why == MeasurementStatus::kRejectedGate) ++counters_.rejected_gate;
  if (why == MeasurementStatus::kRejectedMagnitude) ++counters_.rejected_magnitude;
  if (calibration_.noteRejected(time_s)) restartCalibration(filter);
  return {why, std::nullopt};
}

void CompassAid::restartCalibration(NavFilter& filter) {
  const double amp = models::compassAmplitude(filter.state());
  const double off_sd = cfg_.initial_offset_sd_frac * amp;
  const double amp_sd = cfg_.initial_amp_sd_frac * amp;
  for (NavIndex i : {kMagOffX, kMagOffY}) filter.reopenState(i, off_sd * off_sd);
  for (NavIndex i : {kMagAmpX, kMagAmpY}) filter.reopenState(i, amp_sd * amp_sd);
  calibration_.startLearning();
  disturbance_.reset();
  rotation_at_fusion_.reset();
  ++counters_.recalibrations;
}

void CompassAid::adoptMagnetizationChange(double time_s, NavFilter& filter) {
  calibration_.noteRelearn(time_s);
  calibration_.noteAccepted();
  // The new magnetization is the old one plus the shift of the last seconds.
  const double sd =
      cfg_.relearned_offset_sd_sigmas * cfg_.noise_frac * models::compassAmplitude(filter.state());
  const Eigen::Vector2d off = Eigen::Vector2d(filter.state()(kMagOffX), filter.state()(kMagOffY)) +
                              disturbance_.persistentShift();
  filter.startStates<2>({kMagOffX, kMagOffY}, off, Eigen::Matrix2d::Identity() * (sd * sd));
  ++counters_.relearned;
}

void CompassAid::onHeadingRestart(NavFilter& filter) {
  if (calibration_.state() == CompassCalibrationState::kUnseen) return;
  restartCalibration(filter);
}

void CompassAid::restore(NavFilter& filter, const Eigen::Vector4d& cal, double offset_sd,
                         double amp_sd) {
  const Eigen::Matrix4d Pc = Eigen::Vector4d(offset_sd * offset_sd, offset_sd * offset_sd,
                                             amp_sd * amp_sd, amp_sd * amp_sd)
                                 .asDiagonal();
  filter.startStates<4>({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY}, cal, Pc);
  filter.activateCompass();
  calibration_.restoreCalibrated();
}

void CompassAid::forgetTimers() {
  disturbance_.reset();
  calibration_.forgetTimers();
}

}  // namespace nav::fusion
