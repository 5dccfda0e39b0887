#include "nav/sim/drive_faults.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "nav/core/angles.hpp"
#include "nav/core/csv_line.hpp"

namespace nav::sim {
namespace {

struct FaultName {
  const char* name;
  DriveFaultKind kind;
  std::size_t min_values, max_values;
  const char* takes;
};

constexpr FaultName kFaults[] = {
    {"first-fix", DriveFaultKind::kFirstFix, 2, 3, "DURATION_S,OFFSET_M[,BEARING_DEG]"},
    {"jump", DriveFaultKind::kJump, 3, 4, "START_S,DURATION_S,OFFSET_M[,BEARING_DEG]"},
    {"multipath", DriveFaultKind::kMultipath, 4, 4, "START_S,DURATION_S,SD_M,TAU_S"},
    {"outage", DriveFaultKind::kOutage, 2, 2, "A:B"},
    {"speed-stuck", DriveFaultKind::kSpeedStuck, 2, 2, "A:B"},
    {"speed-zero-in-gps", DriveFaultKind::kSpeedZeroInGps, 0, 0, "nothing"},
    {"gyro-scale", DriveFaultKind::kGyroScale, 1, 1, "E (the scale error, -0.5..0.5)"},
    {"gyro-bias-step", DriveFaultKind::kGyroBiasStep, 2, 2, "T,DPS"},
    {"compass-burst", DriveFaultKind::kCompassBurst, 3, 4, "T,DURATION_S,UT[,BEARING_DEG]"},
    {"compass-cold", DriveFaultKind::kCompassCold, 0, 2, "[UT[,BEARING_DEG]]"},
    {"acc-optimistic", DriveFaultKind::kAccOptimistic, 1, 1, "FACTOR (over 0)"},
};

/// The numbers after the name: "A:B" for the windows that mirror --gps-outage, else a list.
std::vector<double> parseValues(const FaultName& f, const std::string& text,
                                const std::string& rest) {
  std::vector<double> values;
  if (rest.empty()) return values;
  std::vector<std::string> cells;
  if (f.kind == DriveFaultKind::kOutage || f.kind == DriveFaultKind::kSpeedStuck) {
    const auto colon = rest.find(':');
    if (colon == std::string::npos) {
      throw std::invalid_argument("fault '" + text + "': " + f.name + " takes " + f.takes);
    }
    cells = {rest.substr(0, colon), rest.substr(colon + 1)};
  } else {
    splitCsvLine(rest, cells);
  }
  for (const std::string& c : cells) {
    const auto v = parseFiniteDouble(c);
    if (!v) throw std::invalid_argument("fault '" + text + "': '" + c + "' is not a number");
    values.push_back(*v);
  }
  return values;
}

/// Why the values of a fault of kind `k` are out of range, or null.
const char* valueProblem(DriveFaultKind k, const std::vector<double>& v) {
  switch (k) {
    case DriveFaultKind::kFirstFix:
      return v[0] > 0.0 && v[1] >= 0.0 ? nullptr
                                       : "the duration must be over 0, the offset not negative";
    case DriveFaultKind::kJump:
    case DriveFaultKind::kCompassBurst:
      return v[1] > 0.0 && v[2] >= 0.0 ? nullptr
                                       : "the duration must be over 0, the size not negative";
    case DriveFaultKind::kMultipath:
      return v[1] > 0.0 && v[2] >= 0.0 && v[3] > 0.0
                 ? nullptr
                 : "the duration and time constant must be over 0, the sd not negative";
    case DriveFaultKind::kOutage:
    case DriveFaultKind::kSpeedStuck:
      return v[0] < v[1] ? nullptr : "A must be before B";
    case DriveFaultKind::kGyroScale:
      return std::abs(v[0]) <= 0.5 ? nullptr : "the scale error must lie within -0.5..0.5";
    case DriveFaultKind::kAccOptimistic:
      return v[0] > 0.0 ? nullptr : "the factor must be over 0";
    case DriveFaultKind::kCompassCold:
      return v.empty() || v[0] >= 0.0 ? nullptr : "the offset must not be negative";
    default:
      return nullptr;
  }
}

void requireValid(const DriveFault& d, const FaultName& f) {
  const char* why = d.values.size() < f.min_values || d.values.size() > f.max_values
                        ? "wrong number of values"
                        : valueProblem(d.kind, d.values);
  if (why) {
    throw std::invalid_argument("fault '" + d.text + "': " + why + " (" + f.name + " takes " +
                                f.takes + ")");
  }
}

/// Moves a fix by `distance_m` toward `bearing_rad` (clockwise from north) on WGS84.
void moveFix(DriveLogRow& row, double bearing_rad, double distance_m) {
  double lat = 0.0, lon = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(row.value(DriveColumn::kGpsLat),
                                          row.value(DriveColumn::kGpsLon), radToDeg(bearing_rad),
                                          distance_m, lat, lon);
  row.set(DriveColumn::kGpsLat, lat);
  row.set(DriveColumn::kGpsLon, lon);
}

bool inWindow(double t, double start_s, double duration_s) {
  return t >= start_s && t < start_s + duration_s;
}

}  // namespace

DriveFault parseDriveFault(const std::string& text) {
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  for (const FaultName& f : kFaults) {
    if (name != f.name) continue;
    DriveFault d{f.kind, parseValues(f, text, rest), text};
    requireValid(d, f);
    return d;
  }
  throw std::invalid_argument("unknown fault '" + name + "' (one of first-fix, jump, multipath, " +
                              "outage, speed-stuck, speed-zero-in-gps, gyro-scale, " +
                              "gyro-bias-step, compass-burst, compass-cold, acc-optimistic)");
}

const char* driveFaultHelp() {
  return "  first-fix:DURATION_S,OFFSET_M[,BEARING_DEG]   the fixes of the first seconds moved\n"
         "  jump:START_S,DURATION_S,OFFSET_M[,BEARING_DEG] the fixes of a window moved\n"
         "  multipath:START_S,DURATION_S,SD_M,TAU_S        a correlated error per axis\n"
         "  outage:A:B                                     no fix with A <= t < B\n"
         "  speed-stuck:A:B                                speed 0, odometer frozen\n"
         "  speed-zero-in-gps                              every fix's speed and course 0.00\n"
         "  gyro-scale:E                                   the yaw rate times 1 + E\n"
         "  gyro-bias-step:T,DPS                           the yaw rate plus DPS from T on\n"
         "  compass-burst:T,DURATION_S,UT[,BEARING_DEG]    a field added to the compass\n"
         "  compass-cold[:UT[,BEARING_DEG]]                a body magnetization throughout\n"
         "                                                 (default 30 % of the first reading)\n"
         "  acc-optimistic:FACTOR                          stated accuracy and HDOP / FACTOR\n";
}

std::vector<DriveColumn> columnsAddedBy(const DriveFault& f) {
  if (f.kind == DriveFaultKind::kSpeedZeroInGps) {
    return {DriveColumn::kGpsSpeed, DriveColumn::kGpsCourse};
  }
  return {};
}

DrivePerturber::DrivePerturber(std::vector<DriveFault> faults, std::uint64_t seed)
    : faults_(std::move(faults)), states_(faults_.size()), changed_(faults_.size(), 0), rng_(seed) {
  // Every fault draws its bearing now, in order: the output depends on the seed and the list.
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const DriveFault& f = faults_[i];
    const double drawn = 2.0 * kPi * uniform();
    std::size_t bearing_at = 0;
    if (f.kind == DriveFaultKind::kFirstFix) bearing_at = 2;
    if (f.kind == DriveFaultKind::kJump || f.kind == DriveFaultKind::kCompassBurst) bearing_at = 3;
    if (f.kind == DriveFaultKind::kCompassCold) bearing_at = 1;
    states_[i].bearing_rad =
        bearing_at > 0 && f.values.size() > bearing_at ? degToRad(f.values[bearing_at]) : drawn;
  }
}

double DrivePerturber::uniform() {
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;  // [0, 1), the same on every platform
}

double DrivePerturber::gaussian() {
  // Box-Muller on the engine's own bits (std::normal_distribution differs between libraries).
  const double u1 = 1.0 - uniform(), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

void DrivePerturber::apply(DriveLogRow& row) {
  if (!have_t0_) {
    t0_ = row.time_s();
    have_t0_ = true;
  }
  const double t = row.time_s() - t0_;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (applyOne(faults_[i], states_[i], row, t)) ++changed_[i];
  }
}

bool DrivePerturber::applyOne(const DriveFault& f, State& s, DriveLogRow& row, double t) {
  switch (f.kind) {
    case DriveFaultKind::kFirstFix:
    case DriveFaultKind::kJump:
    case DriveFaultKind::kMultipath:
    case DriveFaultKind::kOutage:
    case DriveFaultKind::kSpeedZeroInGps:
    case DriveFaultKind::kAccOptimistic:
      return row.has(DriveColumn::kGpsLat) && applyToFix(f, s, row, t);
    case DriveFaultKind::kSpeedStuck:
      return applySpeedStuck(f, s, row, t);
    case DriveFaultKind::kGyroScale:
    case DriveFaultKind::kGyroBiasStep:
      return row.has(DriveColumn::kYawRate) && applyToGyro(f, row, t);
    case DriveFaultKind::kCompassBurst:
    case DriveFaultKind::kCompassCold:
      return row.has(DriveColumn::kMagX) && applyToCompass(f, s, row, t);
  }
  return false;
}

bool DrivePerturber::applyToFix(const DriveFault& f, State& s, DriveLogRow& row, double t) {
  const std::vector<double>& v = f.values;
  switch (f.kind) {
    case DriveFaultKind::kFirstFix:
      if (t >= v[0]) return false;
      moveFix(row, s.bearing_rad, v[1]);
      return true;
    case DriveFaultKind::kJump:
      if (!inWindow(t, v[0], v[1])) return false;
      moveFix(row, s.bearing_rad, v[2]);
      return true;
    case DriveFaultKind::kMultipath: {
      if (!inWindow(t, v[0], v[1])) return false;
      // First-order Gauss-Markov per axis, started from its stationary spread.
      const double a = s.started ? std::exp(-(t - s.last_s) / v[3]) : 0.0;
      const double w = v[2] * std::sqrt(std::max(0.0, 1.0 - a * a));
      s.east_m = a * s.east_m + w * gaussian();
      s.north_m = a * s.north_m + w * gaussian();
      s.last_s = t;
      s.started = true;
      moveFix(row, std::atan2(s.east_m, s.north_m), std::hypot(s.east_m, s.north_m));
      return true;
    }
    case DriveFaultKind::kOutage:
      if (t < v[0] || t >= v[1]) return false;
      for (DriveColumn c :
           {DriveColumn::kGpsLat, DriveColumn::kGpsLon, DriveColumn::kGpsHdop, DriveColumn::kGpsAcc,
            DriveColumn::kGpsSpeed, DriveColumn::kGpsCourse, DriveColumn::kGpsAlt}) {
        row.clear(c);
      }
      return true;
    case DriveFaultKind::kSpeedZeroInGps:
      row.set(DriveColumn::kGpsSpeed, 0.0);
      row.set(DriveColumn::kGpsCourse, 0.0);
      return true;
    default: {  // acc-optimistic
      bool changed = false;
      for (DriveColumn c : {DriveColumn::kGpsAcc, DriveColumn::kGpsHdop}) {
        if (!row.has(c)) continue;
        row.set(c, row.value(c) / v[0]);
        changed = true;
      }
      return changed;
    }
  }
}

bool DrivePerturber::applySpeedStuck(const DriveFault& f, State& s, DriveLogRow& row, double t) {
  const bool in = t >= f.values[0] && t < f.values[1];
  bool changed = false;
  if (in && row.has(DriveColumn::kSpeed)) {
    row.set(DriveColumn::kSpeed, 0.0);
    changed = true;
  }
  if (row.has(DriveColumn::kOdometer)) {
    // The counter stops while stuck and counts on from there afterwards.
    const double odo = row.value(DriveColumn::kOdometer);
    if (in && !s.frozen) {
      s.frozen = true;
      s.frozen_odometer_m = odo;
    }
    if (s.frozen) {
      if (in) s.amount = odo - s.frozen_odometer_m;
      row.set(DriveColumn::kOdometer, odo - s.amount);
      changed = changed || s.amount != 0.0;
    }
  }
  return changed;
}

bool DrivePerturber::applyToGyro(const DriveFault& f, DriveLogRow& row, double t) {
  const double rate = row.value(DriveColumn::kYawRate);
  if (f.kind == DriveFaultKind::kGyroScale) {
    row.set(DriveColumn::kYawRate, rate * (1.0 + f.values[0]));
    return true;
  }
  if (t < f.values[0]) return false;
  row.set(DriveColumn::kYawRate, rate + f.values[1]);
  return true;
}

bool DrivePerturber::applyToCompass(const DriveFault& f, State& s, DriveLogRow& row, double t) {
  const std::vector<double>& v = f.values;
  const bool burst = f.kind == DriveFaultKind::kCompassBurst;
  if (burst && !inWindow(t, v[0], v[1])) return false;
  if (!burst && !s.started) {
    // The body magnetization: as given, or 30 % of the first reading's field.
    s.amount = !v.empty()
                   ? v[0]
                   : 0.3 * std::hypot(row.value(DriveColumn::kMagX), row.value(DriveColumn::kMagY));
    s.started = true;
  }
  const double ut = burst ? v[2] : s.amount;
  row.set(DriveColumn::kMagX, row.value(DriveColumn::kMagX) + ut * std::cos(s.bearing_rad));
  row.set(DriveColumn::kMagY, row.value(DriveColumn::kMagY) + ut * std::sin(s.bearing_rad));
  return true;
}

std::vector<std::string> DrivePerturber::faultsWithoutEffect() const {
  std::vector<std::string> none;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (changed_[i] == 0) none.push_back(faults_[i].text);
  }
  return none;
}

}  // namespace nav::sim
