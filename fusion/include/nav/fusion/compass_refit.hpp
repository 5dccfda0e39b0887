#pragma once
/// @file compass_refit.hpp
/// The consistency check of a learned compass calibration and its refit from the readings that
/// fit (compass_calibration.hpp). A kept reading taken at rotation r, when the filter's rotation
/// is now R, was taken at heading theta - (R - r): its measurement is eqs. 18-19 at that
/// heading, with the heading's extra uncertainty from the bias over the time since.

#include <array>
#include <cstddef>

#include "nav/fusion/compass_calibration.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

/// The measurement a kept reading makes of the current state.
Measurement<2> keptReadingMeasurement(const NavFilter& filter, const KeptCompassReading& k,
                                      double time_s, double declination_rad, double noise_sd);

struct CompassConsistency {
  std::size_t checked = 0;
  std::size_t outliers = 0;
  std::array<bool, CompassCalibration::kSectors * CompassCalibration::kKeptPerSector> outlier{};
  bool consistent = false;
};

/// Every kept reading against the current calibration.
CompassConsistency checkCompassConsistency(const CompassCalibration& cal, const NavFilter& filter,
                                           double time_s, double declination_rad,
                                           double noise_sd);

/// Forgets the calibration's covariance (back to the priors `offset_sd`, `amp_sd`), widens the
/// heading by what such offsets can do when `heading_from_compass`, and fuses the kept readings
/// again. Returns the number fused.
std::size_t refitCompass(const CompassCalibration& cal, NavFilter& filter, double time_s,
                         double declination_rad, double noise_sd, double offset_sd, double amp_sd,
                         bool heading_from_compass, double gate_chi2);

}  // namespace nav::fusion
