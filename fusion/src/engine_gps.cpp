// The engine's GPS input: position, the heading from the GPS motion, course and speed.
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"

namespace nav::fusion {

void Engine::pushGps(const GpsFix& raw) {
  if (checkGpsFix(raw) != SampleCheck::kOk) {
    ++counters_.gps_invalid;
    sample_status_.gps = MeasurementStatus::kRejectedInvalid;
    return;
  }
  if (stale(raw.time_s, cfg_.gps.max_age_s)) return;
  ++counters_.gps;
  // A speed or course its own fixes' motion contradicts is not used (a GPX made into NMEA).
  const GpsFix f = gps_.screenMotion(raw, gps::fixSigma(raw, cfg_.gps.quality));
  // Before the position's verdict: a stuck distance sensor makes the fixes look wrong. Found
  // stuck now, the dead reckoning since it stuck was wrong, not the fixes: the position starts
  // again at the next trusted fix (the receiver's error state would otherwise keep the gap).
  const std::size_t stuck_before = distance_check_.episodes();
  distance_check_.addGpsSpeed(f.time_s, f.speed_mps);
  if (distance_check_.episodes() > stuck_before) restart_position_ = true;
  ensureFrame({f.lat_deg, f.lon_deg});
  const gps::FixSigma fix_sigma = gps::fixSigma(f, cfg_.gps.quality);
  const double sigma = fix_sigma.sigma_m;
  // A late fix: move it by what the car has done since its time.
  Eigen::Vector2d moved_since = Eigen::Vector2d::Zero();
  double turned_since = 0.0;
  if (last_gyro_time_s_ && f.time_s < *last_gyro_time_s_ && filter_.positionKnown()) {
    if (const auto then = history_.at(f.time_s)) {
      const NavVector& x = filter_.state();
      moved_since = Eigen::Vector2d(x(kEast), x(kNorth)) - then->position;
      turned_since = wrapPi(x(kTheta) - then->heading_rad);
    }
  }
  const EastNorth at_fix = frame_->forward({f.lat_deg, f.lon_deg});
  const EastNorth fix{at_fix.east_m + moved_since.x(), at_fix.north_m + moved_since.y()};
  const double t = last_gyro_time_s_.value_or(f.time_s);
  const MeasurementStatus st = fusePosition(f, fix, fix_sigma);
  sample_status_.gps = st;
  updateGrid(false);
  if (st == MeasurementStatus::kFused || st == MeasurementStatus::kInitialized) {
    source_ = PositionSource::kGps;
    if (map_aid_) map_aid_->noteGps(f.time_s);
  }
  // The sign check questions the dead reckoning itself, which the consensus trusts: it sees
  // every fix. A fix the consensus refused is off by a jump: its position does not start a
  // heading; its course and speed (the receiver's Doppler) still may be used.
  sign_check_.addFix(t, fix, sigma, std::sqrt(filter_.covariance()(kGyroBias, kGyroBias)));
  if (st != MeasurementStatus::kRejectedInconsistent &&
      heading_source_ != HeadingSource::kExternal) {
    alignFromGps(t, fix, sigma);
  }
  fuseGpsMotionAndCourse(f, turned_since, st == MeasurementStatus::kRejectedGate);
}

MeasurementStatus Engine::fusePosition(const GpsFix& f, const EastNorth& fix,
                                       const gps::FixSigma& sigma) {
  // The consensus of the fixes against the dead-reckoned path: only with a gyro (without one
  // the path is the fixes' own course) and once the heading is known (the path has a
  // direction), whether the position is known or not (a first fix may be the wrong one).
  FixConsensus::Verdict v;
  if (counters_.gyro > 0 && filter_.headingKnown()) {
    v = gps_.judge(f.time_s, fix, deadReckoned(), sigma);
    if (!v.trusted) return gps_.refuse();
  }
  GpsAid::PositionStep step = gps_.proposePosition(f.time_s, fix, sigma, filter_);
  if ((v.chain_changed || restart_position_) && step.proposal) {
    // The fixes the position rests on were refused with hindsight, or the dead reckoning was
    // wrong: it starts again here.
    restart_position_ = false;
    return gps_.restartPosition(fix, filter_);
  }
  if (!step.proposal) return step.status;
  const UpdateResult r = applyProposal(*step.proposal);
  return gps_.recordPosition(f.time_s, fix, step.proposal->measurement, r, filter_);
}

void Engine::fuseGpsMotionAndCourse(const GpsFix& f, double turned_since_rad,
                                    bool position_rejected) {
  if (position_rejected) return;  // a multipath jump: its course is suspect
  if (std::isfinite(f.course_deg) && std::isfinite(f.speed_mps)) {
    const bool had_heading = filter_.headingKnown();
    // The course is a true bearing: as a grid heading, less the plane's convergence here.
    const double course_deg = radToDeg(gridFromTrueRad(degToRad(f.course_deg)) + turned_since_rad);
    GpsAid::CourseStep c =
        gps_.proposeCourse(course_deg, f.speed_mps, reverse_, filter_, heading_source_);
    if (c.proposal) {
      const UpdateResult r = applyProposal(*c.proposal);
      c = gps_.recordCourse(r, filter_);
    }
    if (c.heading_restarted) compass_.onHeadingRestart(filter_);
    if (c.status == MeasurementStatus::kFused || c.status == MeasurementStatus::kInitialized) {
      heading_source_ = HeadingSource::kExternal;
    }
    if (!had_heading && filter_.headingKnown()) {
      noteHeadingStart(last_gyro_time_s_.value_or(f.time_s), HeadingOrigin::kGpsCourse);
    }
  }
  const bool speed_fresh =
      speed_time_s_ && std::abs(f.time_s - *speed_time_s_) <= cfg_.time.speed_timeout_s;
  if (speed_fresh && !have_odometer_) {
    if (auto p = gps_.proposeSpeed(f.speed_mps, speed_mps_, filter_)) {
      gps_.recordSpeed(applyProposal(*p));
    }
  }
}

void Engine::alignFromGps(double time_s, const EastNorth& fix, double sigma_m) {
  alignment_.addFix(time_s, fix, sigma_m, std::sqrt(filter_.covariance()(kGyroBias, kGyroBias)));
  const auto sol = alignment_.solve();
  if (!sol) return;
  if (filter_.headingKnown()) {
    // The heading rests on an uncalibrated compass: the GPS motion now knows it too.
    const double y = wrapPi(sol->heading_rad - filter_.state()(kTheta));
    const double s = filter_.covariance()(kTheta, kTheta) + sol->covariance(0, 0);
    if (y * y / s > cfg_.gps.course.gate_chi2) {
      startFromAlignment(*sol);
      compass_.onHeadingRestart(filter_);
      ++heading_restarts_from_motion_;
    }
  } else {
    startFromAlignment(*sol);
    noteHeadingStart(time_s, HeadingOrigin::kGpsMotion);
  }
  heading_source_ = HeadingSource::kExternal;
  alignment_.reset();
}

void Engine::startFromAlignment(const AlignmentSolution& sol) {
  // (theta, b, east, north) from the fit; the position's error is then mostly the receiver's
  // correlated error over the fit (the fit averages it): P_pp = fit + var(c), P_pc = -var(c).
  // The fit is of the motion's direction, the course theta + delta: theta's error includes
  // delta's (P_theta,delta = -var(delta)), as a course's does.
  const double c = filter_.gpsBiasVariance();
  const double vd = filter_.covariance()(kCourseOffset, kCourseOffset);
  const double bias = filter_.state()(kGyroBias) + sol.bias_correction_rad_s;
  filter_.startHeading(sol.heading_rad, sol.covariance(0, 0));
  filter_.startPosition(sol.position.east_m, sol.position.north_m, 1.0);
  Eigen::Matrix<double, 7, 7> P = Eigen::Matrix<double, 7, 7>::Zero();
  P.topLeftCorner<4, 4>() = sol.covariance;
  P(0, 0) += vd;
  P(0, 6) = P(6, 0) = -vd;
  P(6, 6) = vd;
  P(2, 2) += c;
  P(3, 3) += c;
  P(4, 4) = P(5, 5) = c;
  P(2, 4) = P(4, 2) = P(3, 5) = P(5, 3) = -c;
  Eigen::Matrix<double, 7, 1> v;
  v << sol.heading_rad, bias, sol.position.east_m, sol.position.north_m, 0.0, 0.0, 0.0;
  filter_.startStates<7>(
      {kTheta, kGyroBias, kEast, kNorth, kGpsBiasEast, kGpsBiasNorth, kCourseOffset}, v, P);
}

}  // namespace nav::fusion
