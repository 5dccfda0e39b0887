#pragma once
/// @file magnetic_declination.hpp
/// Magnetic declination (the paper's "variance") from the World Magnetic Model shipped with the
/// navigator (data/magnetic), evaluated by GeographicLib::MagneticModel. Works offline.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nav {

struct Declination {
  double declination_deg = 0.0;  ///< east positive: true = magnetic + declination
  double horizontal_nt = 0.0;    ///< horizontal intensity, nT
  std::string model;             ///< "wmm2020" or "wmm2025"
  bool extrapolated = false;     ///< the date is outside the model's valid span
};

/// The places looked for the .wmm files, in order: $NAVIGATOR_MAGNETIC_PATH alone when it is
/// set; else $GEOGRAPHICLIB_MAGNETIC_PATH, then `share/navigator/magnetic` beside the folder of
/// the program or library that holds this code (an install prefix, or the build tree), then
/// GeographicLib's own default folder.
std::vector<std::string> magneticDirCandidates();
/// The first of magneticDirCandidates() that holds wmm2025.wmm (else the first candidate, so
/// that the error names it). No path of the source tree is built in.
std::string defaultMagneticDir();

/// Declination at a position (height 0) and decimal year. Throws InputError naming the file if
/// the model cannot be read.
Declination worldMagneticDeclination(double lat_deg, double lon_deg, double decimal_year,
                                     const std::string& dir = defaultMagneticDir());

/// "YYYY-MM-DD" to a decimal year (2026-07-02 is about 2026.5); nullopt if not a valid date.
std::optional<double> decimalYearFromIsoDate(std::string_view date);
/// Today's date (UTC) as a decimal year.
double decimalYearToday();
/// A drive's date as a decimal year: `iso_date` ("YYYY-MM-DD"), today when none is given;
/// nullopt when it is given and not a valid date (the caller names the option or key).
std::optional<double> decimalYearOfDrive(const std::optional<std::string>& iso_date);

}  // namespace nav
