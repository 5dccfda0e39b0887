#include "nav/gps/nmea_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace nav::gps {
namespace {

/// "$" + body + "*hh\r\n".
void appendSentence(const char* body, std::string& out) {
  unsigned sum = 0;
  for (const char* p = body; *p; ++p) sum ^= static_cast<unsigned char>(*p);
  char tail[8];
  std::snprintf(tail, sizeof(tail), "*%02X\r\n", sum);
  out.push_back('$');
  out.append(body);
  out.append(tail);
}

/// Degrees to NMEA's ddmm.mmmmm (or dddmm.mmmmm) and its hemisphere letter.
void angle(double deg, int degree_digits, char pos, char neg, char* text, std::size_t n,
           char& hemi) {
  hemi = deg < 0 ? neg : pos;
  double a = std::abs(deg);
  int whole = static_cast<int>(a);
  double minutes = (a - whole) * 60.0;
  if (minutes >= 59.999995) {  // would print as 60.00000
    minutes = 0.0;
    ++whole;
  }
  std::snprintf(text, n, "%0*d%08.5f", degree_digits, whole, minutes);
}

}  // namespace

void appendNmeaOfEstimate(const Estimate& e, double time_utc_s, std::string& out) {
  if (!std::isfinite(e.lat_deg) || !std::isfinite(e.lon_deg) || !std::isfinite(time_utc_s)) return;
  time_utc_s = std::round(time_utc_s * 100.0) / 100.0;  // the sentences carry centiseconds
  const double day_s = std::floor(time_utc_s / 86400.0) * 86400.0;
  const std::time_t day = static_cast<std::time_t>(day_s);
  std::tm tm{};
  gmtime_r(&day, &tm);
  const double tod = time_utc_s - day_s;
  const int hh = static_cast<int>(tod / 3600.0),
            mm = static_cast<int>(std::fmod(tod, 3600.0) / 60.0);
  const double ss = std::fmod(tod, 60.0);
  char lat[24], lon[24], hlat = 'N', hlon = 'E';
  angle(e.lat_deg, 2, 'N', 'S', lat, sizeof(lat), hlat);
  angle(e.lon_deg, 3, 'E', 'W', lon, sizeof(lon), hlon);
  const double knots = std::isfinite(e.speed_mps) ? e.speed_mps * 3600.0 / 1852.0 : 0.0;
  char course[16] = "";
  if (std::isfinite(e.heading_deg)) std::snprintf(course, sizeof(course), "%.1f", e.heading_deg);
  char body[160];
  std::snprintf(body, sizeof(body), "GPRMC,%02d%02d%05.2f,A,%s,%c,%s,%c,%.2f,%s,%02d%02d%02d,,,%c",
                hh, mm, ss, lat, hlat, lon, hlon, knots, course, tm.tm_mday, tm.tm_mon + 1,
                tm.tm_year % 100, e.source == PositionSource::kGps ? 'A' : 'E');
  appendSentence(body, out);
  const double hdop = std::isfinite(e.pos_sd_m) ? std::max(e.pos_sd_m / 5.0, 0.1) : 99.0;
  std::snprintf(body, sizeof(body), "GPGGA,%02d%02d%05.2f,%s,%c,%s,%c,%d,08,%.1f,,M,,M,,", hh, mm,
                ss, lat, hlat, lon, hlon, e.source == PositionSource::kGps ? 1 : 6, hdop);
  appendSentence(body, out);
}

}  // namespace nav::gps
