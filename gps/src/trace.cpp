#include "nav/gps/trace.hpp"

#include <cmath>
#include <ctime>
#include <fstream>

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

GpsTrace readDriveLogTrace(const std::string& path) {
  DriveLogReader reader(path);
  GpsTrace trace;
  trace.format = "drive-log";
  DriveLogRow row;
  // Cumulative distance: the odometer when the log has one, else the integrated speed.
  const bool has_odometer = reader.hasColumn(DriveColumn::kOdometer);
  const bool has_speed = reader.hasColumn(DriveColumn::kSpeed);
  double distance = 0.0, distance_at_fix = kNaN, first_odo = kNaN, speed = 0.0, last_t = kNaN;
  const bool has_gyro = reader.hasColumn(DriveColumn::kYawRate);
  double turn = 0.0, rate = 0.0;
  bool turn_started = false;
  while (reader.next(row)) {
    const double t = row.time_s();
    if (has_odometer) {
      if (auto o = row.get(DriveColumn::kOdometer)) {
        if (std::isnan(first_odo)) first_odo = *o;
        distance = *o - first_odo;
      }
    } else if (has_speed) {
      if (std::isfinite(last_t)) distance += speed * (t - last_t);
      if (auto v = row.get(DriveColumn::kSpeed)) speed = *v;
    }
    if (has_gyro) {
      if (std::isfinite(last_t)) turn += rate * (t - last_t);
      if (auto w = row.get(DriveColumn::kYawRate)) rate = *w;
    }
    last_t = t;
    auto f = gpsFromRow(row);
    if (!f) continue;
    if (checkGpsFix(*f) != SampleCheck::kOk) {
      ++trace.counts.skipped_invalid;
      continue;
    }
    trace.fixes.push_back(*f);
    trace.odometer_step_m.push_back(std::isfinite(distance_at_fix) ? distance - distance_at_fix
                                                                   : kNaN);
    if (has_odometer || has_speed) distance_at_fix = distance;
    trace.turn_step_deg.push_back(has_gyro && turn_started ? turn : kNaN);
    turn = 0.0;
    turn_started = has_gyro;
    ++trace.counts.fixes;
  }
  return trace;
}

GpsTrace readGpsTrace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the file");
  char c = 0;
  while (in.get(c) && (c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\xEF' ||
                       c == '\xBB' || c == '\xBF')) {
  }
  if (c == '<') return readGpx(path);
  if (c == '$') return readNmea(path);
  return readDriveLogTrace(path);
}

}  // namespace nav::gps
