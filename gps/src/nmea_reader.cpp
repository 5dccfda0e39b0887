#include <cmath>
#include <cstdlib>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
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

/// The date of an RMC sentence (ddmmyy) as seconds since 1970 at 00:00 UTC; NaN if absent.
double rmcDayS(const std::string& ddmmyy) {
  if (ddmmyy.size() != 6) return kNaN;
  // Two-digit years: GPS began in 1980, so 80-99 are 19xx.
  const std::string century = ddmmyy.substr(4, 2) >= "80" ? "19" : "20";
  return parseIsoTime(century + ddmmyy.substr(4, 2) + "-" + ddmmyy.substr(2, 2) + "-" +
                      ddmmyy.substr(0, 2) + "T00:00:00Z");
}

/// Reads NMEA 0183 sentences into a trace: GGA gives the fixes, RMC the date and the speed and
/// course of the fix of the same time.
class NmeaParser {
 public:
  explicit NmeaParser(GpsTrace& trace) : trace_(trace) {}

  void sentence(const std::vector<std::string>& f) {
    if (f.empty() || f[0].size() < 5) return;
    const std::string type = f[0].substr(f[0].size() - 3);
    if (type == "RMC" && f.size() >= 10) {
      rmc(f);
    } else if (type == "GGA" && f.size() >= 9) {
      gga(f);
    }
  }

 private:
  void rmc(const std::vector<std::string>& f) {
    if (const double d = rmcDayS(f[9]); std::isfinite(d)) day_s_ = d;
    // Speed and course go to the fix of the same time, if GGA gave it already.
    const double t = nmeaTime(f[1]);
    if (!trace_.fixes.empty() && std::isfinite(t)) {
      GpsFix& last = trace_.fixes.back();
      if (std::abs(std::fmod(last.time_s, 86400.0) - t) < 1e-3) {
        if (auto v = parseFiniteDouble(f[7])) last.speed_mps = *v * kMetresPerSecondPerKnot;
        if (auto v = parseFiniteDouble(f[8])) last.course_deg = *v;
      }
    }
    if (f[2] != "A") ++trace_.counts.skipped_no_fix;
  }

  void gga(const std::vector<std::string>& f) {
    if (f[6].empty() || f[6] == "0") {
      ++trace_.counts.skipped_no_fix;
      return;
    }
    GpsFix fix;
    const double t = nmeaTime(f[1]);
    fix.time_s = std::isfinite(day_s_) ? day_s_ + t : t;
    fix.lat_deg = nmeaAngle(f[2], f[3], 2);
    fix.lon_deg = nmeaAngle(f[4], f[5], 3);
    if (auto v = parseFiniteDouble(f[8])) fix.hdop = *v;
    if (f.size() > 9) {
      if (auto v = parseFiniteDouble(f[9])) fix.alt_m = *v;
    }
    if (!std::isfinite(fix.time_s) || checkGpsFix(fix) != SampleCheck::kOk) {
      ++trace_.counts.skipped_invalid;
      return;
    }
    trace_.fixes.push_back(fix);
    trace_.odometer_step_m.push_back(kNaN);
    trace_.turn_step_deg.push_back(kNaN);
    ++trace_.counts.fixes;
  }

  static constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;
  GpsTrace& trace_;
  double day_s_ = kNaN;  ///< seconds since 1970 of the current date, from RMC
};

}  // namespace

GpsTrace readNmea(const std::string& path) {
  LineInput in(path);
  GpsTrace trace;
  trace.format = "nmea";
  NmeaParser parser(trace);
  std::string line, body;
  std::vector<std::string> f;
  std::size_t n = 0, sentences = 0;
  while (in.getline(line)) {
    n = in.lineNumber();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] != '$') throw InputError(path, n, "not an NMEA 0183 sentence (no leading $)");
    ++sentences;
    if (!checksumOk(line, body)) {
      ++trace.counts.skipped_checksum;
      continue;
    }
    splitCsvLine(body, f);
    parser.sentence(f);
  }
  if (sentences == 0) throw InputError(path, 0, "no NMEA sentence in the file");
  return trace;
}

}  // namespace nav::gps
