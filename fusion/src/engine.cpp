#include "nav/fusion/engine.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

Engine::Engine(const EngineConfig& cfg, const maps::RoadNetwork* map)
    : cfg_(cfg), heading_(cfg.heading), position_(cfg.position) {
  if (map) {
    frame_.emplace(map->frame());
    map_aid_.emplace(*map, cfg.map);
  }
}

bool Engine::stationary(double t) const {
  return t - speed_time_s_ <= cfg_.speed_timeout_s && speed_mps_ < cfg_.stationary_speed_mps;
}

bool Engine::stale(double time_s, double max_age_s) {
  if (!have_gyro_ || time_s >= last_gyro_time_s_ - max_age_s) return false;
  ++counters_.stale;
  return true;
}

void Engine::onTimeJump(double gap_s) {
  ++counters_.time_jumps;
  const bool was_moving = last_gyro_time_s_ - speed_time_s_ <= cfg_.speed_timeout_s &&
                          speed_mps_ >= cfg_.stationary_speed_mps;
  // Backwards the length is unknown: take the shortest gap that counts as a jump.
  const double gap = gap_s > 0.0 ? gap_s : cfg_.max_time_jump_s;
  if (was_moving) {
    heading_.widenHeading(std::min(cfg_.jump_turn_rate_dps * gap, cfg_.jump_max_heading_sd_deg));
    position_.inflate(speed_mps_ * position_.odoScale() * gap);
  } else {
    // Standing: only the error of the bias estimate turns the heading over the gap.
    const double bias_sd_dps = radToDeg(std::sqrt(heading_.covariance()(kGyroBias, kGyroBias)));
    heading_.widenHeading(std::min(bias_sd_dps * gap, cfg_.jump_max_heading_sd_deg));
    position_.inflate(1.0);
  }
  heading_.resetClock();
  history_.clear();
  if (map_aid_) map_aid_->resetClock();
  pending_odometer_m_ = 0.0;
  speed_time_s_ = -1e300;  // the last speed belongs to the old time
}

void Engine::ensureFrame(const LatLon& p) {
  if (!frame_) frame_.emplace(p);  // once per drive, not per sample
}

void Engine::setStart(const LatLon& p, double sd_m, std::optional<double> heading_deg,
                      double heading_sd_deg) {
  ensureFrame(p);
  position_.initialize(frame_->forward(p), sd_m);
  source_ = PositionSource::kDeadReckoning;
  if (heading_deg) heading_.initializeHeading(*heading_deg, heading_sd_deg);
}

void Engine::pushGyro(const GyroSample& s) {
  if (checkGyro(s, cfg_.limits) != SampleCheck::kOk) {
    ++counters_.gyro_invalid;
    return;
  }
  if (have_gyro_ && s.time_s < last_gyro_time_s_ &&
      s.time_s >= last_gyro_time_s_ - cfg_.max_disorder_s) {
    ++counters_.gyro_out_of_order;
    return;
  }
  ++counters_.gyro;
  const double dt = have_gyro_ ? s.time_s - last_gyro_time_s_ : 0.0;
  if (dt > cfg_.max_time_jump_s || dt < 0.0) {
    // A jump of the clock: nothing is integrated over it.
    onTimeJump(dt);
    last_gyro_time_s_ = s.time_s;
    return;
  }
  last_gyro_time_s_ = s.time_s;
  have_gyro_ = true;
  const double rate = cfg_.gyro_sign * s.yaw_rate_dps;
  const bool still = stationary(s.time_s);
  const double heading_before = heading_.state()(kTheta);
  heading_.predict(dt, rate, still);

  // Distance over the step: the odometer's increments when there is one, else speed * dt.
  double distance = 0.0;
  if (have_odometer_) {
    distance = pending_odometer_m_;
    pending_odometer_m_ = 0.0;
  } else if (s.time_s - speed_time_s_ <= cfg_.speed_timeout_s) {
    distance = speed_mps_ * dt * (reverse_ ? -1.0 : 1.0);
  }
  if (heading_.initialized() && position_.initialized()) {
    const double turn = wrapPi(heading_.state()(kTheta) - heading_before);
    const double mid = heading_before + 0.5 * turn;
    position_.predict(distance, mid, heading_.headingVarianceRad2(), dt);
    if (source_ == PositionSource::kNone) source_ = PositionSource::kDeadReckoning;
    if (map_aid_) {
      map_aid_->addMotion(std::abs(distance) * position_.odoScale(), turn, heading_.state()(kTheta),
                          position_.position());
      if (map_aid_->step(s.time_s, speed_mps_ * position_.odoScale(), reverse_, heading_,
                         position_)) {
        source_ = PositionSource::kMap;
      }
    }
  }
  distance_m_ += std::abs(distance) * position_.odoScale();
  if (position_.initialized()) {
    const EastNorth p = position_.position();
    history_.push(s.time_s, {p.east_m, p.north_m}, heading_.state()(kTheta));
  }
}

void Engine::pushCompass(const CompassSample& s) {
  if (checkCompass(s) != SampleCheck::kOk) {
    ++counters_.compass_invalid;
    return;
  }
  if (stale(s.time_s, cfg_.max_disorder_s)) return;
  ++counters_.compass;
  heading_.updateCompass(s.time_s, s.mag_x, s.mag_y);
}

void Engine::pushSpeed(const SpeedSample& s) {
  if (checkSpeed(s, cfg_.limits) != SampleCheck::kOk) {
    ++counters_.speed_invalid;
    return;
  }
  if (stale(s.time_s, cfg_.max_disorder_s)) return;
  ++counters_.speed;
  speed_mps_ = s.speed_mps;
  speed_time_s_ = s.time_s;
  reverse_ = s.reverse;
}

void Engine::pushOdometer(const OdometerSample& s) {
  if (!std::isfinite(s.odometer_m) || !std::isfinite(s.time_s) ||
      (have_odometer_ && s.odometer_m < last_odometer_m_)) {
    ++counters_.odometer_invalid;
    return;
  }
  if (stale(s.time_s, cfg_.max_disorder_s)) return;
  ++counters_.odometer;
  if (have_odometer_) {
    pending_odometer_m_ += (s.odometer_m - last_odometer_m_) * (s.reverse ? -1.0 : 1.0);
  }
  last_odometer_m_ = s.odometer_m;
  have_odometer_ = true;
  reverse_ = s.reverse;
}

void Engine::pushGps(const GpsFix& f) {
  if (checkGpsFix(f) != SampleCheck::kOk) {
    ++counters_.gps_invalid;
    return;
  }
  if (stale(f.time_s, cfg_.max_gps_age_s)) return;
  ++counters_.gps;
  ensureFrame({f.lat_deg, f.lon_deg});
  const double sigma = gps::horizontalSigmaM(f, cfg_.gps_quality);
  // A late fix: move it by what the car has done since its time.
  Eigen::Vector2d moved_since = Eigen::Vector2d::Zero();
  double turned_since_deg = 0.0;
  if (have_gyro_ && f.time_s < last_gyro_time_s_ && position_.initialized()) {
    if (const auto then = history_.at(f.time_s)) {
      const EastNorth now = position_.position();
      moved_since = Eigen::Vector2d(now.east_m, now.north_m) - then->position;
      turned_since_deg = radToDeg(wrapPi(heading_.state()(kTheta) - then->heading_rad));
    }
  }
  const EastNorth at_fix = frame_->forward({f.lat_deg, f.lon_deg});
  const MeasurementStatus st = position_.updateGps(
      {at_fix.east_m + moved_since.x(), at_fix.north_m + moved_since.y()}, sigma);
  if (st == MeasurementStatus::kFused || st == MeasurementStatus::kInitialized) {
    source_ = PositionSource::kGps;
    if (map_aid_) map_aid_->noteGps(f.time_s);
  }
  if (st == MeasurementStatus::kRejectedGate) return;  // a multipath jump: its course is suspect
  if (cfg_.use_gps_course && std::isfinite(f.course_deg) && std::isfinite(f.speed_mps)) {
    heading_.updateGpsCourse(f.course_deg + turned_since_deg, f.speed_mps, reverse_);
  }
  if (cfg_.use_gps_speed && std::isfinite(f.speed_mps) &&
      f.time_s - speed_time_s_ <= cfg_.speed_timeout_s && !have_odometer_) {
    position_.updateGpsSpeed(f.speed_mps, speed_mps_);
  }
}

EngineState Engine::saveState() const {
  EngineState s;
  s.gyro_bias_dps = heading_.gyroBiasDps();
  s.compass_calibrated = heading_.compassCalibrated();
  s.mag_off_x = heading_.magOffX();
  s.mag_off_y = heading_.magOffY();
  s.mag_amp_x = heading_.magAmpX();
  s.mag_amp_y = heading_.magAmpY();
  s.odo_scale = position_.odoScale();
  s.gyro_scale_error = heading_.gyroScale();
  const Estimate e = estimate();
  s.has_position = std::isfinite(e.lat_deg);
  s.lat_deg = e.lat_deg;
  s.lon_deg = e.lon_deg;
  s.has_heading = heading_.initialized();
  s.heading_deg = e.heading_deg;
  return s;
}

void Engine::restoreState(const EngineState& s) {
  heading_.setGyroBias(s.gyro_bias_dps, 0.05);
  if (cfg_.heading.estimate_gyro_scale) heading_.setGyroScale(s.gyro_scale_error, 0.005);
  if (s.compass_calibrated) {
    const double amp = 0.5 * (s.mag_amp_x + s.mag_amp_y);
    heading_.setCompassCalibration(s.mag_off_x, s.mag_off_y, s.mag_amp_x, s.mag_amp_y, 0.03 * amp,
                                   0.02 * amp);
  }
  position_.setOdoScale(s.odo_scale, 0.005);
  if (s.has_position) {
    setStart({s.lat_deg, s.lon_deg}, 5.0,
             s.has_heading ? std::optional<double>(s.heading_deg) : std::nullopt, 3.0);
  } else if (s.has_heading) {
    heading_.initializeHeading(s.heading_deg, 3.0);
  }
}

Estimate Engine::estimate() const {
  Estimate e;
  e.time_s = last_gyro_time_s_;
  if (heading_.initialized()) {
    e.heading_deg = heading_.headingDeg();
    e.heading_sd_deg = heading_.headingSdDeg();
  }
  e.gyro_bias_dps = heading_.gyroBiasDps();
  e.gyro_scale = heading_.gyroScale();
  e.mag_off_x = heading_.magOffX();
  e.mag_off_y = heading_.magOffY();
  e.mag_amp_x = heading_.magAmpX();
  e.mag_amp_y = heading_.magAmpY();
  e.odo_scale = position_.odoScale();
  e.speed_mps = speed_mps_ * position_.odoScale();
  if (position_.initialized() && frame_) {
    const LatLon p = frame_->reverse(position_.position());
    e.lat_deg = p.lat_deg;
    e.lon_deg = p.lon_deg;
    e.pos_sd_m = position_.positionSdM();
  }
  e.source = source_;
  if (map_aid_ && map_aid_->lastMatch().matched) {
    e.way_id = map_aid_->lastMatch().way_id.value();
    e.match_conf = map_aid_->lastMatch().confidence;
  }
  return e;
}

}  // namespace nav::fusion
