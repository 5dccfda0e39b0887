// The engine's outputs: the estimate, the diagnostics, and the warm-start state.
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/fusion/models/compass_model.hpp"

namespace nav::fusion {

const char* headingOriginName(HeadingOrigin o) {
  switch (o) {
    case HeadingOrigin::kCompass:
      return "compass";
    case HeadingOrigin::kGpsCourse:
      return "GPS course";
    case HeadingOrigin::kGpsMotion:
      return "GPS motion";
    case HeadingOrigin::kStart:
      return "given start";
    case HeadingOrigin::kWarm:
      return "state file";
    case HeadingOrigin::kNone:
      break;
  }
  return "none";
}

Estimate Engine::estimate() const {
  const NavVector& x = filter_.state();
  Estimate e;
  e.time_s = clock_.now().value_or(0.0);
  if (filter_.headingKnown()) {
    e.heading_deg =
        wrap360Deg(radToDeg(x(kTheta) + frames_.grid().convergence_rad));  // grid to true
    e.heading_sd_deg = radToDeg(filter_.headingSdRad());
  }
  e.gyro_bias_dps = radToDeg(x(kGyroBias));
  e.gyro_scale = x(kGyroScale);
  e.mag_off_x = x(kMagOffX);
  e.mag_off_y = x(kMagOffY);
  e.mag_amp_x = x(kMagAmpX);
  e.mag_amp_y = x(kMagAmpY);
  e.odo_scale = x(kOdoScale);
  e.speed_mps = distance_.speedMps() * x(kOdoScale);
  if (filter_.positionKnown() && frames_.frame()) {
    const LatLon p = frames_.frame()->reverse({x(kEast), x(kNorth)});
    e.lat_deg = p.lat_deg;
    e.lon_deg = p.lon_deg;
    e.pos_sd_m = filter_.positionSdM();
  }
  e.source = source_;
  // What really moved the position: a fix or a map correction lately, else dead reckoning.
  const bool corrected = source_ == PositionSource::kGps || source_ == PositionSource::kMap;
  if (corrected && e.time_s - corrected_at_s_ > cfg_.time.correction_fresh_s) {
    e.source = PositionSource::kDeadReckoning;
  }
  if (map_aid_ && map_aid_->lastMatch().matched) {
    e.way_id = map_aid_->lastMatch().way_id.value();
    e.match_conf = map_aid_->lastMatch().confidence;
  }
  return e;
}

namespace {
MapDiagnostics mapDiagnostics(const MapAid& aid) {
  MapDiagnostics m;
  m.present = true;
  m.epochs = aid.counters().epochs;
  m.matched = aid.counters().matched;
  m.confident = aid.counters().confident;
  m.road_heading_fused = aid.roadHeading().status().fused_count;
  m.road_heading_rejected = aid.roadHeading().status().refused_count;
  m.road_heading_widened = aid.roadHeading().widenings();
  m.curve_heading_fused = aid.curveHeading().status().fused_count;
  m.curve_heading_rejected = aid.curveHeading().status().refused_count;
  m.across_fused = aid.acrossRoad().status().fused_count;
  m.across_rejected = aid.acrossRoad().status().refused_count;
  m.across_held_heading_gap = aid.acrossRoad().heldHeadingGap();
  m.turns_detected = aid.junctionTurn().turnsDetected();
  m.turn_fused = aid.junctionTurn().status().fused_count;
  m.turn_rejected = aid.junctionTurn().status().refused_count;
  return m;
}
}  // namespace

Diagnostics Engine::diagnostics() const {
  Diagnostics d;
  d.samples = counters_;
  d.samples.gyro_gaps_bridged = clock_.gapsBridged();
  d.compass = compass_.counters();
  d.compass_state = compass_.calibration().state();
  d.compass_calibrated_at_s = compass_.calibration().calibratedAtS();
  d.gps = gps_.counters();
  d.gps_revised_fixes = gps_.consensus().revisedFixes();
  d.standstill = standstill_.counters();
  d.heading_started_at_s = heading_.started_s;
  d.heading_origin = heading_.origin;
  d.heading_restarts_from_gps_motion = heading_.restarts_from_motion;
  d.gyro_sign = sign_check_.gyro();
  d.gyro_sign_decided_at_s = sign_check_.gyroDecidedAtS();
  d.gyro_sign_decided_after_m = sign_check_.gyroDecidedAfterM();
  d.compass_axes = sign_check_.compass();
  d.compass_opposite_gyro = sign_check_.compassOppositeGyro();
  d.compass_axes_decided_at_s = sign_check_.compassDecidedAtS();
  if (map_aid_) d.map = mapDiagnostics(*map_aid_);
  d.distance_m = travel_.distance_m;
  d.filter_recoveries = filter_.recoveries();
  d.distance_sensor_stuck = distance_.check().episodes();
  d.distance_from_gps_s = distance_.check().stuckSeconds();
  d.aids.compass = compass_.status();
  d.aids.gps_position = gps_.positionStatus();
  d.aids.gps_course = gps_.courseStatus();
  d.aids.gps_speed = gps_.speedStatus();
  d.aids.gps_motion_heading = alignment_status_;
  d.aids.zero_rate = standstill_.status();
  if (map_aid_) {
    d.aids.road_heading = map_aid_->roadHeading().status();
    d.aids.curve_heading = map_aid_->curveHeading().status();
    d.aids.junction_turn = map_aid_->junctionTurn().status();
    d.aids.across_road = map_aid_->acrossRoad().status();
  }
  return d;
}

EngineState Engine::saveState() const {
  const NavVector& x = filter_.state();
  EngineState s;
  s.gyro_bias_dps = radToDeg(x(kGyroBias));
  s.compass_calibrated = compass_.calibrated();
  s.mag_off_x = x(kMagOffX);
  s.mag_off_y = x(kMagOffY);
  s.mag_amp_x = x(kMagAmpX);
  s.mag_amp_y = x(kMagAmpY);
  s.odo_scale = x(kOdoScale);
  s.gyro_scale_error = x(kGyroScale);
  const Estimate e = estimate();
  s.has_position = std::isfinite(e.lat_deg);
  s.lat_deg = e.lat_deg;
  s.lon_deg = e.lon_deg;
  s.has_heading = filter_.headingKnown();
  s.heading_deg = e.heading_deg;
  return s;
}

void Engine::restoreState(const EngineState& s) {
  const StartConfig& w = cfg_.start;
  filter_.start(StateStart::of<1>(
      {kGyroBias}, Eigen::Matrix<double, 1, 1>(degToRad(s.gyro_bias_dps)),
      Eigen::Matrix<double, 1, 1>(std::pow(degToRad(w.warm_gyro_bias_sd_dps), 2))));
  if (filter_.active().gyro_scale) {
    filter_.start(StateStart::of<1>(
        {kGyroScale}, Eigen::Matrix<double, 1, 1>(s.gyro_scale_error),
        Eigen::Matrix<double, 1, 1>(w.warm_gyro_scale_sd * w.warm_gyro_scale_sd)));
  }
  if (s.compass_calibrated) {
    const double amp = 0.5 * (s.mag_amp_x + s.mag_amp_y);
    compass_.restore(filter_, Eigen::Vector4d(s.mag_off_x, s.mag_off_y, s.mag_amp_x, s.mag_amp_y),
                     w.warm_compass_offset_sd_frac * amp, w.warm_compass_amp_sd_frac * amp);
  }
  filter_.start(
      StateStart::of<1>({kOdoScale}, Eigen::Matrix<double, 1, 1>(s.odo_scale),
                        Eigen::Matrix<double, 1, 1>(w.warm_odo_scale_sd * w.warm_odo_scale_sd)));
  if (s.has_position) {
    frames_.ensure({s.lat_deg, s.lon_deg});
    const EastNorth p = frames_.frame()->forward({s.lat_deg, s.lon_deg});
    filter_.startPosition(p.east_m, p.north_m, w.warm_position_sd_m);
    source_ = PositionSource::kDeadReckoning;
    updateGrid(true);
  }
  if (s.has_heading) {
    filter_.startHeading(gridFromTrueRad(degToRad(s.heading_deg)),
                         std::pow(degToRad(w.warm_heading_sd_deg), 2));
    heading_.source = HeadingSource::kExternal;
    noteHeadingStart(clock_.now().value_or(0.0), HeadingOrigin::kWarm);
  }
}

}  // namespace nav::fusion
