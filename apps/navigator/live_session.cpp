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

namespace {

fusion::DriveSessionSettings liveSessionSettings(const LiveOptions& opt) {
  fusion::DriveSessionSettings s;
  s.compass_axes = opt.compass_axes;
  s.declination_deg = opt.declination_deg;
  const auto year = decimalYearOfDrive(opt.date);
  if (!year) throw UsageError("option --date: '" + *opt.date + "' is not YYYY-MM-DD");
  s.decimal_year = *year;
  s.keep_route = opt.route_out && opt.map_path;
  return s;
}

}  // namespace

LiveSession::LiveSession(const LiveOptions& opt)
    : opt_(opt), out_(opt.out_path), track_(out_.stream()) {
  if (opt.map_path) map_.emplace(maps::readGeoPackage(*opt.map_path));
  session_.emplace(opt.engine, map_ ? &*map_ : nullptr, liveSessionSettings(opt));
  if (opt.start) session_->setStart(*opt.start, opt.start_heading_deg);
  if (opt.nmea_out) nmea_out_.emplace(*opt.nmea_out);
  out_.flush();  // the header, at once
}

void LiveSession::onFix(const GpsFix& f,
                        std::optional<std::chrono::steady_clock::time_point> read_at) {
  ++fixes_;
  if (!timeAccepted(f.time_s)) return;
  fusion::DriveInstant in;
  in.time_s = f.time_s;
  in.fix = f;
  if (!session_->push(in)) return;
  writeRow(f.time_s);
  if (read_at) {
    latency_ms_.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - *read_at)
            .count());
  }
}

bool LiveSession::timeAccepted(double t) {
  // After 2100 (a TPV of 9999-12-31, milliseconds read as seconds): no clock of this drive.
  constexpr double kLatestTimeS = 4102444800.0;
  // This many fixes in a row behind the last row, each after the one before: the receiver's
  // clock was set back (a new clock), not a few stale fixes.
  constexpr std::size_t kFixesForNewClock = 10;
  const bool implausible = !(t <= kLatestTimeS);
  // Behind by more than the engine takes out of order (a fix read after a gyro row of its time).
  const bool behind = rows_ > 0 && t < last_row_time_s_ - opt_.engine.time.max_disorder_s;
  if (!implausible && !behind) {
    behind_run_ = 0;
    return true;
  }
  if (behind && !implausible) {
    behind_run_ = (behind_run_ > 0 && t > behind_last_s_) ? behind_run_ + 1 : 1;
    behind_last_s_ = t;
    if (behind_run_ >= kFixesForNewClock) {
      std::fprintf(stderr,
                   "navigator live: warning: the GPS clock went back %.1f s and stayed: taken as "
                   "a new clock (a time jump)\n",
                   last_row_time_s_ - t);
      behind_run_ = 0;
      last_row_time_s_ = t;
      return true;
    }
  }
  if (time_refused_++ == 0) {
    std::fprintf(stderr,
                 "navigator live: warning: a fix at time %.3f %s: skipped (and those like it; "
                 "counted in the summary)\n",
                 t, implausible ? "is after 2100" : "is before the last row's");
  }
  return false;
}

void LiveSession::onSensorRow(const DriveLogRow& row) {
  if (auto f = gpsFromRow(row)) ++fixes_;
  if (session_->pushRow(row)) writeRow(row.time_s());
}

void LiveSession::finish(const GpsSource* gps, bool interrupted_by_signal, bool quiet) {
  out_.flush();
  if (opt_.route_out && map_) {
    OutputFile route(*opt_.route_out);
    mapmatch::writeRouteCsv(route.stream(), mapmatch::routeNodes(*map_, session_->route(*map_)));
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
    GpsSourceCounts c = gps->carried;
    c += gps->counts();
    std::fprintf(stderr, " (%zu lines read, %zu reports without a fix, %zu lines skipped)", c.lines,
                 c.no_fix, c.skipped + c.overlong);
  }
  std::fprintf(stderr, "\n");
  if (time_refused_ > 0) {
    std::fprintf(stderr,
                 "fixes skipped for their time (before the last row's, or after 2100): %zu\n",
                 time_refused_);
  }
  if (!latency_ms_.empty()) {
    std::fprintf(stderr,
                 "latency from the GPS read to the row's flush: median %.3f ms, p99 %.3f ms\n",
                 median, p99);
  }
  if (map_) {
    std::fprintf(stderr, "map: %zu matcher epochs, %zu route points\n",
                 session_->engine().matcherEpochs(), session_->routeDecisions().size());
  }
  const fusion::GpsCounters& g = session_->engine().diagnostics().gps;
  const std::size_t speeds = g.speed_contradicted + session_->speedFromFixes().contradicted();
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

void LiveSession::writeRow(double time_s) {
  last_row_time_s_ = time_s;
  Estimate e = session_->engine().estimate();
  e.time_s = time_s;
  track_.write(e, session_->takeRowStatus());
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
