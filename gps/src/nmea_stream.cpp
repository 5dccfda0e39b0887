#include "nav/gps/nmea_stream.hpp"

#include <cmath>
#include <cstdlib>

#include "nav/core/csv_line.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/gps/trace.hpp"

namespace nav::gps {
namespace {

constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;
constexpr double kHalfDayS = 43200.0;

/// ddmm.mmmm and a hemisphere letter to degrees; NaN if malformed.
double nmeaAngle(const std::string& v, const std::string& hemi, int degree_digits) {
  if (v.size() < static_cast<std::size_t>(degree_digits) + 2) return kNaN;
  const auto deg =
      parseFiniteDouble(std::string_view(v).substr(0, static_cast<std::size_t>(degree_digits)));
  const auto min =
      parseFiniteDouble(std::string_view(v).substr(static_cast<std::size_t>(degree_digits)));
  if (!deg || !min || *min >= 60.0 || *min < 0.0) return kNaN;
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
  if (!h || !m || !s || *h > 23 || *m > 59 || *s < 0 || *s >= 61) return kNaN;
  return *h * 3600.0 + *m * 60.0 + *s;
}

/// Midnight UTC of a date as seconds since 1970; NaN if not a date.
double dayS(int year, int month, int day) {
  if (month < 1 || month > 12 || day < 1 || day > 31 || year < 1980 || year > 2200) return kNaN;
  char iso[32];
  std::snprintf(iso, sizeof(iso), "%04d-%02d-%02dT00:00:00Z", year, month, day);
  return parseIsoTime(iso);
}

/// The date of an RMC sentence (ddmmyy); NaN if absent. Two-digit years: GPS began in 1980.
double rmcDayS(const std::string& ddmmyy) {
  if (ddmmyy.size() != 6) return kNaN;
  const auto v = parseInt64(ddmmyy);
  if (!v) return kNaN;
  const int yy = static_cast<int>(*v % 100);
  return dayS(yy >= 80 ? 1900 + yy : 2000 + yy, static_cast<int>(*v / 100 % 100),
              static_cast<int>(*v / 10000));
}

double number(const std::vector<std::string>& f, std::size_t i) {
  if (i >= f.size()) return kNaN;
  const auto v = parseFiniteDouble(f[i]);
  return v ? *v : kNaN;
}

const std::string& field(const std::vector<std::string>& f, std::size_t i) {
  static const std::string kEmpty;
  return i < f.size() ? f[i] : kEmpty;
}

/// Splits the body of a sentence (between '$' and '*') at commas.
void splitFields(std::string_view body, std::vector<std::string>& out) {
  std::size_t n = 0, start = 0;
  while (true) {
    const std::size_t comma = body.find(',', start);
    const std::string_view cell = body.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (n == out.size()) out.emplace_back();
    out[n++].assign(cell);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  out.resize(n);
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

NmeaStream::NmeaStream(std::size_t hold_undated_epochs) : hold_undated_(hold_undated_epochs) {}

void NmeaStream::push(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\n')) {
    line.remove_suffix(1);
  }
  if (line.empty()) return;
  if (!looksLikeNmea(line)) {
    ++counts_.not_nmea;
    return;
  }
  ++counts_.sentences;
  std::string_view body = line.substr(1);
  const std::size_t star = line.rfind('*');
  if (star == std::string_view::npos) {
    ++counts_.no_checksum;
  } else {
    unsigned sum = 0;
    for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
    const int hi = star + 1 < line.size() ? hexDigit(line[star + 1]) : -1;
    const int lo = star + 2 < line.size() ? hexDigit(line[star + 2]) : -1;
    if (hi < 0 || lo < 0 || static_cast<unsigned>(hi * 16 + lo) != sum) {
      ++counts_.bad_checksum;
      return;
    }
    body = line.substr(1, star - 1);
  }
  splitFields(body, fields_);
  sentence(fields_);
}

NmeaStream::Epoch& NmeaStream::epochAt(const std::string& time_text) {
  const double t = nmeaTime(time_text);
  if (current_.open && std::abs(current_.time_of_day_s - t) < 1e-3) return current_;
  closeEpoch();
  current_ = Epoch{};
  current_.time_of_day_s = t;
  current_.open = true;
  return current_;
}

void NmeaStream::sentence(const std::vector<std::string>& f) {
  if (f.empty() || f[0].size() < 5) return;
  const std::string_view type = std::string_view(f[0]).substr(f[0].size() - 3);
  if (type == "GGA" || type == "RMC" || type == "GLL" || type == "ZDA") {
    const std::string& time_text = type == "GLL" ? field(f, 5) : field(f, 1);
    if (!std::isfinite(nmeaTime(time_text))) return;  // a sentence of no epoch
    Epoch& e = epochAt(time_text);
    if (type == "GGA") {
      gga(f, e);
    } else if (type == "RMC") {
      rmc(f, e);
    } else if (type == "GLL") {
      gll(f, e);
    } else {
      zda(f, e);
    }
    return;
  }
  if (!current_.open) return;  // VTG and GSA carry no time: they join the epoch being read
  if (type == "VTG") {
    vtg(f, current_);
  } else if (type == "GSA") {
    current_.gsa_hdop = number(f, 16);
  }
}

void NmeaStream::gga(const std::vector<std::string>& f, Epoch& e) {
  const std::string& quality = field(f, 6);
  if (quality.empty() || quality == "0") {
    e.said_no_fix = true;
    return;
  }
  e.lat_deg = nmeaAngle(field(f, 2), field(f, 3), 2);
  e.lon_deg = nmeaAngle(field(f, 4), field(f, 5), 3);
  e.position_rank = 3;
  e.hdop = number(f, 8);
  e.alt_m = number(f, 9);
}

void NmeaStream::rmc(const std::vector<std::string>& f, Epoch& e) {
  if (const double d = rmcDayS(field(f, 9)); std::isfinite(d)) e.day_s = d;
  if (field(f, 2) != "A") {
    e.said_no_fix = true;
    return;
  }
  if (e.position_rank < 2) {
    e.lat_deg = nmeaAngle(field(f, 3), field(f, 4), 2);
    e.lon_deg = nmeaAngle(field(f, 5), field(f, 6), 3);
    e.position_rank = 2;
  }
  if (const double v = number(f, 7); std::isfinite(v)) {
    e.speed_mps = v * kMetresPerSecondPerKnot;
    e.speed_from_rmc = true;
  }
  if (const double c = number(f, 8); std::isfinite(c)) e.course_deg = c;
}

void NmeaStream::gll(const std::vector<std::string>& f, Epoch& e) {
  if (field(f, 6) != "A") {
    e.said_no_fix = true;
    return;
  }
  if (e.position_rank < 1) {
    e.lat_deg = nmeaAngle(field(f, 1), field(f, 2), 2);
    e.lon_deg = nmeaAngle(field(f, 3), field(f, 4), 3);
    e.position_rank = 1;
  }
}

void NmeaStream::zda(const std::vector<std::string>& f, Epoch& e) {
  const auto d = parseInt64(field(f, 2)), m = parseInt64(field(f, 3)), y = parseInt64(field(f, 4));
  if (!d || !m || !y) return;
  const double day = dayS(static_cast<int>(*y), static_cast<int>(*m), static_cast<int>(*d));
  if (std::isfinite(day)) e.day_s = day;
}

void NmeaStream::vtg(const std::vector<std::string>& f, Epoch& e) {
  if (e.speed_from_rmc) return;
  // NMEA 2.3: course,T,course,M,knots,N,km/h,K,mode; NMEA 2.0 without the unit letters.
  const bool lettered = field(f, 2) == "T";
  const double course = number(f, 1);
  const double kmh = number(f, lettered ? 7 : 4);
  const double knots = number(f, lettered ? 5 : 3);
  if (std::isfinite(course)) e.course_deg = course;
  if (std::isfinite(kmh)) {
    e.speed_mps = kmh / 3.6;
  } else if (std::isfinite(knots)) {
    e.speed_mps = knots * kMetresPerSecondPerKnot;
  }
}

void NmeaStream::closeEpoch() {
  if (!current_.open) return;
  current_.open = false;
  ++counts_.epochs;
  if (current_.position_rank == 0) {
    if (current_.said_no_fix) ++counts_.no_fix;
    // Its date still dates its neighbours.
    if (std::isfinite(current_.day_s) && !timing_undated_) {
      if (held_.empty()) {
        last_day_s_ = current_.day_s;
        last_tod_s_ = current_.time_of_day_s;
      } else {
        held_.push_back(current_);
      }
    }
    release(false);
    return;
  }
  held_.push_back(current_);
  release(false);
}

void NmeaStream::emit(const Epoch& e, double day_s) {
  last_day_s_ = day_s;
  last_tod_s_ = e.time_of_day_s;
  if (e.position_rank == 0) return;  // a dated epoch without a fix, held for its date
  GpsFix fix;
  fix.time_s = day_s + e.time_of_day_s;
  fix.lat_deg = e.lat_deg;
  fix.lon_deg = e.lon_deg;
  fix.hdop = std::isfinite(e.hdop) ? e.hdop : e.gsa_hdop;
  fix.alt_m = e.alt_m;
  fix.speed_mps = e.speed_mps;
  fix.course_deg = e.course_deg;
  if (checkGpsFix(fix) != SampleCheck::kOk) {
    ++counts_.invalid;
    return;
  }
  if (timing_undated_) ++counts_.undated;
  ready_.push_back(fix);
}

void NmeaStream::release(bool all) {
  while (!held_.empty()) {
    const Epoch e = held_.front();
    if (std::isfinite(last_day_s_)) {
      // Forward from the last fix: its own date, else the last one rolled over at midnight.
      double day = std::isfinite(e.day_s) && !timing_undated_ ? e.day_s : last_day_s_;
      if (!(std::isfinite(e.day_s) && !timing_undated_) &&
          e.time_of_day_s < last_tod_s_ - kHalfDayS) {
        day += 86400.0;
      }
      held_.pop_front();
      emit(e, day);
      continue;
    }
    // No fix has gone out yet: the first date of what is held dates what comes before it.
    std::size_t j = 0;
    while (j < held_.size() && !std::isfinite(held_[j].day_s)) ++j;
    if (j < held_.size()) {
      const Epoch dated = held_[j];
      for (std::size_t i = 0; i < j; ++i) {
        const Epoch b = held_.front();
        held_.pop_front();
        const double day =
            dated.day_s - (b.time_of_day_s > dated.time_of_day_s + kHalfDayS ? 86400.0 : 0.0);
        emit(b, day);
      }
      const Epoch first_dated = held_.front();
      held_.pop_front();
      emit(first_dated, first_dated.day_s);
      continue;
    }
    if (!all && held_.size() <= hold_undated_) return;  // wait for a date
    // No date in sight: seconds of the day, counted on from a first midnight at 0.
    timing_undated_ = true;
    held_.pop_front();
    emit(e, 0.0);
  }
}

void NmeaStream::endOfBurst() { closeEpoch(); }

void NmeaStream::finish() {
  closeEpoch();
  release(true);
}

bool NmeaStream::pop(GpsFix& fix) {
  if (ready_.empty()) return false;
  fix = ready_.front();
  ready_.pop_front();
  return true;
}

}  // namespace nav::gps
