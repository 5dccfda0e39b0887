#include "nav/fusion/compass_aid.hpp"

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/compass_fit.hpp"
#include "nav/fusion/models/compass_model.hpp"
#include "nav/fusion/state_starts.hpp"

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
      learner_(cfg.learn),
      disturbance_(cfg.disturbance) {}

void CompassAid::setDeclinationDeg(double d) { declination_rad_ = degToRad(d); }

double CompassAid::noiseSd(const NavFilter& filter) const {
  const double amp = calibrated() || !learner_.last()
                         ? models::compassAmplitude(filter.state())
                         : 0.5 * (learner_.last()->x(kMagAmpX) + learner_.last()->x(kMagAmpY));
  return cfg_.noise_frac * std::max(amp, 1e-9);
}

void CompassAid::startLearning(const NavFilter& filter, const Eigen::Vector4d& calibration,
                               double offset_sd, double amp_sd, bool heading_prior) {
  CompassFitPriors p;
  const NavVector& x = filter.state();
  const NavMatrix& P = filter.covariance();
  p.mean(kFitBias) = x(kGyroBias);
  p.var(kFitBias) = std::max(P(kGyroBias, kGyroBias), 1e-14);
  p.mean.segment<4>(kFitOffX) = calibration;
  p.var.segment<4>(kFitOffX) << offset_sd * offset_sd, offset_sd * offset_sd, amp_sd * amp_sd,
      amp_sd * amp_sd;
  // A state the filter does not estimate is held by a tiny variance.
  const ActiveStates& a = filter.active();
  p.mean(kFitScale) = a.gyro_scale ? x(kGyroScale) : 0.0;
  p.var(kFitScale) = a.gyro_scale ? std::max(P(kGyroScale, kGyroScale), 1e-14) : 1e-14;
  p.mean(kFitBiasRate) = a.bias_rate ? x(kGyroBiasRate) : 0.0;
  p.var(kFitBiasRate) = a.bias_rate ? std::max(P(kGyroBiasRate, kGyroBiasRate), 1e-20) : 1e-20;
  p.var.segment<4>(kFitStep0).setConstant(1e-12);
  learner_.start(p, heading_prior);
  calibration_.startLearning();
}

CompassAid::Step CompassAid::start(double time_s, const Eigen::Vector2d& z, NavFilter& filter) {
  // Default calibration: no body magnetization, a circle through the first reading.
  const double amp = std::max(z.norm(), 1e-9);
  start_amplitude_ = amp;
  const double off_sd = cfg_.initial_offset_sd_frac * amp;
  const double amp_sd = cfg_.initial_amp_sd_frac * amp;
  const Eigen::Vector4d cal(0.0, 0.0, amp, amp);
  const Eigen::Matrix4d Pc =
      Eigen::Vector4d(off_sd * off_sd, off_sd * off_sd, amp_sd * amp_sd, amp_sd * amp_sd)
          .asDiagonal();
  filter.start(compassCalibrationStart(cal, Pc));
  startLearning(filter, cal, off_sd, amp_sd, false);
  if (filter.headingKnown()) return {MeasurementStatus::kCalibrationOnly, std::nullopt};
  // eq. 3 with the default calibration, plus declination: the learning fit of this one
  // reading. The heading's error is the calibration's error seen through atan2:
  // P_theta,cal = J P_cal, so the heading stays honestly uncertain until turns make the
  // calibration observable.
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
  filter.start(StateStart::of<5>({kTheta, kMagOffX, kMagOffY, kMagAmpX, kMagAmpY}, v, P5)
                   .activating(true, false, true));
  learner_.offer(time_s, z, filter);
  return {MeasurementStatus::kInitialized, std::nullopt};
}

void CompassAid::forgetCalibrationTheFilterDropped(const NavFilter& filter) {
  if (calibration_.state() == CompassCalibrationState::kUnseen || filter.compassActive()) return;
  // The filter dropped its calibration states (they were no longer numbers): start afresh.
  calibration_ = CompassCalibration(cfg_.calibration);
  learner_.stop();
  disturbance_.reset();
}

AidDecision<2> CompassAid::propose(double time_s, const Eigen::Vector2d& z, NavFilter& filter,
                                   bool external_heading, bool stopped) {
  const Step s = decide(time_s, z, filter, external_heading, stopped);
  if (s.proposal) return AidDecision<2>::fuse(*s.proposal);
  switch (s.status) {
    case MeasurementStatus::kRejectedInvalid:
    case MeasurementStatus::kRejectedDisturbance:
    case MeasurementStatus::kRejectedMagnitude:
    case MeasurementStatus::kRejectedGate:
      return AidDecision<2>::refuse(s.status);
    default:
      return AidDecision<2>::handled(s.status);
  }
}

CompassAid::Step CompassAid::decide(double time_s, const Eigen::Vector2d& z, NavFilter& filter,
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
  // A calibrated compass's readings are watched whatever the EKF makes of them: the watching
  // fit is the second opinion on the EKF's decisions (compass_learner.hpp).
  if (calibrated() && !stopped) watch(time_s, z, filter);
  if (auto s = screenDisturbance(time_s, z, filter, p, magnitude_ok)) return *s;
  if (!calibrated()) return learn(time_s, z, filter, external_heading, stopped);
  if (!magnitude_ok) return reject(MeasurementStatus::kRejectedMagnitude, time_s, filter);
  return {MeasurementStatus::kFused, p};
}

CompassAid::Step CompassAid::learn(double time_s, const Eigen::Vector2d& z, NavFilter& filter,
                                   bool external_heading, bool stopped) {
  // A car that stands cannot turn: its readings repeat what the last kept one said.
  if (stopped || !learner_.offer(time_s, z, filter)) {
    ++counters_.held_unobservable;
    return {MeasurementStatus::kHeldUnobservable, std::nullopt};
  }
  const bool steer = !external_heading;
  if (auto fit = learner_.fitIfDue(time_s, filter, declination_rad_, noiseSd(filter),
                                   external_heading, cfg_.fit)) {
    adoptFit(time_s, filter, *fit, steer);
  }
  if (steer) {
    ++counters_.fused;
    last_fused_s_ = time_s;
    return {MeasurementStatus::kFused, std::nullopt};
  }
  ++counters_.calibration_only;
  return {MeasurementStatus::kCalibrationOnly, std::nullopt};
}

void CompassAid::putFilterOnFit(NavFilter& filter, const CompassFit& fit, bool steer) {
  const double k = cfg_.learn.fit_sd_inflation;
  const CompassFitMatrix P = fit.covariance * (k * k);
  if (!steer) {
    filter.start(StateStart::of<4>({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY},
                                   Eigen::Vector4d(fit.x.segment<4>(kFitOffX)),
                                   Eigen::Matrix4d(P.block<4, 4>(kFitOffX, kFitOffX))));
    return;
  }
  // The heading, the bias (and its drift) and the calibration, with the fit's covariance among
  // them (the gyro's scale was the filter's own, considered).
  if (filter.active().bias_rate) {
    Eigen::Matrix<double, 7, 1> v;
    v << fit.x.head<6>(), fit.x(kFitBiasRate);
    Eigen::Matrix<double, 7, 7> C;
    constexpr int at[7] = {kFitTheta, kFitBias, kFitOffX,    kFitOffY,
                           kFitAmpX,  kFitAmpY, kFitBiasRate};
    for (int a = 0; a < 7; ++a) {
      for (int b = 0; b < 7; ++b) C(a, b) = P(at[a], at[b]);
    }
    filter.start(StateStart::of<7>(
        {kTheta, kGyroBias, kMagOffX, kMagOffY, kMagAmpX, kMagAmpY, kGyroBiasRate}, v, C));
  } else {
    filter.start(StateStart::of<6>({kTheta, kGyroBias, kMagOffX, kMagOffY, kMagAmpX, kMagAmpY},
                                   Eigen::Matrix<double, 6, 1>(fit.x.head<6>()),
                                   Eigen::Matrix<double, 6, 6>(P.topLeftCorner<6, 6>())));
  }
}

void CompassAid::adoptFit(double time_s, NavFilter& filter, const CompassFit& fit, bool steer) {
  ++counters_.learning_fits;
  counters_.refit_outliers = fit.outliers;
  putFilterOnFit(filter, fit, steer);
  // Learning is complete when the fit itself says the calibration is known, over enough of
  // the circle, with few readings it took as disturbed; the learner then watches.
  const double amp = 0.5 * (fit.x(kFitAmpX) + fit.x(kFitAmpY));
  const double lim = cfg_.calibration.calibrated_offset_sd_frac * amp;
  const bool known = fit.covariance.diagonal().segment<4>(kFitOffX).maxCoeff() < lim * lim;
  const bool clean =
      static_cast<double>(fit.outliers) <=
      cfg_.calibration.max_outlier_fraction * static_cast<double>(fit.used + fit.outliers);
  if (known && clean && learner_.sectorsCovered() >= cfg_.calibration.sectors_required) {
    calibration_.complete(time_s);
    learner_.watch();
  }
}

void CompassAid::watch(double time_s, const Eigen::Vector2d& z, NavFilter& filter) {
  // Kept only: the watching fit runs when a decision asks for it (reconsider).
  learner_.offer(time_s, z, filter);
}

bool CompassAid::reconsider(double time_s, NavFilter& filter) {
  const auto fit = learner_.fitNow(time_s, filter, declination_rad_, noiseSd(filter), cfg_.fit);
  if (!fit) return false;
  ++counters_.learning_fits;
  counters_.refit_outliers = fit->outliers;
  // The EKF's decision stands unless the fit of every kept reading contradicts it: on the
  // heading and the calibration beyond both their uncertainties, on the heading alone (what
  // the compass is for), and by a likelihood ratio (the readings refuse the EKF's state).
  constexpr int kIdx[5] = {kTheta, kMagOffX, kMagOffY, kMagAmpX, kMagAmpY};
  Eigen::Matrix<double, 5, 1> d;
  Eigen::Matrix<double, 5, 5> S;
  for (int a = 0; a < 5; ++a) {
    d(a) = filter.state()(kIdx[a]) - fit->x(kIdx[a]);
    for (int b = 0; b < 5; ++b) {
      S(a, b) = fit->covariance(kIdx[a], kIdx[b]) + filter.covariance()(kIdx[a], kIdx[b]);
    }
  }
  d(0) = wrapPi(d(0));
  const double chi2 = d.dot(S.ldlt().solve(d));
  const double heading_chi2 = d(0) * d(0) / S(0, 0);
  const double refused = 2.0 * learner_.costOfFilterOverFit(filter, cfg_.fit);
  if (heading_chi2 <= cfg_.learn.watch_heading_chi2 || chi2 <= cfg_.learn.watch_gate_chi2 ||
      refused <= cfg_.learn.watch_gate_chi2) {
    return false;
  }
  putFilterOnFit(filter, *fit, true);
  disturbance_.reset();
  ++counters_.revisions;
  last_fused_s_ = time_s;
  return true;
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
        // While learning: the readings kept before the shift are moved by it, so that the fit
        // sees one magnetization; this reading is the new reference.
        learner_.addStep(disturbance_.referenceTimeS(), disturbance_.persistentShift());
        disturbance_.endDisturbance(time_s, z, filter.rotationRad());
        ++counters_.relearned;
        return std::nullopt;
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

AidDecision<2> CompassAid::afterUpdate(double time_s, const UpdateResult& r, NavFilter& filter) {
  if (r.outcome == UpdateOutcome::kRejectedGate) {
    return AidDecision<2>::handled(reject(MeasurementStatus::kRejectedGate, time_s, filter).status);
  }
  if (!r.fused()) return AidDecision<2>::handled(MeasurementStatus::kRejectedInvalid);
  calibration_.noteAccepted();
  ++counters_.fused;
  last_fused_s_ = time_s;
  return AidDecision<2>::handled(MeasurementStatus::kFused);
}

CompassAid::Step CompassAid::reject(MeasurementStatus why, double time_s, NavFilter& filter) {
  if (why == MeasurementStatus::kRejectedGate) ++counters_.rejected_gate;
  if (why == MeasurementStatus::kRejectedMagnitude) ++counters_.rejected_magnitude;
  // Rejected for a minute: the calibration is lost, unless the watching fit of the readings
  // knows better (then the EKF goes on from it).
  if (calibration_.noteRejected(time_s)) {
    if (reconsider(time_s, filter)) {
      calibration_.noteAccepted();
    } else {
      restartCalibration(filter);
    }
  }
  return {why, std::nullopt};
}

void CompassAid::restartCalibration(NavFilter& filter) {
  const double amp = models::compassAmplitude(filter.state());
  const double off_sd = cfg_.initial_offset_sd_frac * amp;
  const double amp_sd = cfg_.initial_amp_sd_frac * amp;
  filter.start(compassCalibrationReopened(filter, off_sd, amp_sd));
  start_amplitude_ = amp;
  // The gyro carries the heading into the new window: its heading there is the fit's prior.
  const NavVector& x = filter.state();
  startLearning(filter, Eigen::Vector4d(x(kMagOffX), x(kMagOffY), x(kMagAmpX), x(kMagAmpY)), off_sd,
                amp_sd, filter.headingKnown());
  disturbance_.reset();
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
  learner_.addStep(disturbance_.referenceTimeS(), disturbance_.persistentShift());
  filter.start(StateStart::of<2>({kMagOffX, kMagOffY}, off,
                                 Eigen::Matrix2d(Eigen::Matrix2d::Identity() * (sd * sd))));
  ++counters_.relearned;
  // The detector sized the change from the last seconds; the watching fit weighs every kept
  // reading with the step free, and overrules it when they disagree.
  reconsider(time_s, filter);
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
  filter.start(compassCalibrationStart(cal, Pc));
  // A calibration from an earlier drive is watched as a learned one is: the car may have been
  // magnetized since.
  startLearning(filter, cal, offset_sd, amp_sd, filter.headingKnown());
  calibration_.restoreCalibrated();
  learner_.watch();
  start_amplitude_ = 0.5 * (cal(2) + cal(3));
}

void CompassAid::forgetTimers() {
  disturbance_.reset();
  calibration_.forgetTimers();
}

void CompassAid::onTurnUnknown(const NavFilter& filter) { learner_.onTurnUnknown(filter); }

}  // namespace nav::fusion
