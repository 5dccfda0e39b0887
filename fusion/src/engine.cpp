// The engine's push API for the gyro, compass and speed sensors, and its clock.
#include "nav/fusion/engine.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

namespace {

std::optional<LocalFrame> mapFrame(const maps::RoadNetwork* map) {
  if (!map) return std::nullopt;
  return map->frame();
}

}  // namespace

Engine::Engine(const EngineConfig& cfg, const maps::RoadNetwork* map)
    : cfg_(cfg),
      filter_(cfg.process()),
      clock_(cfg.time, cfg.gyro.max_step_s),
      distance_(cfg.distance, cfg.time, cfg.limits),
      frames_(cfg.frame, cfg.declination_deg, mapFrame(map)),
      compass_(cfg.compass, cfg.declination_deg),
      gps_(cfg.gps),
      alignment_(cfg.alignment),
      sign_check_(cfg.sign_check),
      standstill_(cfg.standstill, cfg.gyro.noise_dps) {
  if (map) map_aid_.emplace(*map, cfg.map);
}

bool Engine::stale(double time_s, double max_age_s) {
  if (!clock_.stale(time_s, max_age_s)) return false;
  ++counters_.stale;
  return true;
}

void Engine::onTimeJump(double gap_s, double was_at_s) {
  ++counters_.time_jumps;
  const TimeConfig& tc = cfg_.time;
  const bool was_moving = standstill_.moving(was_at_s);
  // Backwards the length is unknown: take the shortest gap that counts as a jump.
  const double gap = gap_s > 0.0 ? gap_s : tc.max_time_jump_s;
  double heading_sd_deg = 0.0;
  if (was_moving) {
    heading_sd_deg = std::min(tc.jump_turn_rate_dps * gap, tc.jump_max_heading_sd_deg);
    filter_.widenPosition(std::pow(distance_.speedMps() * filter_.state()(kOdoScale) * gap, 2));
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
  distance_.onTimeJump();
  alignment_.reset();
  sign_check_.reset();
  history_.clear();
  if (map_aid_) map_aid_->resetClock();
  if (recorder_) recorder_->chainBreak();
}

void Engine::setDeclinationDeg(double d) {
  frames_.setDeclinationDeg(d);
  compass_.setDeclinationDeg(frames_.compassDeclinationDeg());
}

void Engine::updateGrid(bool force) {
  if (!filter_.positionKnown()) return;
  const EastNorth here{filter_.state()(kEast), filter_.state()(kNorth)};
  const std::optional<double> turn = frames_.updateGrid(here, force);
  if (!turn) return;
  filter_.turnHeading(*turn);
  compass_.setDeclinationDeg(frames_.compassDeclinationDeg());
}

void Engine::maybeRecentre() {
  if (!filter_.positionKnown()) return;
  const NavVector& x = filter_.state();
  const std::optional<Eigen::Vector2d> shift = frames_.recentre({x(kEast), x(kNorth)});
  if (!shift) return;
  filter_.shiftPosition(shift->x(), shift->y());
  history_.shift(shift->x(), shift->y());
  travel_.dead_reckoned += *shift;
  updateGrid(true);
  alignment_.reset();
  sign_check_.reset();
  if (recorder_) recorder_->chainBreak();
  ++counters_.frame_recentres;
}

void Engine::setStart(const LatLon& p, std::optional<double> heading_deg) {
  frames_.ensure(p);
  const EastNorth e = frames_.frame()->forward(p);
  filter_.startPosition(e.east_m, e.north_m, cfg_.start.position_sd_m);
  source_ = PositionSource::kDeadReckoning;
  updateGrid(true);
  if (heading_deg) {
    filter_.startHeading(gridFromTrueRad(degToRad(*heading_deg)),
                         std::pow(degToRad(cfg_.start.heading_sd_deg), 2));
    heading_.source = HeadingSource::kExternal;
    noteHeadingStart(clock_.now().value_or(0.0), HeadingOrigin::kStart);
  }
}

void Engine::noteHeadingStart(double time_s, HeadingOrigin origin) {
  if (heading_.started_s) return;
  heading_.started_s = time_s;
  heading_.origin = origin;
}

void Engine::pushGyro(const GyroSample& s) {
  if (checkGyro(s, cfg_.limits) != SampleCheck::kOk) {
    ++counters_.gyro_invalid;
    return;
  }
  const ClockStep t = clock_.gyro(s.time_s);
  if (t.kind == ClockStep::Kind::kOutOfOrder) {
    ++counters_.gyro_out_of_order;
    return;
  }
  ++counters_.gyro;
  if (t.kind == ClockStep::Kind::kJump) {
    onTimeJump(t.dt_s, t.previous_s);  // nothing is integrated over it
    return;
  }
  integrateGyro(s.time_s, t.dt_s, degToRad(cfg_.gyro_sign * s.yaw_rate_dps));
}

bool Engine::bridgeGyroGap(double time_s) {
  const ClockStep t = clock_.bridge(time_s);
  switch (t.kind) {
    case ClockStep::Kind::kJump:
      onTimeJump(t.dt_s, t.previous_s);
      return true;
    case ClockStep::Kind::kStep:
      ++counters_.gyro_bridged_steps;
      predictTurnUnknown(time_s, t.dt_s);
      afterMeasurements(time_s);
      return true;
    case ClockStep::Kind::kNone:
      return clock_.bridging();
    case ClockStep::Kind::kInvalid:
    case ClockStep::Kind::kOutOfOrder:
      break;
  }
  return false;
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
  const ClockStep t = clock_.withoutGyro(time_s);
  switch (t.kind) {
    case ClockStep::Kind::kInvalid:
      return false;
    case ClockStep::Kind::kOutOfOrder:
      ++counters_.stale;
      return false;
    case ClockStep::Kind::kNone:
      break;
    case ClockStep::Kind::kJump:
      onTimeJump(t.dt_s, t.previous_s);  // nothing is integrated over it
      break;
    case ClockStep::Kind::kStep:
      predictTurnUnknown(time_s, t.dt_s);
      break;
  }
  ++counters_.steps_without_gyro;
  return true;
}

void Engine::afterSamplesWithoutGyro(double time_s) { afterMeasurements(time_s); }

void Engine::predictStep(double time_s, const MotionStep& step) {
  if (step.dt_s > 0.0) {
    MotionStep in_plane = step;
    in_plane.plane_scale = frames_.grid().scale;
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
  travel_.last_step_m = true_distance;
  travel_.distance_m += std::abs(true_distance);
  if (filter_.headingKnown()) {
    // The dead-reckoned path: the filter's heading, never a fix's position.
    const double theta = filter_.state()(kTheta);
    travel_.dead_reckoned +=
        true_distance * frames_.grid().scale * Eigen::Vector2d(std::sin(theta), std::cos(theta));
  }
  if (heading_.source != HeadingSource::kExternal) {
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
      compass_.propose(s.time_s, z, filter_, heading_.source == HeadingSource::kExternal,
                       standstill_.speedZero(s.time_s));
  if (!had_heading && filter_.headingKnown()) {
    heading_.source = HeadingSource::kCompass;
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
  distance_.addSpeed(s);
  if (!distance_.haveOdometer()) {
    standstill_.addSpeed(s.time_s, distance_.speedForStandstill(s.time_s, s.speed_mps));
  }
}

void Engine::pushOdometer(const OdometerSample& s) {
  if (!std::isfinite(s.odometer_m) || !std::isfinite(s.time_s)) {
    ++counters_.odometer_invalid;
    return;
  }
  if (stale(s.time_s, cfg_.time.max_disorder_s)) return;
  const DistanceSource::OdometerStep step = distance_.addOdometer(s);
  if (step.refused) {
    ++counters_.odometer_invalid;
    return;
  }
  ++counters_.odometer;
  if (step.speed_mps) {
    standstill_.addSpeed(s.time_s, distance_.speedForStandstill(s.time_s, *step.speed_mps));
  }
}

}  // namespace nav::fusion
