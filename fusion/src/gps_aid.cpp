#include "nav/fusion/gps_aid.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/gps_position_model.hpp"
#include "nav/fusion/models/gps_speed_model.hpp"
#include "nav/fusion/models/heading_model.hpp"

namespace nav::fusion {

GpsAid::PositionStep GpsAid::proposePosition(double time_s, const EastNorth& fix,
                                             const gps::FixSigma& sigma, NavFilter& filter) {
  const double sigma_m = sigma.sigma_m;
  if (!std::isfinite(fix.east_m) || !std::isfinite(fix.north_m) || !(sigma_m > 0.0)) {
    return {};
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
  filter.setGpsBiasVariance(filter.gpsBiasVariance() + gain * (level - filter.gpsBiasVariance()));
  have_bias_level_ = true;
  // Fixes closer together than the white part's correlation time are not independent.
  const double spacing = last_fix_s_ ? std::max(since, 1e-3) : e.white_correlation_s;
  last_fix_s_ = time_s;
  last_white_var_m2_ =
      std::pow(white_frac * sigma_m, 2) * std::max(1.0, e.white_correlation_s / spacing);
  if (!filter.positionKnown() || !filter.headingKnown()) {
    // Without a heading the dead reckoning has no direction: the fix is the position.
    if (filter.positionKnown()) ++counters_.passed_through;
    filter.startPositionFromFix(fix.east_m, fix.north_m, last_white_var_m2_);
    return {MeasurementStatus::kInitialized, std::nullopt};
  }
  Proposal<2> p;
  p.measurement =
      models::gpsPositionMeasurement(filter.state(), fix, std::sqrt(last_white_var_m2_));
  p.gate_chi2 = cfg_.gate_chi2;
  return {MeasurementStatus::kFused, p};
}

MeasurementStatus GpsAid::recordPosition(double time_s, const EastNorth& fix,
                                         const Measurement<2>& m, const UpdateResult& r,
                                         NavFilter& filter) {
  const double offset_m = m.innovation.norm();
  if (r.fused()) {
    consecutive_rejections_ = 0;
    last_fused_s_ = time_s;
    last_fused_offset_m_ = offset_m;
    ++counters_.fused;
    return MeasurementStatus::kFused;
  }
  if (r.outcome != UpdateOutcome::kRejectedGate) return MeasurementStatus::kRejectedInvalid;
  ++counters_.rejected_outlier;
  if (consecutive_rejections_ == 0) {
    rejection_run_start_s_ = time_s;
    rejection_run_is_jump_ = last_fused_s_ && time_s - *last_fused_s_ <= cfg_.jump.max_gap_s &&
                             offset_m - last_fused_offset_m_ >= cfg_.jump.min_step_m;
  }
  if (++consecutive_rejections_ < cfg_.reset_after_rejections) {
    return MeasurementStatus::kRejectedGate;
  }
  if (rejection_run_is_jump_ && time_s - rejection_run_start_s_ < cfg_.jump.max_hold_s) {
    ++counters_.rejected_jump;  // the receiver jumped; the dead reckoning did not
    return MeasurementStatus::kRejectedGate;
  }
  // GPS has disagreed for a while: dead reckoning is what went wrong.
  ++counters_.resets;
  consecutive_rejections_ = 0;
  last_fused_s_.reset();
  filter.startPositionFromFix(fix.east_m, fix.north_m, last_white_var_m2_);
  return MeasurementStatus::kInitialized;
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

MeasurementStatus GpsAid::restartPosition(const EastNorth& fix, NavFilter& filter) {
  ++counters_.repositioned;
  consecutive_rejections_ = 0;
  last_fused_s_.reset();
  filter.startPositionFromFix(fix.east_m, fix.north_m, last_white_var_m2_);
  return MeasurementStatus::kInitialized;
}

double GpsAid::courseSdRad(double speed_mps) const {
  return std::max(degToRad(cfg_.course.min_sd_deg),
                  std::atan2(cfg_.quality.speed_sigma_mps, speed_mps));
}

GpsAid::CourseStep GpsAid::proposeCourse(double course_deg, double speed_mps, bool reverse,
                                         NavFilter& filter, HeadingSource source) {
  if (!cfg_.course.use || !std::isfinite(course_deg) || !std::isfinite(speed_mps) ||
      speed_mps < cfg_.course.min_speed_mps) {
    return {};
  }
  pending_course_sd_rad_ = courseSdRad(speed_mps);
  pending_course_rad_ = degToRad(course_deg + (reverse ? 180.0 : 0.0));
  const double var = pending_course_sd_rad_ * pending_course_sd_rad_;
  if (!filter.headingKnown()) {
    filter.startHeadingFromCourse(pending_course_rad_, var);
    ++counters_.heading_resets;
    return {MeasurementStatus::kInitialized, std::nullopt, false};
  }
  Proposal<1> p;
  p.measurement =
      models::courseMeasurement(filter.state(), pending_course_rad_, pending_course_sd_rad_);
  p.gate_chi2 = cfg_.course.gate_chi2;
  if (source == HeadingSource::kCompass &&
      !(normalisedInnovation(filter.covariance(), p.measurement) <= p.gate_chi2)) {
    // The heading so far rests on the compass alone and the course contradicts it: the compass
    // calibration was wrong. Restart the heading from the course.
    filter.startHeadingFromCourse(pending_course_rad_, var);
    ++counters_.heading_resets;
    return {MeasurementStatus::kInitialized, std::nullopt, true};
  }
  return {MeasurementStatus::kFused, p, false};
}

GpsAid::CourseStep GpsAid::recordCourse(const UpdateResult& r, NavFilter& filter) {
  if (r.fused()) {
    ++counters_.course_fused;
    course_rejections_ = 0;
    return {MeasurementStatus::kFused, std::nullopt, false};
  }
  ++counters_.course_rejected;
  if (r.outcome != UpdateOutcome::kRejectedGate ||
      ++course_rejections_ < cfg_.course.rejections_to_reset) {
    return {statusOf(r), std::nullopt, false};
  }
  // The course, independent of magnetics, disagrees again and again: trust it.
  filter.startHeadingFromCourse(pending_course_rad_,
                                pending_course_sd_rad_ * pending_course_sd_rad_);
  ++counters_.heading_resets;
  course_rejections_ = 0;
  return {MeasurementStatus::kInitialized, std::nullopt, true};
}

std::optional<Proposal<1>> GpsAid::proposeSpeed(double gps_speed_mps, double measured_speed_mps,
                                                const NavFilter& filter) const {
  if (!cfg_.speed.use || !std::isfinite(gps_speed_mps) || !std::isfinite(measured_speed_mps) ||
      gps_speed_mps < cfg_.speed.min_speed_mps || measured_speed_mps < cfg_.speed.min_speed_mps) {
    return std::nullopt;
  }
  Proposal<1> p;
  p.measurement = models::gpsSpeedMeasurement(filter.state(), gps_speed_mps, measured_speed_mps,
                                              cfg_.quality.speed_sigma_mps);
  p.gate_chi2 = cfg_.speed.gate_chi2;
  return p;
}

void GpsAid::recordSpeed(const UpdateResult& r) {
  if (r.fused()) {
    ++counters_.speed_fused;
  } else {
    ++counters_.speed_rejected;
  }
}

}  // namespace nav::fusion
