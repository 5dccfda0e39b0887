#include "nav/fusion/gps_aid.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/gps_position_model.hpp"
#include "nav/fusion/models/gps_speed_model.hpp"
#include "nav/fusion/models/heading_model.hpp"
#include "nav/fusion/state_starts.hpp"

namespace nav::fusion {

AidDecision<2> GpsAid::proposePosition(double time_s, const EastNorth& fix,
                                       const gps::FixSigma& sigma, const NavFilter& filter,
                                       double& gps_bias_var_m2) {
  const double sigma_m = sigma.sigma_m;
  gps_bias_var_m2 = filter.gpsBiasVariance();
  if (!std::isfinite(fix.east_m) || !std::isfinite(fix.north_m) || !(sigma_m > 0.0)) {
    return AidDecision<2>::refuse(MeasurementStatus::kRejectedInvalid);
  }
  const GpsErrorConfig& e = cfg_.error;
  const bool reported = sigma.source == gps::SigmaSource::kReceiverAccuracy;
  const double white_frac = reported ? e.white_frac : e.dop_white_frac;
  const double bias_frac = reported ? e.bias_frac : e.dop_bias_frac;
  // The correlated part's stationary level follows the fixes' sigma.
  const double level = std::pow(bias_frac * sigma_m, 2);
  const double since = last_fix_s_ ? std::max(time_s - *last_fix_s_, 0.0) : 0.0;
  const double gain =
      have_bias_level_ ? 1.0 - std::exp(-since / e.bias_level_time_constant_s) : 1.0;
  gps_bias_var_m2 += gain * (level - gps_bias_var_m2);
  have_bias_level_ = true;
  // Fixes closer together than the white part's correlation time are not independent.
  const double spacing = last_fix_s_ ? std::max(since, 1e-3) : e.white_correlation_s;
  last_fix_s_ = time_s;
  last_white_var_m2_ =
      std::pow(white_frac * sigma_m, 2) * std::max(1.0, e.white_correlation_s / spacing);
  pending_fix_ = fix;
  if (!filter.positionKnown() || !filter.headingKnown()) {
    // Without a heading the dead reckoning has no direction: the fix is the position.
    if (filter.positionKnown()) ++counters_.passed_through;
    start_ = positionFromFix(fix, last_white_var_m2_, gps_bias_var_m2);
    return AidDecision<2>::startStates(start_);
  }
  Proposal<2> p;
  p.measurement =
      models::gpsPositionMeasurement(filter.state(), fix, std::sqrt(last_white_var_m2_));
  p.gate_chi2 = cfg_.gate_chi2;
  pending_offset_m_ = p.measurement.innovation.norm();
  return AidDecision<2>::fuse(p);
}

AidDecision<2> GpsAid::afterPositionUpdate(double time_s, const UpdateResult& r,
                                           const NavFilter& filter) {
  const double offset_m = pending_offset_m_;
  if (r.fused()) {
    consecutive_rejections_ = 0;
    last_fused_s_ = time_s;
    last_fused_offset_m_ = offset_m;
    ++counters_.fused;
    return AidDecision<2>::none();
  }
  if (r.outcome != UpdateOutcome::kRejectedGate) return AidDecision<2>::none();
  ++counters_.rejected_outlier;
  if (consecutive_rejections_ == 0) {
    rejection_run_start_s_ = time_s;
    rejection_run_is_jump_ = last_fused_s_ && time_s - *last_fused_s_ <= cfg_.jump.max_gap_s &&
                             offset_m - last_fused_offset_m_ >= cfg_.jump.min_step_m;
  }
  if (++consecutive_rejections_ < cfg_.reset_after_rejections) return AidDecision<2>::none();
  if (rejection_run_is_jump_ && time_s - rejection_run_start_s_ < cfg_.jump.max_hold_s) {
    ++counters_.rejected_jump;  // the receiver jumped; the dead reckoning did not
    return AidDecision<2>::none();
  }
  // GPS has disagreed for a while: dead reckoning is what went wrong.
  ++counters_.resets;
  consecutive_rejections_ = 0;
  last_fused_s_.reset();
  start_ = positionFromFix(pending_fix_, last_white_var_m2_, filter.gpsBiasVariance());
  return AidDecision<2>::startStates(start_);
}

FixConsensus::Verdict GpsAid::judge(double time_s, const EastNorth& fix,
                                    const EastNorth& dead_reckoned, const gps::FixSigma& sigma) {
  const bool reported = sigma.source == gps::SigmaSource::kReceiverAccuracy;
  const double white_sd =
      (reported ? cfg_.error.white_frac : cfg_.error.dop_white_frac) * sigma.sigma_m;
  const Eigen::Vector2d offset(fix.east_m - dead_reckoned.east_m,
                               fix.north_m - dead_reckoned.north_m);
  // The consensus sees every fix (its statistics, the wander, come from them) ...
  FixConsensus::Verdict v = consensus_.add(time_s, offset, white_sd, cfg_.quality.min_sigma_m);
  if (!hindsight_) return v;
  // ... but a replay applies the verdicts an earlier pass gave with hindsight (fixes in time
  // order; none found: trusted).
  v = FixConsensus::Verdict{};
  const std::vector<FixVerdictSpan>& h = *hindsight_;
  if (hindsight_at_ > 0 && hindsight_at_ <= h.size() && time_s < h[hindsight_at_ - 1].first_s) {
    hindsight_at_ = 0;  // the clock went back
  }
  while (hindsight_at_ < h.size() && h[hindsight_at_].last_s < time_s) ++hindsight_at_;
  if (hindsight_at_ < h.size() && h[hindsight_at_].first_s <= time_s) {
    v.trusted = h[hindsight_at_].trusted;
  }
  return v;
}

GpsFix GpsAid::screenMotion(const GpsFix& f, const gps::FixSigma& sigma) {
  const bool reported = sigma.source == gps::SigmaSource::kReceiverAccuracy;
  const double white_sd =
      (reported ? cfg_.error.white_frac : cfg_.error.dop_white_frac) * sigma.sigma_m;
  const GpsMotionCheck::Verdict v = motion_check_.check(f, white_sd);
  GpsFix out = f;
  if (v.speed_contradicted) {
    ++counters_.speed_contradicted;
    out.speed_mps = kNaN;
  }
  if (v.course_contradicted) {
    ++counters_.course_contradicted;
    out.course_deg = kNaN;
  }
  return out;
}

AidDecision<2> GpsAid::restartPosition(const NavFilter& filter) {
  ++counters_.repositioned;
  consecutive_rejections_ = 0;
  last_fused_s_.reset();
  start_ = positionFromFix(pending_fix_, last_white_var_m2_, filter.gpsBiasVariance());
  return AidDecision<2>::startStates(start_);
}

double GpsAid::courseSdRad(double speed_mps) const {
  return std::max(degToRad(cfg_.course.min_sd_deg),
                  std::atan2(cfg_.quality.speed_sigma_mps, speed_mps));
}

AidDecision<1> GpsAid::proposeCourse(double course_deg, double speed_mps, bool reverse,
                                     const NavFilter& filter, HeadingSource source) {
  if (!cfg_.course.use || !std::isfinite(course_deg) || !std::isfinite(speed_mps) ||
      speed_mps < cfg_.course.min_speed_mps) {
    return AidDecision<1>::none();
  }
  pending_course_sd_rad_ = courseSdRad(speed_mps);
  pending_course_rad_ = degToRad(course_deg + (reverse ? 180.0 : 0.0));
  const double var = pending_course_sd_rad_ * pending_course_sd_rad_;
  if (!filter.headingKnown()) {
    ++counters_.heading_resets;
    start_ = headingFromCourse(filter, pending_course_rad_, var);
    return AidDecision<1>::startStates(start_);
  }
  Proposal<1> p;
  p.measurement =
      models::courseMeasurement(filter.state(), pending_course_rad_, pending_course_sd_rad_);
  p.gate_chi2 = cfg_.course.gate_chi2;
  if (source == HeadingSource::kCompass &&
      !(normalisedInnovation(filter.covariance(), p.measurement) <= p.gate_chi2)) {
    // The heading so far rests on the compass alone and the course contradicts it: the compass
    // calibration was wrong. Restart the heading from the course.
    ++counters_.heading_resets;
    start_ = headingFromCourse(filter, pending_course_rad_, var);
    return AidDecision<1>::startStates(start_);
  }
  return AidDecision<1>::fuse(p);
}

AidDecision<1> GpsAid::afterCourseUpdate(const UpdateResult& r, const NavFilter& filter) {
  if (r.fused()) {
    ++counters_.course_fused;
    course_rejections_ = 0;
    return AidDecision<1>::none();
  }
  ++counters_.course_rejected;
  if (r.outcome != UpdateOutcome::kRejectedGate ||
      ++course_rejections_ < cfg_.course.rejections_to_reset) {
    return AidDecision<1>::none();
  }
  // The course, independent of magnetics, disagrees again and again: trust it.
  ++counters_.heading_resets;
  course_rejections_ = 0;
  start_ = headingFromCourse(filter, pending_course_rad_,
                             pending_course_sd_rad_ * pending_course_sd_rad_);
  return AidDecision<1>::startStates(start_);
}

AidDecision<1> GpsAid::proposeSpeed(double gps_speed_mps, double measured_speed_mps,
                                    const NavFilter& filter) const {
  if (!cfg_.speed.use || !std::isfinite(gps_speed_mps) || !std::isfinite(measured_speed_mps) ||
      gps_speed_mps < cfg_.speed.min_speed_mps || measured_speed_mps < cfg_.speed.min_speed_mps) {
    return AidDecision<1>::none();
  }
  Proposal<1> p;
  p.measurement = models::gpsSpeedMeasurement(filter.state(), gps_speed_mps, measured_speed_mps,
                                              cfg_.quality.speed_sigma_mps);
  p.gate_chi2 = cfg_.speed.gate_chi2;
  return AidDecision<1>::fuse(p);
}

void GpsAid::afterSpeedUpdate(const UpdateResult& r) {
  if (r.fused()) {
    ++counters_.speed_fused;
  } else {
    ++counters_.speed_rejected;
  }
}

}  // namespace nav::fusion
