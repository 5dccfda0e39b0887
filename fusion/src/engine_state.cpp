#include "nav/fusion/engine_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string_view>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/key_value_file.hpp"
#include "nav/core/output_file.hpp"

namespace nav::fusion {
namespace {
constexpr const char* kMagic = "# navigator state v2";
/// Version 1 files saved k, true rate = (measured - b)(1 + k), under the name of eq. 4's e;
/// version 2 saves e itself: Omega_o = (1 + e) Omega_i + b, so e = -k / (1 + k).
constexpr const char* kMagicV1 = "# navigator state v1";
}  // namespace

namespace {

using Values = std::map<std::string, double>;

std::optional<double> valueOf(const Values& v, const char* key) {
  const auto it = v.find(key);
  if (it == v.end()) return std::nullopt;
  return it->second;
}

/// The numbers of a state file by key; an error names the line that is not a number.
std::optional<Values> numbersOf(const KeyValueFile& f, const std::string& path, std::string& why) {
  Values v;
  for (const KeyValueEntry& e : f.entries) {
    const auto num = parseFiniteDouble(e.value);
    if (!num) {
      why = path + ":" + std::to_string(e.line) + ": not 'key = number'";
      return std::nullopt;
    }
    v[e.key] = *num;
  }
  return v;
}

struct KeyRange {
  const char* key;
  double lo, hi;
};

/// What each key may hold: a state past these would not describe a car's sensors (and values
/// like 1e300 would make the filter non-finite). The compass's units are the log's own, so its
/// offsets and semi-axes are bounded loosely; their ratio is checked in readCompass.
constexpr KeyRange kRanges[] = {
    {"gyro_bias_dps", -10.0, 10.0},   {"odo_scale", 0.5, 1.5},
    {"compass_calibrated", 0.0, 1.0}, {"mag_off_x", -1e6, 1e6},
    {"mag_off_y", -1e6, 1e6},         {"mag_amp_x", 0.0, 1e6},
    {"mag_amp_y", 0.0, 1e6},          {"gyro_scale_error", -0.2, 0.2},
    {"lat_deg", -90.0, 90.0},         {"lon_deg", -180.0, 180.0},
    {"heading_deg", -360.0, 360.0},
};

/// The first value out of its range, as a message; empty when all are in range.
std::string outOfRange(const Values& v) {
  for (const KeyRange& r : kRanges) {
    const auto x = valueOf(v, r.key);
    if (!x || (*x >= r.lo && *x <= r.hi)) continue;
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%s = %g is outside [%g, %g]", r.key, *x, r.lo, r.hi);
    return buf;
  }
  return {};
}

/// The calibrated compass, when the file says so and every value is there and plausible.
void readCompass(const Values& v, EngineState& s) {
  const auto flag = valueOf(v, "compass_calibrated");
  const auto ox = valueOf(v, "mag_off_x"), oy = valueOf(v, "mag_off_y");
  const auto ax = valueOf(v, "mag_amp_x"), ay = valueOf(v, "mag_amp_y");
  if (!flag || *flag == 0.0 || !ox || !oy || !ax || !ay || !(*ax > 0.0) || !(*ay > 0.0)) return;
  // A hard-iron offset a hundred times the field would leave no heading to read.
  const double amp = std::max(*ax, *ay);
  if (std::abs(*ox) > 100.0 * amp || std::abs(*oy) > 100.0 * amp || *ax < 0.01 * *ay ||
      *ay < 0.01 * *ax) {
    return;
  }
  s.compass_calibrated = true;
  s.mag_off_x = *ox;
  s.mag_off_y = *oy;
  s.mag_amp_x = *ax;
  s.mag_amp_y = *ay;
}

/// The gyro scale error e (eq. 4); version 1 files saved k = -e / (1 + e).
void readGyroScale(const Values& v, bool v1, EngineState& s) {
  const auto e = valueOf(v, "gyro_scale_error");
  if (!e || std::abs(*e) > 0.2) return;
  s.gyro_scale_error = v1 ? -*e / (1.0 + *e) : *e;
}

void readPositionAndHeading(const Values& v, EngineState& s) {
  const auto lat = valueOf(v, "lat_deg"), lon = valueOf(v, "lon_deg");
  if (lat && lon && std::abs(*lat) <= 90.0 && std::abs(*lon) <= 180.0) {
    s.has_position = true;
    s.lat_deg = *lat;
    s.lon_deg = *lon;
  }
  if (const auto h = valueOf(v, "heading_deg")) {
    s.has_heading = true;
    s.heading_deg = *h;
  }
}

}  // namespace

std::optional<EngineState> readEngineState(const std::string& path, std::string& why) {
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  if (type == std::filesystem::file_type::not_found) {
    why = "no state file " + path;
    return std::nullopt;
  }
  if (ec || type != std::filesystem::file_type::regular) {
    // A folder, a FIFO, a device (it would block or never end), one behind an unreadable
    // folder or a symlink loop: not read.
    why = path + ": " + (ec ? ec.message() : std::string("not a regular file"));
    return std::nullopt;
  }
  KeyValueFile f;
  try {
    f = readKeyValueFile(path);
  } catch (const InputError& e) {
    why = path + ": not a navigator state file (" + e.problem() + ")";
    return std::nullopt;
  }
  if (f.first_line != kMagic && f.first_line != kMagicV1) {
    why = path + ": not a navigator state file";
    return std::nullopt;
  }
  const auto v = numbersOf(f, path, why);
  if (!v) return std::nullopt;
  if (const std::string bad = outOfRange(*v); !bad.empty()) {
    why = path + ": " + bad;
    return std::nullopt;
  }
  EngineState s;
  const auto bias = valueOf(*v, "gyro_bias_dps"), odo = valueOf(*v, "odo_scale");
  if (!bias || !odo || !(*odo > 0.5 && *odo < 1.5) || std::abs(*bias) > 10.0) {
    why = path + ": missing or implausible calibration";
    return std::nullopt;
  }
  s.gyro_bias_dps = *bias;
  s.odo_scale = *odo;
  readCompass(*v, s);
  readGyroScale(*v, f.first_line == kMagicV1, s);
  readPositionAndHeading(*v, s);
  return s;
}

std::string nonFiniteField(const EngineState& s) {
  const std::pair<const char*, double> fields[] = {{"gyro_bias_dps", s.gyro_bias_dps},
                                                   {"odo_scale", s.odo_scale},
                                                   {"mag_off_x", s.mag_off_x},
                                                   {"mag_off_y", s.mag_off_y},
                                                   {"mag_amp_x", s.mag_amp_x},
                                                   {"mag_amp_y", s.mag_amp_y},
                                                   {"gyro_scale_error", s.gyro_scale_error}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) return name;
  }
  // A state without a position (a drive of gyro and compass only) or heading is a valid state.
  if (s.has_position && !std::isfinite(s.lat_deg)) return "lat_deg";
  if (s.has_position && !std::isfinite(s.lon_deg)) return "lon_deg";
  if (s.has_heading && !std::isfinite(s.heading_deg)) return "heading_deg";
  return {};
}

bool mayReplaceStateFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return true;
  try {
    const KeyValueFile f = readKeyValueFile(path);
    return f.first_line == kMagic || f.first_line == kMagicV1;
  } catch (const InputError&) {
    return false;
  }
}

namespace {

/// `s` as the reader will take it back: a value past its key's range (a compass whose fitted
/// semi-axis ran past 1e6 units, say) would make the whole file refused; such a value is
/// written as a fresh engine's instead, and a compass value so drops the compass calibration.
EngineState withinFileRanges(const EngineState& s) {
  EngineState w = s;
  const EngineState fresh;
  const auto in = [](const char* key, double v) {
    for (const KeyRange& r : kRanges) {
      if (std::string_view(r.key) == key) return v >= r.lo && v <= r.hi;
    }
    return true;
  };
  if (!in("gyro_bias_dps", w.gyro_bias_dps)) w.gyro_bias_dps = fresh.gyro_bias_dps;
  if (!in("odo_scale", w.odo_scale)) w.odo_scale = fresh.odo_scale;
  if (!in("gyro_scale_error", w.gyro_scale_error)) w.gyro_scale_error = fresh.gyro_scale_error;
  if (!in("mag_off_x", w.mag_off_x) || !in("mag_off_y", w.mag_off_y) ||
      !in("mag_amp_x", w.mag_amp_x) || !in("mag_amp_y", w.mag_amp_y)) {
    w.compass_calibrated = false;
    w.mag_off_x = fresh.mag_off_x;
    w.mag_off_y = fresh.mag_off_y;
    w.mag_amp_x = fresh.mag_amp_x;
    w.mag_amp_y = fresh.mag_amp_y;
  }
  if (w.has_heading && !in("heading_deg", w.heading_deg)) w.has_heading = false;
  return w;
}

}  // namespace

void writeEngineState(std::ostream& o, const EngineState& state) {
  if (const std::string bad = nonFiniteField(state); !bad.empty()) {
    throw std::runtime_error("the engine's state is not finite (" + bad + "): not saved");
  }
  const EngineState s = withinFileRanges(state);
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%s\ngyro_bias_dps = %.6f\nodo_scale = %.6f\ncompass_calibrated = %d\n"
                "mag_off_x = %.6f\nmag_off_y = %.6f\nmag_amp_x = %.6f\nmag_amp_y = %.6f\n",
                kMagic, s.gyro_bias_dps, s.odo_scale, s.compass_calibrated ? 1 : 0, s.mag_off_x,
                s.mag_off_y, s.mag_amp_x, s.mag_amp_y);
  o << buf;
  std::snprintf(buf, sizeof(buf), "gyro_scale_error = %.6f\n", s.gyro_scale_error);
  o << buf;
  if (s.has_position) {
    std::snprintf(buf, sizeof(buf), "lat_deg = %.8f\nlon_deg = %.8f\n", s.lat_deg, s.lon_deg);
    o << buf;
  }
  if (s.has_heading) {
    std::snprintf(buf, sizeof(buf), "heading_deg = %.4f\n", s.heading_deg);
    o << buf;
  }
}

void writeEngineState(const std::string& path, const EngineState& s) {
  OutputFile f(path, FileAccess::kPrivate);
  writeEngineState(f.stream(), s);
  f.commit();
}

}  // namespace nav::fusion
