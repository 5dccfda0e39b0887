#pragma once
/// @file drive_simulator.hpp
/// A simulated drive log (CSV v1) with ground truth: an urban drive in the plane, placed at a
/// geographic origin, seen through the sensor error models. Figures from such drives are
/// simulated, and labelled so.

#include <cstdint>
#include <ostream>

#include "nav/core/local_frame.hpp"
#include "nav/sim/sensor_models.hpp"
#include "nav/sim/urban_drive.hpp"

namespace nav::sim {

struct SimulatedDriveConfig {
  double duration_s = 600.0;
  double rate_hz = 10.0;             ///< gyro, compass and speed rate
  LatLon origin{35.6812, 139.7671};  ///< Tokyo station
  std::uint64_t seed = 1;
  UrbanDriveConfig drive;
  GyroErrorModel gyro;
  CompassErrorModel compass;
  OdometerErrorModel odometer;
  GpsErrorModel gps;
  bool write_compass = true;
  bool write_gps = true;
};

/// Counts of what was written.
struct SimulatedDriveSummary {
  std::size_t rows = 0;
  std::size_t gps_fixes = 0;
  std::size_t gps_outliers = 0;
  double distance_m = 0.0;
};

/// Writes the drive log, with truth columns, to `out`.
SimulatedDriveSummary writeSimulatedDrive(const SimulatedDriveConfig& cfg, std::ostream& out);

}  // namespace nav::sim
