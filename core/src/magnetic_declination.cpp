#include "nav/core/magnetic_declination.hpp"

#include <GeographicLib/MagneticModel.hpp>

#include <dlfcn.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "nav/core/input_error.hpp"

// Where the models lie relative to the folder of the program or library holding this code:
// <prefix>/bin -> <prefix>/share/navigator/magnetic, and <prefix>/<libdir> -> the same. The
// build tree copies the models to <build>/share/navigator/magnetic, beside apps/, tests/, ...
#ifndef NAV_MAGNETIC_FROM_LIBDIR
#define NAV_MAGNETIC_FROM_LIBDIR "../share/navigator/magnetic"
#endif

namespace nav {
namespace {

bool isLeap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

double decimalYear(int y, unsigned m, unsigned d) {
  static constexpr int kCum[] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  const int day_of_year = kCum[m - 1] + static_cast<int>(d) - 1 + (m > 2 && isLeap(y) ? 1 : 0);
  return y + day_of_year / (isLeap(y) ? 366.0 : 365.0);
}

}  // namespace

std::vector<std::string> magneticDirCandidates() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("NAVIGATOR_MAGNETIC_PATH"); env && *env) {
    dirs.emplace_back(env);
    return dirs;  // the user's choice: no fallback that would hide a wrong path
  }
  if (const char* env = std::getenv("GEOGRAPHICLIB_MAGNETIC_PATH"); env && *env) {
    dirs.emplace_back(env);
  }
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&magneticDirCandidates), &info) != 0 && info.dli_fname) {
    std::error_code ec;
    const std::filesystem::path module = std::filesystem::canonical(info.dli_fname, ec);
    if (!ec) {
      const std::filesystem::path dir = module.parent_path();
      dirs.push_back((dir / "../share/navigator/magnetic").lexically_normal().string());
      dirs.push_back((dir / NAV_MAGNETIC_FROM_LIBDIR).lexically_normal().string());
    }
  }
  dirs.push_back(GeographicLib::MagneticModel::DefaultMagneticPath());
  return dirs;
}

std::string defaultMagneticDir() {
  const std::vector<std::string> dirs = magneticDirCandidates();
  for (const std::string& d : dirs) {
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::path(d) / "wmm2025.wmm", ec)) return d;
  }
  return dirs.front();  // none holds the models: the error names the first place looked
}

Declination worldMagneticDeclination(double lat_deg, double lon_deg, double decimal_year,
                                     const std::string& dir) {
  Declination out;
  out.model = decimal_year < 2025.0 ? "wmm2020" : "wmm2025";
  try {
    const GeographicLib::MagneticModel mag(out.model, dir);
    double bx = 0, by = 0, bz = 0, h = 0, f = 0, d = 0, i = 0;
    mag(decimal_year, lat_deg, lon_deg, 0.0, bx, by, bz);
    GeographicLib::MagneticModel::FieldComponents(bx, by, bz, h, f, d, i);
    out.declination_deg = d;
    out.horizontal_nt = h;
    out.extrapolated = decimal_year < mag.MinTime() || decimal_year > mag.MaxTime();
  } catch (const GeographicLib::GeographicErr& e) {
    throw InputError(dir + "/" + out.model + ".wmm", 0,
                     std::string("cannot read the World Magnetic Model: ") + e.what());
  }
  return out;
}

std::optional<double> decimalYearFromIsoDate(std::string_view date) {
  int y = 0;
  unsigned m = 0, d = 0;
  char tail = 0;
  const std::string s(date);
  if (std::sscanf(s.c_str(), "%4d-%2u-%2u%c", &y, &m, &d, &tail) != 3) return std::nullopt;
  const std::chrono::year_month_day ymd{std::chrono::year{y}, std::chrono::month{m},
                                        std::chrono::day{d}};
  if (!ymd.ok() || s.size() != 10) return std::nullopt;
  return decimalYear(y, m, d);
}

double decimalYearToday() {
  const auto today = std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now());
  const std::chrono::year_month_day ymd{today};
  return decimalYear(static_cast<int>(ymd.year()), static_cast<unsigned>(ymd.month()),
                     static_cast<unsigned>(ymd.day()));
}

std::optional<double> decimalYearOfDrive(const std::optional<std::string>& iso_date) {
  return iso_date ? decimalYearFromIsoDate(*iso_date) : std::optional<double>(decimalYearToday());
}

}  // namespace nav
