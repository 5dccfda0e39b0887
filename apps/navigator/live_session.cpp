#include "live_session.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "nav/core/drive_log_samples.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
#include "nav/core/magnetic_declination.hpp"
#include "nav/core/output_file.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/gps/nmea_writer.hpp"
#include "nav/maps/geopackage.hpp"
#include "track_status.hpp"

namespace nav::cli {
namespace {

/// Median and 99th percentile of latencies, milliseconds.
std::pair<double, double> medianP99(std::vector<double> v) {
  if (v.empty()) return {kNaN, kNaN};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)]};
}

}  // namespace

LiveOutput::LiveOutput(const std::string& path) : path_(path) {
  if (isStdStream(path)) return;
  file_.open(path, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!file_) throw InputError(path, 0, "cannot write the file");
}

std::ostream& LiveOutput::stream() { return isStdStream(path_) ? std::cout : file_; }

void LiveOutput::flush() {
  stream().flush();
  if (!stream()) throw InputError(path_, 0, "write error (disk full, or the reader went away)");
}

LiveSession::LiveSession(const LiveOptions& opt)
    : opt_(opt), out_(opt.out_path), track_(out_.stream()) {
  if (opt.map_path) map_.emplace(maps::readGeoPackage(*opt.map_path));
  fusion::EngineConfig cfg = opt.engine;
  if (opt.declination_deg) cfg.declination_deg = *opt.declination_deg;
  year_ = decimalYearToday();
  if (opt.date) {
    auto y = decimalYearFromIsoDate(*opt.date);
    if (!y) throw UsageError("option --date: '" + *opt.date + "' is not YYYY-MM-DD");
    year_ = *y;
  }
  engine_.emplace(cfg, map_ ? &*map_ : nullptr);
  route_points_ = mapmatch::RouteDecisions(cfg.map.match.offroad_break_min_epochs);
  declination_known_ = opt.declination_deg.has_value();
  if (opt.start) {
    declinationAt(*opt.start);
    engine_->setStart(*opt.start, opt.start_heading_deg);
  }
  if (opt.nmea_out) nmea_out_.emplace(*opt.nmea_out);
  out_.flush();  // the header, at once
}

void LiveSession::onFix(const GpsFix& f, std::chrono::steady_clock::time_point read_at) {
  ++fixes_;
  if (!declination_known_ && checkGpsFix(f) == SampleCheck::kOk)
    declinationAt({f.lat_deg, f.lon_deg});
  if (gyro_input_) {
    engine_->bridgeGyroGap(f.time_s);
    engine_->pushGps(f);
    noteRoute();
    return;
  }
  if (!engine_->predictWithoutGyro(f.time_s)) return;
  if (!sensors_distance_) {
    if (auto v = gps_speed_.at(f)) engine_->pushSpeed({f.time_s, *v, false});
  }
  engine_->pushGps(f);
  engine_->afterSamplesWithoutGyro(f.time_s);
  noteRoute();
  writeRow(f.time_s);
  latency_ms_.push_back(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - read_at)
          .count());
}

void LiveSession::onSensorRow(const DriveLogRow& row) {
  const double t = row.time_s();
  const auto gyro = gyroFromRow(row);
  if (gyro) {
    engine_->pushGyro(*gyro);
  } else {
    engine_->bridgeGyroGap(t);
  }
  if (row.has(DriveColumn::kReverse)) reverse_ = row.value(DriveColumn::kReverse) != 0.0;
  if (row.has(DriveColumn::kSpeed) || row.has(DriveColumn::kOdometer)) sensors_distance_ = true;
  if (auto o = odometerFromRow(row, reverse_)) engine_->pushOdometer(*o);
  if (auto s = speedFromRow(row, reverse_)) engine_->pushSpeed(*s);
  if (auto c = compassFromRow(row))
    engine_->pushCompass(opt_.compass_axes ? fusion::onCarAxes(*c, *opt_.compass_axes) : *c);
  if (auto f = gpsFromRow(row)) onFix(*f, std::chrono::steady_clock::now());
  noteRoute();
  if (gyro) writeRow(t);
}

void LiveSession::finish(const GpsSource* gps, bool interrupted_by_signal, bool quiet) {
  out_.flush();
  if (opt_.route_out && map_) {
    const mapmatch::OnlineMatch& m = engine_->lastMatch();
    route_points_.add(m);
    OutputFile route(*opt_.route_out);
    const auto pieces = mapmatch::routeThrough(*map_, route_points_.points(), 10.0, 20000.0);
    mapmatch::writeRouteCsv(route.stream(), mapmatch::routeNodes(*map_, pieces));
    route.commit();
  }
  if (!quiet) printSummary(gps, interrupted_by_signal);
}

void LiveSession::printSummary(const GpsSource* gps, bool interrupted_by_signal) const {
  const auto [median, p99] = medianP99(latency_ms_);
  std::fprintf(stderr, "navigator live: %s -> %s%s\n", gps ? gps->describe().c_str() : "sensors",
               opt_.out_path.c_str(), interrupted_by_signal ? " (ended by a signal)" : "");
  std::fprintf(stderr, "track rows: %zu, GPS fixes: %zu", rows_, fixes_);
  if (gps) {
    const GpsSourceCounts& c = gps->counts();
    std::fprintf(stderr, " (%zu lines read, %zu reports without a fix, %zu lines skipped)", c.lines,
                 c.no_fix, c.skipped);
  }
  std::fprintf(stderr, "\n");
  if (!latency_ms_.empty()) {
    std::fprintf(stderr,
                 "latency from the GPS read to the row's flush: median %.3f ms, p99 %.3f ms\n",
                 median, p99);
  }
  if (map_) {
    std::fprintf(stderr, "map: %zu matcher epochs, %zu route points\n", engine_->matcherEpochs(),
                 route_points_.size());
  }
  const fusion::GpsCounters& g = engine_->diagnostics().gps;
  const std::size_t speeds = g.speed_contradicted + gps_speed_.contradicted();
  if (speeds + g.course_contradicted > 0) {
    std::fprintf(stderr,
                 "gps speed and course: %zu speeds and %zu courses contradicted by the fixes' "
                 "own motion (not used)\n",
                 speeds, g.course_contradicted);
  }
  if (g.refused_inconsistent + g.repositioned > 0) {
    std::fprintf(stderr, "gps consensus: %zu fixes refused as a jump, %zu position restarts\n",
                 g.refused_inconsistent, g.repositioned);
  }
}

void LiveSession::declinationAt(const LatLon& p) {
  declination_known_ = true;
  engine_->setDeclinationDeg(worldMagneticDeclination(p.lat_deg, p.lon_deg, year_).declination_deg);
}

void LiveSession::noteRoute() {
  if (!opt_.route_out || engine_->matcherEpochs() == last_epoch_) return;
  last_epoch_ = engine_->matcherEpochs();
  const mapmatch::OnlineMatch& m = engine_->laggedMatch();
  route_points_.add(m);
}

void LiveSession::writeRow(double time_s) {
  Estimate e = engine_->estimate();
  e.time_s = time_s;
  track_.write(e, takeTrackStatus(*engine_, false));
  ++rows_;
  out_.flush();
  if (nmea_out_) {
    nmea_text_.clear();
    gps::appendNmeaOfEstimate(e, time_s, nmea_text_);
    nmea_out_->stream() << nmea_text_;
    nmea_out_->flush();
  }
}

}  // namespace nav::cli
