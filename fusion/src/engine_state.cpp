#include "nav/fusion/engine_state.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "nav/core/atomic_file.hpp"
#include "nav/core/csv_line.hpp"

namespace nav::fusion {
namespace {
constexpr const char* kMagic = "# navigator state v2";
/// Version 1 files saved k, true rate = (measured - b)(1 + k), under the name of eq. 4's e;
/// version 2 saves e itself: Omega_o = (1 + e) Omega_i + b, so e = -k / (1 + k).
constexpr const char* kMagicV1 = "# navigator state v1";
}

std::optional<EngineState> readEngineState(const std::string& path, std::string& why) {
  std::ifstream in(path);
  if (!in) {
    why = "no state file " + path;
    return std::nullopt;
  }
  std::string line;
  if (!std::getline(in, line) || (line != kMagic && line != kMagicV1)) {
    why = path + ": not a navigator state file";
    return std::nullopt;
  }
  const bool v1 = line == kMagicV1;
  std::map<std::string, double> v;
  std::size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    const auto num =
        eq == std::string::npos ? std::nullopt : parseFiniteDouble(line.substr(eq + 1));
    if (!num) {
      why = path + ":" + std::to_string(n) + ": not 'key = number'";
      return std::nullopt;
    }
    std::string key = line.substr(0, eq);
    while (!key.empty() && key.back() == ' ') key.pop_back();
    v[key] = *num;
  }
  auto get = [&](const char* k, double& out) {
    auto it = v.find(k);
    if (it == v.end()) return false;
    out = it->second;
    return true;
  };
  EngineState s;
  double flag = 0.0;
  if (!get("gyro_bias_dps", s.gyro_bias_dps) || !get("odo_scale", s.odo_scale) ||
      !(s.odo_scale > 0.5 && s.odo_scale < 1.5) || std::abs(s.gyro_bias_dps) > 10.0) {
    why = path + ": missing or implausible calibration";
    return std::nullopt;
  }
  if (get("compass_calibrated", flag) && flag != 0.0 && get("mag_off_x", s.mag_off_x) &&
      get("mag_off_y", s.mag_off_y) && get("mag_amp_x", s.mag_amp_x) &&
      get("mag_amp_y", s.mag_amp_y) && s.mag_amp_x > 0.0 && s.mag_amp_y > 0.0) {
    s.compass_calibrated = true;
  }
  if (!get("gyro_scale_error", s.gyro_scale_error) || std::abs(s.gyro_scale_error) > 0.2) {
    s.gyro_scale_error = 0.0;
  } else if (v1) {
    s.gyro_scale_error = -s.gyro_scale_error / (1.0 + s.gyro_scale_error);
  }
  s.has_position = get("lat_deg", s.lat_deg) && get("lon_deg", s.lon_deg) &&
                   std::abs(s.lat_deg) <= 90.0 && std::abs(s.lon_deg) <= 180.0;
  s.has_heading = get("heading_deg", s.heading_deg);
  return s;
}

void writeEngineState(const std::string& path, const EngineState& s) {
  AtomicOutputFile f(path);
  auto& o = f.stream();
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
  f.commit();
}

}  // namespace nav::fusion
