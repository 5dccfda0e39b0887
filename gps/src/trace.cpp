#include "nav/gps/trace.hpp"

#include <cmath>
#include <ctime>

#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_samples.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/plausibility.hpp"

namespace nav::gps {

double parseIsoTime(const std::string& text) {
  std::tm tm{};
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double s = 0.0;
  char tail[16] = {};
  const int n =
      std::sscanf(text.c_str(), " %4d-%2d-%2dT%2d:%2d:%lf%15s", &y, &mo, &d, &h, &mi, &s, tail);
  if (n < 6 || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s >= 61.0) return kNaN;
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  double t = static_cast<double>(timegm(&tm)) + s;
  // Offsets: Z, +hh:mm, -hh:mm.
  const std::string z(tail);
  if (z.size() >= 6 && (z[0] == '+' || z[0] == '-')) {
    const int oh = std::atoi(z.substr(1, 2).c_str()), om = std::atoi(z.substr(4, 2).c_str());
    t -= (z[0] == '+' ? 1 : -1) * (oh * 3600.0 + om * 60.0);
  }
  return t;
}

namespace {

/// The distance driven and the turn made between the fixes of a drive log: the odometer when
/// the log has one, else the integrated speed; the integrated yaw rate.
class MotionBetweenFixes {
 public:
  explicit MotionBetweenFixes(const DriveLogReader& reader)
      : has_odometer_(reader.hasColumn(DriveColumn::kOdometer)),
        has_speed_(reader.hasColumn(DriveColumn::kSpeed)),
        has_gyro_(reader.hasColumn(DriveColumn::kYawRate)) {}

  void add(const DriveLogRow& row) {
    const double t = row.time_s();
    const double dt = std::isfinite(last_t_) ? t - last_t_ : 0.0;
    if (has_odometer_) {
      if (auto o = row.get(DriveColumn::kOdometer)) {
        if (std::isnan(first_odo_)) first_odo_ = *o;
        distance_ = *o - first_odo_;
      }
    } else if (has_speed_) {
      distance_ += speed_ * dt;
      if (auto v = row.get(DriveColumn::kSpeed)) speed_ = *v;
    }
    if (has_gyro_) {
      turn_ += rate_ * dt;
      if (auto w = row.get(DriveColumn::kYawRate)) rate_ = *w;
    }
    last_t_ = t;
  }

  /// At a fix: the distance and turn since the previous fix (NaN when unknown), and restart.
  std::pair<double, double> takeSinceLastFix() {
    const double d = std::isfinite(distance_at_fix_) ? distance_ - distance_at_fix_ : kNaN;
    if (has_odometer_ || has_speed_) distance_at_fix_ = distance_;
    const double turn = has_gyro_ && turn_started_ ? turn_ : kNaN;
    turn_ = 0.0;
    turn_started_ = has_gyro_;
    return {d, turn};
  }

 private:
  bool has_odometer_, has_speed_, has_gyro_;
  double distance_ = 0.0, distance_at_fix_ = kNaN, first_odo_ = kNaN, speed_ = 0.0;
  double last_t_ = kNaN, turn_ = 0.0, rate_ = 0.0;
  bool turn_started_ = false;
};

}  // namespace

GpsTrace readDriveLogTrace(const std::string& path) { return readDriveLogTrace(LineInput(path)); }

GpsTrace readDriveLogTrace(LineInput in) {
  DriveLogReader reader(std::move(in));
  GpsTrace trace;
  trace.format = "drive-log";
  DriveLogRow row;
  MotionBetweenFixes motion(reader);
  while (reader.next(row)) {
    motion.add(row);
    auto f = gpsFromRow(row);
    if (!f) continue;
    if (checkGpsFix(*f) != SampleCheck::kOk) {
      ++trace.counts.skipped_invalid;
      continue;
    }
    trace.fixes.push_back(*f);
    const auto [distance_m, turn_deg] = motion.takeSinceLastFix();
    trace.odometer_step_m.push_back(distance_m);
    trace.turn_step_deg.push_back(turn_deg);
    ++trace.counts.fixes;
  }
  return trace;
}

TraceFormat sniffTraceFormat(LineInput& in) {
  std::string line;
  while (in.getline(line)) {
    std::size_t i = 0;
    if (line.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i == line.size()) continue;
    const char c = line[i];
    in.ungetLine(std::move(line));
    if (c == '<') return TraceFormat::kGpx;
    if (c == '$' || c == '{') return TraceFormat::kNmea;
    return TraceFormat::kDriveLog;
  }
  in.ungetLine(std::string());
  return TraceFormat::kDriveLog;  // empty: the drive-log reader says so
}

GpsTrace readGpsTrace(const std::string& path) {
  LineInput in(path);
  switch (sniffTraceFormat(in)) {
    case TraceFormat::kGpx:
      return readGpx(in);
    case TraceFormat::kNmea:
      return readNmea(in);
    case TraceFormat::kDriveLog:
      break;
  }
  return readDriveLogTrace(std::move(in));
}

}  // namespace nav::gps
