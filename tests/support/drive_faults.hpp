#pragma once
// Faults a car really has, injected into a drive log (plain or gzip) for tests: a stuck speed
// sensor, a stuck odometer, a gyro that stops, a GPS receiver that jumps, an odometer that
// jumps.
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "nav/core/csv_line.hpp"
#include "nav/core/line_input.hpp"

namespace nav::test {

enum class Fault {
  kSpeedStuckAtZero,     ///< speed_mps reads 0 (the odometer is fine)
  kDistanceStuckAtZero,  ///< speed 0 and the odometer frozen; it goes on from there after
  kGyroGap,              ///< no yaw rate at all
  kGpsJump,              ///< every fix 500 m north of where it was
  kOdometerJump,         ///< the odometer jumps 2.5 km ahead at `from_s` (and stays ahead)
};

/// Copies the drive log `in` to `out` with `fault` from `from_s` to `to_s` (time_s).
inline void injectFault(const std::string& in, const std::string& out, Fault fault, double from_s,
                        double to_s) {
  LineInput src(in);
  std::ofstream dst(out);
  std::string line;
  std::vector<std::string> cells;
  std::map<std::string, std::size_t> col;
  double frozen_odometer = -1.0, lost_m = 0.0;
  char buf[64];
  const auto number = [&](const char* name) { return std::stod(cells[col.at(name)]); };
  const auto set = [&](const char* name, double v, const char* fmt) {
    std::snprintf(buf, sizeof(buf), fmt, v);
    cells[col.at(name)] = buf;
  };
  while (src.getline(line)) {
    if (line.empty() || line[0] == '#') {
      dst << line << '\n';
      continue;
    }
    splitCsvLine(line, cells);
    if (col.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) col[cells[i]] = i;
      dst << line << '\n';
      continue;
    }
    const double t = std::stod(cells[0]);
    const bool in_window = t >= from_s && t < to_s;
    switch (fault) {
      case Fault::kSpeedStuckAtZero:
        if (in_window) cells[col.at("speed_mps")] = "0";
        break;
      case Fault::kDistanceStuckAtZero: {
        const double odo = number("odometer_m");
        if (in_window) {
          if (frozen_odometer < 0.0) frozen_odometer = odo;
          lost_m = odo - frozen_odometer;
          cells[col.at("speed_mps")] = "0";
        }
        if (t >= from_s) set("odometer_m", odo - lost_m, "%.2f");
        break;
      }
      case Fault::kGyroGap:
        if (in_window) cells[col.at("yaw_rate_dps")] = "";
        break;
      case Fault::kGpsJump:
        if (in_window && !cells[col.at("gps_lat_deg")].empty()) {
          set("gps_lat_deg", number("gps_lat_deg") + 500.0 / 111320.0, "%.9f");
        }
        break;
      case Fault::kOdometerJump:
        if (t >= from_s) set("odometer_m", number("odometer_m") + 2500.0, "%.2f");
        break;
    }
    for (std::size_t i = 0; i < cells.size(); ++i) dst << (i ? "," : "") << cells[i];
    dst << '\n';
  }
}

}  // namespace nav::test
