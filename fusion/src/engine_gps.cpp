// The engine's GPS input: position, the heading from the GPS motion, course and speed.
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/fusion/state_starts.hpp"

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
  if (distance_.addGpsSpeed(f.time_s, f.speed_mps)) restart_position_ = true;
  frames_.ensure({f.lat_deg, f.lon_deg});
  const gps::FixSigma fix_sigma = gps::fixSigma(f, cfg_.gps.quality);
  const double sigma = fix_sigma.sigma_m;
  // A late fix: move it by what the car has done since its time.
  Eigen::Vector2d moved_since = Eigen::Vector2d::Zero();
  double turned_since = 0.0;
  if (clock_.now() && f.time_s < *clock_.now() && filter_.positionKnown()) {
    if (const auto then = history_.at(f.time_s)) {
      const NavVector& x = filter_.state();
      moved_since = Eigen::Vector2d(x(kEast), x(kNorth)) - then->position;
      turned_since = wrapPi(x(kTheta) - then->heading_rad);
    }
  }
  const EastNorth at_fix = frames_.frame()->forward({f.lat_deg, f.lon_deg});
  const EastNorth fix{at_fix.east_m + moved_since.x(), at_fix.north_m + moved_since.y()};
  const double t = clock_.now().value_or(f.time_s);
  const MeasurementStatus st = fusePosition(f, fix, fix_sigma);
  sample_status_.gps = st;
  updateGrid(false);
  if (st == MeasurementStatus::kFused || st == MeasurementStatus::kInitialized) {
    source_ = PositionSource::kGps;
    corrected_at_s_ = clock_.now().value_or(f.time_s);
    if (map_aid_) map_aid_->noteGps(f.time_s);
  }
  // The sign check questions the dead reckoning itself, which the consensus trusts: it sees
  // every fix. A fix the consensus refused is off by a jump: its position does not start a
  // heading; its course and speed (the receiver's Doppler) still may be used.
  sign_check_.addFix(t, fix, sigma, std::sqrt(filter_.covariance()(kGyroBias, kGyroBias)));
  if (st != MeasurementStatus::kRejectedInconsistent &&
      heading_.source != HeadingSource::kExternal) {
    alignFromGps(t, fix, sigma);
  }
  fuseGpsMotionAndCourse(f, turned_since, st == MeasurementStatus::kRejectedGate);
}

MeasurementStatus Engine::fusePosition(const GpsFix& f, const EastNorth& fix,
                                       const gps::FixSigma& sigma) {
  AidStatus& status = gps_.positionStatus();
  // The consensus of the fixes against the dead-reckoned path: only with a gyro (without one
  // the path is the fixes' own course) and once the heading is known (the path has a
  // direction), whether the position is known or not (a first fix may be the wrong one).
  FixConsensus::Verdict v;
  if (counters_.gyro > 0 && filter_.headingKnown()) {
    v = gps_.judge(f.time_s, fix, deadReckoned(), sigma);
    if (!v.trusted) return apply(status, f.time_s, gps_.refuseInconsistent()).status;
  }
  double bias_var = 0.0;
  AidDecision<2> d = gps_.proposePosition(f.time_s, fix, sigma, filter_, bias_var);
  if (d.action != AidAction::kRefuse) filter_.setGpsBiasVariance(bias_var);
  if ((v.chain_changed || restart_position_) && d.action == AidAction::kFuse) {
    // The fixes the position rests on were refused with hindsight, or the dead reckoning was
    // wrong: it starts again here.
    restart_position_ = false;
    d = gps_.restartPosition(filter_);
  }
  const Applied a = apply(status, f.time_s, d);
  if (d.action != AidAction::kFuse) return a.status;
  return apply(status, f.time_s, gps_.afterPositionUpdate(f.time_s, a.result, filter_), &a).status;
}

void Engine::fuseGpsMotionAndCourse(const GpsFix& f, double turned_since_rad,
                                    bool position_rejected) {
  if (position_rejected) return;  // a multipath jump: its course is suspect
  if (std::isfinite(f.course_deg) && std::isfinite(f.speed_mps)) {
    const bool had_heading = filter_.headingKnown();
    // The course is a true bearing: as a grid heading, less the plane's convergence here.
    const double course_deg = radToDeg(gridFromTrueRad(degToRad(f.course_deg)) + turned_since_rad);
    AidStatus& status = gps_.courseStatus();
    AidDecision<1> d =
        gps_.proposeCourse(course_deg, f.speed_mps, distance_.reverse(), filter_, heading_.source);
    Applied a = apply(status, f.time_s, d);
    if (d.action == AidAction::kFuse) {
      d = gps_.afterCourseUpdate(a.result, filter_);
      a = apply(status, f.time_s, d, &a);
    }
    const MeasurementStatus st = a.status;
    if (d.action == AidAction::kStart && had_heading) compass_.onHeadingRestart(filter_);
    if (st == MeasurementStatus::kFused || st == MeasurementStatus::kInitialized) {
      heading_.source = HeadingSource::kExternal;
    }
    if (!had_heading && filter_.headingKnown()) {
      noteHeadingStart(clock_.now().value_or(f.time_s), HeadingOrigin::kGpsCourse);
    }
  }
  if (distance_.speedFresh(f.time_s) && !distance_.haveOdometer()) {
    const AidDecision<1> d = gps_.proposeSpeed(f.speed_mps, distance_.speedMps(), filter_);
    if (d.action == AidAction::kFuse) {
      gps_.afterSpeedUpdate(apply(gps_.speedStatus(), f.time_s, d).result);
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
      ++heading_.restarts_from_motion;
    }
  } else {
    startFromAlignment(*sol);
    noteHeadingStart(time_s, HeadingOrigin::kGpsMotion);
  }
  heading_.source = HeadingSource::kExternal;
  alignment_.reset();
}

void Engine::startFromAlignment(const AlignmentSolution& sol) {
  const StateStart start = alignmentStart(filter_, sol);
  apply(alignment_status_, clock_.now().value_or(0.0), AidDecision<1>::startStates(start));
}

}  // namespace nav::fusion
