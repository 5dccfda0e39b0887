#include "nav/fusion/drive_session.hpp"

#include <cmath>

#include "nav/core/drive_log_samples.hpp"
#include "nav/core/magnetic_declination.hpp"
#include "nav/core/plausibility.hpp"

namespace nav::fusion {
namespace {

/// The route joins decisions closer than this behind the last one (standstill jitter) ...
constexpr double kRouteJitterM = 10.0;
/// ... and no two decisions further apart than this (a gap, not a road driven).
constexpr double kRouteMaxGapM = 20000.0;

EngineConfig withDeclination(EngineConfig cfg, const DriveSessionSettings& s) {
  if (s.declination_deg) cfg.declination_deg = *s.declination_deg;
  return cfg;
}

}  // namespace

DriveSession::DriveSession(const EngineConfig& cfg, const maps::RoadNetwork* map,
                           const DriveSessionSettings& settings)
    : settings_(settings),
      engine_(withDeclination(cfg, settings), map),
      route_points_(cfg.map.match.off_road.break_min_epochs),
      with_gyro_(settings.inputs.gyro.value_or(false)),
      distance_sensor_(settings.inputs.distance_sensor.value_or(false)),
      declination_known_(settings.declination_deg.has_value()) {
  if (!declination_known_) {
    // Fail here, not at the first fix, when the model cannot be read.
    (void)worldMagneticDeclination(0.0, 0.0, settings_.decimal_year);
  }
}

bool DriveSession::withheld(double time_s) const {
  if (settings_.gps_off) return true;
  for (const auto& [a, b] : settings_.gps_outages) {
    if (time_s >= a && time_s < b) return true;
  }
  return false;
}

void DriveSession::setInputs(const DriveInputs& inputs) {
  if (inputs.gyro) {
    settings_.inputs.gyro = inputs.gyro;
    with_gyro_ = *inputs.gyro;
  }
  if (inputs.distance_sensor) {
    settings_.inputs.distance_sensor = inputs.distance_sensor;
    distance_sensor_ = *inputs.distance_sensor;
  }
}

bool DriveSession::pushRow(const DriveLogRow& row) {
  DriveInstant in;
  in.time_s = row.time_s();
  if (row.has(DriveColumn::kReverse)) in.reverse = row.value(DriveColumn::kReverse) != 0.0;
  const bool reverse = in.reverse.value_or(reverse_);
  in.gyro = gyroFromRow(row);
  in.odometer = odometerFromRow(row, reverse);
  in.speed = speedFromRow(row, reverse);
  in.compass = compassFromRow(row);
  in.fix = gpsFromRow(row);
  return push(in);
}

bool DriveSession::push(const DriveInstant& in) {
  ++counts_.instants;
  if (in.gyro && !settings_.inputs.gyro) with_gyro_ = true;  // the first gyro sample
  if ((in.speed || in.odometer) && !settings_.inputs.distance_sensor) distance_sensor_ = true;
  bool row = false;
  if (with_gyro_) {
    // Predict to this instant with the gyro (or bridge its gap), then the measurements.
    bool bridged = false;
    if (in.gyro) {
      engine_.pushGyro(*in.gyro);
    } else {
      bridged = engine_.bridgeGyroGap(in.time_s);
    }
    pushSamples(in);
    row = in.gyro.has_value() || bridged;
  } else {
    // A step with the turn unknown to this instant, its measurements, then the map. An instant
    // without a sample (a drive-log row of truth only) is no step: an API that pushes samples
    // never sees one.
    if (!in.odometer && !in.speed && !in.compass && !in.fix) return false;
    if (!engine_.predictWithoutGyro(in.time_s)) return false;
    pushSamples(in);
    engine_.afterSamplesWithoutGyro(in.time_s);
    row = in.fix.has_value();  // one row per fix (a withheld one too)
  }
  noteRoute();
  if (row) ++counts_.rows;
  return row;
}

void DriveSession::pushSamples(const DriveInstant& in) {
  if (in.reverse) reverse_ = *in.reverse;
  if (in.odometer) engine_.pushOdometer(*in.odometer);
  if (in.speed) engine_.pushSpeed(*in.speed);
  if (in.compass) {
    engine_.pushCompass(settings_.compass_axes ? onCarAxes(*in.compass, *settings_.compass_axes)
                                               : *in.compass);
  }
  if (in.fix) pushFix(*in.fix);
}

void DriveSession::pushFix(const GpsFix& f) {
  if (withheld(f.time_s)) {
    ++counts_.fixes_withheld;
    withheld_since_row_ = true;
    return;
  }
  ++counts_.fixes;
  if (!declination_known_ && checkGpsFix(f) == SampleCheck::kOk)
    declinationAt(f.lat_deg, f.lon_deg);
  if (!distance_sensor_) {
    if (auto v = gps_speed_.at(f)) engine_.pushSpeed({f.time_s, *v, false});
  }
  engine_.pushGps(f);
}

void DriveSession::declinationAt(double lat_deg, double lon_deg) {
  declination_known_ = true;
  try {
    engine_.setDeclinationDeg(
        worldMagneticDeclination(lat_deg, lon_deg, settings_.decimal_year).declination_deg);
  } catch (...) {
    // The model was read at construction; a failure now keeps the declination it had.
  }
}

void DriveSession::setStart(const LatLon& p, std::optional<double> heading_deg) {
  if (!declination_known_) declinationAt(p.lat_deg, p.lon_deg);
  engine_.setStart(p, heading_deg);
}

void DriveSession::restoreState(const EngineState& s) {
  if (!declination_known_ && s.has_position) declinationAt(s.lat_deg, s.lon_deg);
  engine_.restoreState(s);
}

void DriveSession::setDeclinationDeg(double d) {
  declination_known_ = true;
  engine_.setDeclinationDeg(d);
}

TrackCsvWriter::Status DriveSession::takeRowStatus() {
  const Engine::SampleStatus st = engine_.takeSampleStatus();
  TrackCsvWriter::Status out;
  out.compass_state = compassStateName(engine_.compassState());
  if (st.compass) out.compass = compassStatusName(*st.compass);
  if (st.gps) {
    out.gps = gpsStatusName(*st.gps);
  } else if (withheld_since_row_) {
    out.gps = "withheld";
  }
  withheld_since_row_ = false;
  return out;
}

void DriveSession::noteRoute() {
  if (!settings_.keep_route || engine_.matcherEpochs() == last_epoch_) return;
  last_epoch_ = engine_.matcherEpochs();
  route_points_.add(engine_.laggedMatch());
}

mapmatch::RouteDecisions DriveSession::routeDecisions() const {
  // The fixed-lag decisions trail by the matcher's lag: the drive's last metres come from the
  // newest (filtered) match.
  mapmatch::RouteDecisions out = route_points_;
  out.add(engine_.lastMatch());
  return out;
}

std::vector<mapmatch::RoutePiece> DriveSession::route(const maps::RoadNetwork& map) const {
  return mapmatch::routeThrough(map, routeDecisions().points(), kRouteJitterM, kRouteMaxGapM);
}

}  // namespace nav::fusion
