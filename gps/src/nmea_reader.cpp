#include <cmath>
#include <cstdlib>
#include <fstream>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/gps/trace.hpp"

namespace nav::gps {
namespace {

/// ddmm.mmmm and a hemisphere letter to degrees; NaN if malformed.
double nmeaAngle(const std::string& v, const std::string& hemi, int degree_digits) {
  if (v.size() < static_cast<std::size_t>(degree_digits) + 2) return kNaN;
  const auto deg =
      parseFiniteDouble(std::string_view(v).substr(0, static_cast<std::size_t>(degree_digits)));
  const auto min =
      parseFiniteDouble(std::string_view(v).substr(static_cast<std::size_t>(degree_digits)));
  if (!deg || !min || *min >= 60.0) return kNaN;
  double a = *deg + *min / 60.0;
  if (hemi == "S" || hemi == "W")
    a = -a;
  else if (hemi != "N" && hemi != "E")
    return kNaN;
  return a;
}

/// hhmmss.ss to seconds of the day; NaN if malformed.
double nmeaTime(const std::string& v) {
  if (v.size() < 6) return kNaN;
  const auto h = parseFiniteDouble(std::string_view(v).substr(0, 2));
  const auto m = parseFiniteDouble(std::string_view(v).substr(2, 2));
  const auto s = parseFiniteDouble(std::string_view(v).substr(4));
  if (!h || !m || !s) return kNaN;
  return *h * 3600.0 + *m * 60.0 + *s;
}

bool checksumOk(const std::string& line, std::string& body) {
  const auto star = line.rfind('*');
  if (line.size() < 2 || line[0] != '$' || star == std::string::npos || star + 3 > line.size()) {
    return false;
  }
  unsigned sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
  const unsigned want =
      static_cast<unsigned>(std::strtoul(line.substr(star + 1, 2).c_str(), nullptr, 16));
  body = line.substr(1, star - 1);
  return sum == want;
}

}  // namespace

GpsTrace readNmea(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the file");
  GpsTrace trace;
  trace.format = "nmea";
  std::string line, body;
  std::vector<std::string> f;
  std::size_t n = 0, sentences = 0;
  double day_s = kNaN;  // seconds since 1970 of the current date, from RMC
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] != '$') throw InputError(path, n, "not an NMEA 0183 sentence (no leading $)");
    ++sentences;
    if (!checksumOk(line, body)) {
      ++trace.counts.skipped_checksum;
      continue;
    }
    splitCsvLine(body, f);
    if (f.empty() || f[0].size() < 5) continue;
    const std::string type = f[0].substr(f[0].size() - 3);
    if (type == "RMC" && f.size() >= 10) {
      if (f[9].size() == 6) {
        // Two-digit years: GPS began in 1980, so 80-99 are 19xx.
        const std::string century = f[9].substr(4, 2) >= "80" ? "19" : "20";
        const std::string iso = century + f[9].substr(4, 2) + "-" + f[9].substr(2, 2) + "-" +
                                f[9].substr(0, 2) + "T00:00:00Z";
        day_s = parseIsoTime(iso);
      }
      // Speed and course go to the fix of the same time, if GGA gave it already.
      const double t = nmeaTime(f[1]);
      if (!trace.fixes.empty() && std::isfinite(t)) {
        GpsFix& last = trace.fixes.back();
        const double last_day = std::fmod(last.time_s, 86400.0);
        if (std::abs(last_day - t) < 1e-3) {
          if (auto v = parseFiniteDouble(f[7])) last.speed_mps = *v * 0.514444;
          if (auto v = parseFiniteDouble(f[8])) last.course_deg = *v;
        }
      }
      if (f[2] != "A") ++trace.counts.skipped_no_fix;
      continue;
    }
    if (type != "GGA" || f.size() < 9) continue;
    if (f[6].empty() || f[6] == "0") {
      ++trace.counts.skipped_no_fix;
      continue;
    }
    GpsFix fix;
    const double t = nmeaTime(f[1]);
    fix.time_s = std::isfinite(day_s) ? day_s + t : t;
    fix.lat_deg = nmeaAngle(f[2], f[3], 2);
    fix.lon_deg = nmeaAngle(f[4], f[5], 3);
    if (auto v = parseFiniteDouble(f[8])) fix.hdop = *v;
    if (f.size() > 9) {
      if (auto v = parseFiniteDouble(f[9])) fix.alt_m = *v;
    }
    if (!std::isfinite(fix.time_s) || checkGpsFix(fix) != SampleCheck::kOk) {
      ++trace.counts.skipped_invalid;
      continue;
    }
    trace.fixes.push_back(fix);
    trace.odometer_step_m.push_back(kNaN);
    trace.turn_step_deg.push_back(kNaN);
    ++trace.counts.fixes;
  }
  if (sentences == 0) throw InputError(path, 0, "no NMEA sentence in the file");
  return trace;
}

}  // namespace nav::gps
