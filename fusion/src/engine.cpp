// The engine's push API for the gyro, compass and speed sensors, and its clock.
#include "nav/fusion/engine.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

Engine::Engine(const EngineConfig& cfg, const maps::RoadNetwork* map)
    : cfg_(cfg),
      filter_(cfg.process()),
      compass_(cfg.compass, cfg.declination_deg),
      gps_(cfg.gps),
      alignment_(cfg.alignment),
      sign_check_(cfg.sign_check),
      standstill_(cfg.standstill, cfg.gyro.noise_dps),
      distance_check_(cfg.distance),
      declination_deg_(cfg.declination_deg) {
  if (map) {
    frame_.emplace(map->frame());
    map_frame_ = true;
    map_aid_.emplace(*map, cfg.map);
  }
}

bool Engine::stale(double time_s, double max_age_s) {
  if (!last_gyro_time_s_ || time_s >= *last_gyro_time_s_ - max_age_s) return false;
  ++counters_.stale;
  return true;
}

void Engine::onTimeJump(double gap_s) {
  ++counters_.time_jumps;
  const TimeConfig& tc = cfg_.time;
  const bool was_moving = standstill_.moving(*last_gyro_time_s_);
  // Backwards the length is unknown: take the shortest gap that counts as a jump.
  const double gap = gap_s > 0.0 ? gap_s : tc.max_time_jump_s;
  double heading_sd_deg = 0.0;
  if (was_moving) {
    heading_sd_deg = std::min(tc.jump_turn_rate_dps * gap, tc.jump_max_heading_sd_deg);
    filter_.widenPosition(std::pow(speed_mps_ * filter_.state()(kOdoScale) * gap, 2));
  } else {
    // Standing: only the error of the bias estimate turns the heading over the gap.
    const double bias_sd_dps = radToDeg(std::sqrt(filter_.covariance()(kGyroBias, kGyroBias)));
    heading_sd_deg = std::min(bias_sd_dps * gap, tc.jump_max_heading_sd_deg);
    filter_.widenPosition(std::pow(tc.standing_jump_position_sd_m, 2));
  }
  if (filter_.headingKnown()) filter_.widen(kTheta, std::pow(degToRad(heading_sd_deg), 2));
  compass_.forgetTimers();
  compass_.onTurnUnknown(filter_);
  gps_.forgetTimers();
  gps_.forgetConsensus();
  standstill_.reset();
  distance_check_.reset();
  alignment_.reset();
  sign_check_.reset();
  history_.clear();
  if (map_aid_) map_aid_->resetClock();
  if (recorder_) recorder_->chainBreak();
  pending_odometer_m_ = 0.0;
  speed_time_s_.reset();  // the last speed belongs to the old time
  last_odometer_time_s_.reset();
}

void Engine::ensureFrame(const LatLon& p) {
  if (!frame_) frame_.emplace(p);  // once per drive (and at re-centring), not per sample
}

void Engine::setDeclinationDeg(double d) {
  declination_deg_ = d;
  compass_.setDeclinationDeg(d - radToDeg(grid_.convergence_rad));
}

void Engine::updateGrid(bool force) {
  if (!frame_ || !filter_.positionKnown()) return;
  const EastNorth here{filter_.state()(kEast), filter_.state()(kNorth)};
  if (!force && grid_known_ &&
      std::hypot(here.east_m - grid_at_.east_m, here.north_m - grid_at_.north_m) <
          cfg_.frame.grid_update_distance_m) {
    return;
  }
  const GridDistortion now = frame_->distortionAt(here);
  // grid heading = true heading - convergence: the same true heading under the new convergence.
  // Before the first look-up the heading was a true one (convergence taken as zero).
  filter_.turnHeading(grid_.convergence_rad - now.convergence_rad);
  grid_ = now;
  grid_at_ = here;
  grid_known_ = true;
  compass_.setDeclinationDeg(declination_deg_ - radToDeg(grid_.convergence_rad));
}

void Engine::maybeRecentre() {
  if (map_frame_ || !frame_ || !filter_.positionKnown()) return;
  const NavVector& x = filter_.state();
  if (std::hypot(x(kEast), x(kNorth)) < cfg_.frame.recentre_distance_m) return;
  // The new origin is the car: every position moves by minus the car's, and the heading turns
  // by the old plane's convergence here (the new one's is zero at its origin).
  const LatLon here = frame_->reverse({x(kEast), x(kNorth)});
  const double de = -x(kEast), dn = -x(kNorth);
  filter_.shiftPosition(de, dn);
  history_.shift(de, dn);
  dr_ += Eigen::Vector2d(de, dn);
  frame_.emplace(here);
  updateGrid(true);
  alignment_.reset();
  sign_check_.reset();
  if (recorder_) recorder_->chainBreak();
  ++counters_.frame_recentres;
}

void Engine::setStart(const LatLon& p, std::optional<double> heading_deg) {
  ensureFrame(p);
  const EastNorth e = frame_->forward(p);
  filter_.startPosition(e.east_m, e.north_m, cfg_.start.position_sd_m);
  source_ = PositionSource::kDeadReckoning;
  updateGrid(true);
  if (heading_deg) {
    filter_.startHeading(gridFromTrueRad(degToRad(*heading_deg)),
                         std::pow(degToRad(cfg_.start.heading_sd_deg), 2));
    heading_source_ = HeadingSource::kExternal;
    noteHeadingStart(last_gyro_time_s_.value_or(0.0), HeadingOrigin::kStart);
  }
}

void Engine::noteHeadingStart(double time_s, HeadingOrigin origin) {
  if (heading_started_s_) return;
  heading_started_s_ = time_s;
  heading_origin_ = origin;
}

double Engine::sensorDistance(double time_s, double dt_s) {
  if (have_odometer_) {
    const double d = pending_odometer_m_;
    pending_odometer_m_ = 0.0;
    return d;
  }
  if (speed_time_s_ && time_s - *speed_time_s_ <= cfg_.time.speed_timeout_s) {
    return speed_mps_ * dt_s * (reverse_ ? -1.0 : 1.0);
  }
  return 0.0;
}

double Engine::takeDistance(double time_s, double dt_s) {
  const double d = sensorDistance(time_s, dt_s);
  distance_check_.addSensorDistance(d);
  if (!distance_check_.stuck()) return d;
  // The sensor is stuck: the GPS speed gives the true distance (the filter scales the
  // measured one by the odometer scale, so it is divided by it here).
  return distance_check_.distanceFromGps(time_s, dt_s) * (reverse_ ? -1.0 : 1.0) /
         filter_.state()(kOdoScale);
}

void Engine::pushGyro(const GyroSample& s) {
  if (checkGyro(s, cfg_.limits) != SampleCheck::kOk) {
    ++counters_.gyro_invalid;
    return;
  }
  if (last_gyro_time_s_ && s.time_s < *last_gyro_time_s_ &&
      s.time_s >= *last_gyro_time_s_ - cfg_.time.max_disorder_s) {
    ++counters_.gyro_out_of_order;
    return;
  }
  ++counters_.gyro;
  const double dt = last_gyro_time_s_ ? s.time_s - *last_gyro_time_s_ : 0.0;
  if (dt > cfg_.time.max_time_jump_s || dt < 0.0) {
    onTimeJump(dt);  // nothing is integrated over it
    last_gyro_time_s_ = s.time_s;
    return;
  }
  last_gyro_time_s_ = s.time_s;
  bridging_gyro_gap_ = false;
  if (dt > 0.0 && dt <= cfg_.gyro.max_step_s) {
    gyro_interval_s_ = gyro_interval_s_ > 0.0 ? 0.9 * gyro_interval_s_ + 0.1 * dt : dt;
  }
  integrateGyro(s.time_s, dt, degToRad(cfg_.gyro_sign * s.yaw_rate_dps));
}

bool Engine::bridgeGyroGap(double time_s) {
  if (!last_gyro_time_s_ || !std::isfinite(time_s)) return false;
  const double dt = time_s - *last_gyro_time_s_;
  if (dt <= 0.0) return bridging_gyro_gap_;
  if (dt > cfg_.time.max_time_jump_s) {
    // The clock jumped (during the gap too): nothing is integrated over it, as for the gyro.
    if (!bridging_gyro_gap_) return false;
    onTimeJump(dt);
    last_gyro_time_s_ = time_s;
    return true;
  }
  if (!bridging_gyro_gap_) {
    // A slower sensor between two gyro samples, or a gap the clock treats as a jump.
    const double late_after_s =
        gyro_interval_s_ > 0.0 ? 1.5 * gyro_interval_s_ : cfg_.gyro.max_step_s;
    if (dt < late_after_s) return false;
    bridging_gyro_gap_ = true;
    ++counters_.gyro_gaps_bridged;
  }
  ++counters_.gyro_bridged_steps;
  last_gyro_time_s_ = time_s;
  predictTurnUnknown(time_s, dt);
  afterMeasurements(time_s);
  return true;
}

void Engine::predictTurnUnknown(double time_s, double dt) {
  compass_.onTurnUnknown(filter_);
  if (filter_.headingKnown()) {
    filter_.widen(kTheta, std::pow(degToRad(cfg_.time.jump_turn_rate_dps) * dt, 2));
  }
  MotionStep step;
  step.dt_s = dt;
  step.yaw_rate_rad_s = filter_.state()(kGyroBias);  // no turn: (Omega_o - b) / (1 + e) = 0
  step.distance_m = takeDistance(time_s, dt);
  predictStep(time_s, step);
}

bool Engine::predictWithoutGyro(double time_s) {
  if (!std::isfinite(time_s)) return false;
  if (!last_gyro_time_s_) {
    last_gyro_time_s_ = time_s;
    ++counters_.steps_without_gyro;
    return true;
  }
  const double dt = time_s - *last_gyro_time_s_;
  if (dt < 0.0 && dt >= -cfg_.time.max_disorder_s) {
    ++counters_.stale;
    return false;
  }
  ++counters_.steps_without_gyro;
  if (dt == 0.0) return true;
  if (dt > cfg_.time.max_time_jump_s || dt < 0.0) {
    onTimeJump(dt);  // nothing is integrated over it
    last_gyro_time_s_ = time_s;
    return true;
  }
  last_gyro_time_s_ = time_s;
  predictTurnUnknown(time_s, dt);
  return true;
}

void Engine::afterSamplesWithoutGyro(double time_s) { afterMeasurements(time_s); }

void Engine::predictStep(double time_s, const MotionStep& step) {
  if (step.dt_s > 0.0) {
    MotionStep in_plane = step;
    in_plane.plane_scale = grid_.scale;
    if (recorder_) recorder_->beforePredict(filter_);
    filter_.predict(in_plane);
    if (recorder_) recorder_->afterPredict(time_s, in_plane, filter_);
  }
  afterMotion(time_s, step);
}

void Engine::afterMeasurements(double time_s) {
  updateGrid(false);
  feedMap(time_s);
  if (filter_.positionKnown()) {
    history_.push(time_s, {filter_.state()(kEast), filter_.state()(kNorth)},
                  filter_.state()(kTheta));
  }
  maybeRecentre();
}

void Engine::integrateGyro(double time_s, double dt_s, double rate_rad_s) {
  MotionStep step;
  step.dt_s = dt_s;
  step.yaw_rate_rad_s = rate_rad_s;
  // Held only while the rate is that of a still car: the first sample of a turn from a stop
  // comes before the speed that says the car moves.
  const double noise = degToRad(cfg_.gyro.noise_dps) * cfg_.standstill.max_spread_sigmas;
  step.still =
      standstill_.still(time_s) && std::abs(rate_rad_s - filter_.state()(kGyroBias)) <= noise;
  step.distance_m = takeDistance(time_s, dt_s);
  if (dt_s > cfg_.gyro.max_step_s) {
    // A gap: the turn during it is unknown. Widen the heading by what the last rate implies.
    ++counters_.gyro_gaps;
    const double unknown = 0.5 * std::abs(rate_rad_s) * dt_s + degToRad(1.0);
    if (filter_.headingKnown()) filter_.widen(kTheta, unknown * unknown);
    step.yaw_rate_rad_s = filter_.state()(kGyroBias);  // integrate no turn over it
    compass_.onTurnUnknown(filter_);
  }
  predictStep(time_s, step);
  const AidDecision<1> zupt = standstill_.addGyro(time_s, rate_rad_s, filter_);
  if (zupt.action == AidAction::kFuse) {
    AidStatus& status = standstill_.status();
    const Applied a = apply(status, time_s, zupt);
    // Still windows that agree on a bias the filter is too sure is wrong: it moved, and turned
    // the heading since it was last checked. Widened both, the window is fused again.
    const AidDecision<1> widen = standstill_.afterUpdate(time_s, a.result, filter_);
    if (widen.action == AidAction::kWiden) {
      standstill_.afterUpdate(time_s, apply(status, time_s, widen).result, filter_);
    }
  }
  afterMeasurements(time_s);
}

void Engine::afterMotion(double time_s, const MotionStep& step) {
  const double turn = filter_.lastPropagation().turn_rad;
  const double true_distance = step.distance_m * filter_.state()(kOdoScale);
  last_step_distance_m_ = true_distance;
  distance_m_ += std::abs(true_distance);
  if (filter_.headingKnown()) {
    // The dead-reckoned path: the filter's heading, never a fix's position.
    const double theta = filter_.state()(kTheta);
    dr_ += true_distance * grid_.scale * Eigen::Vector2d(std::sin(theta), std::cos(theta));
    dr_travelled_m_ += std::abs(true_distance);
  }
  if (heading_source_ != HeadingSource::kExternal) {
    if (alignment_.expired(time_s)) alignment_.reset();
    alignment_.addMotion(time_s, turn, true_distance);
  }
  sign_check_.addMotion(time_s, turn, true_distance);
  if (filter_.positionKnown() && source_ == PositionSource::kNone) {
    source_ = PositionSource::kDeadReckoning;
  }
}

void Engine::pushCompass(const CompassSample& s) {
  if (checkCompass(s) != SampleCheck::kOk) {
    ++counters_.compass_invalid;
    sample_status_.compass = MeasurementStatus::kRejectedInvalid;
    return;
  }
  if (stale(s.time_s, cfg_.time.max_disorder_s)) return;
  ++counters_.compass;
  const Eigen::Vector2d z(s.mag_x, s.mag_y);
  sign_check_.addCompass(z);
  const bool had_heading = filter_.headingKnown();
  AidStatus& status = compass_.status();
  const AidDecision<2> d =
      compass_.propose(s.time_s, z, filter_, heading_source_ == HeadingSource::kExternal,
                       standstill_.speedZero(s.time_s));
  if (!had_heading && filter_.headingKnown()) {
    heading_source_ = HeadingSource::kCompass;
    noteHeadingStart(s.time_s, HeadingOrigin::kCompass);
  }
  Applied a = apply(status, s.time_s, d);
  if (d.action == AidAction::kFuse) {
    a = apply(status, s.time_s, compass_.afterUpdate(s.time_s, a.result, filter_), &a);
  }
  sample_status_.compass = a.status;
}

CompassCalibrationState Engine::compassState() const { return compass_.calibration().state(); }

void Engine::pushSpeed(const SpeedSample& s) {
  if (checkSpeed(s, cfg_.limits) != SampleCheck::kOk) {
    ++counters_.speed_invalid;
    return;
  }
  if (stale(s.time_s, cfg_.time.max_disorder_s)) return;
  ++counters_.speed;
  speed_mps_ = s.speed_mps;
  speed_time_s_ = s.time_s;
  reverse_ = s.reverse;
  if (!have_odometer_) standstill_.addSpeed(s.time_s, speedForStandstill(s.time_s, s.speed_mps));
}

bool Engine::implausibleOdometerStep(const OdometerSample& s) const {
  const double step = s.odometer_m - last_odometer_m_;
  if (step < 0.0) return true;
  const double dt = last_odometer_time_s_ ? std::max(s.time_s - *last_odometer_time_s_, 0.0) : 0.0;
  return step > cfg_.limits.max_speed_mps * dt + cfg_.distance.odometer_step_margin_m;
}

double Engine::speedForStandstill(double time_s, double sensor_speed_mps) const {
  return distance_check_.gpsSpeedWhileStuck(time_s).value_or(sensor_speed_mps);
}

void Engine::pushOdometer(const OdometerSample& s) {
  if (!std::isfinite(s.odometer_m) || !std::isfinite(s.time_s)) {
    ++counters_.odometer_invalid;
    return;
  }
  if (stale(s.time_s, cfg_.time.max_disorder_s)) return;
  if (have_odometer_ && implausibleOdometerStep(s)) {
    // Backwards (a reset counter) or further than the car can drive: not driven. The count
    // starts again from this reading.
    ++counters_.odometer_invalid;
    last_odometer_m_ = s.odometer_m;
    last_odometer_time_s_ = s.time_s;
    return;
  }
  ++counters_.odometer;
  if (have_odometer_) {
    const double step = s.odometer_m - last_odometer_m_;
    pending_odometer_m_ += step * (s.reverse ? -1.0 : 1.0);
    if (last_odometer_time_s_ && s.time_s > *last_odometer_time_s_) {
      const double speed = step / (s.time_s - *last_odometer_time_s_);
      standstill_.addSpeed(s.time_s, speedForStandstill(s.time_s, speed));
    }
  }
  last_odometer_m_ = s.odometer_m;
  last_odometer_time_s_ = s.time_s;
  have_odometer_ = true;
  reverse_ = s.reverse;
}

}  // namespace nav::fusion
