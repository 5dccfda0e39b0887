#pragma once
/// @file drive_simulator.hpp
/// A simulated drive log (CSV v1) with ground truth: an urban drive in the plane, placed at a
/// geographic origin, seen through the sensor error models. Figures from such drives are
/// simulated, and labelled so.

#include <cstdint>
#include <ostream>

#include "nav/core/local_frame.hpp"
#include "nav/sim/road_drive.hpp"
#include "nav/sim/sensor_models.hpp"
#include "nav/sim/urban_drive.hpp"

#include <functional>
#include <string>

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

/// Writes the drive log, with truth columns, to `out` (an urban drive in the plane).
SimulatedDriveSummary writeSimulatedDrive(const SimulatedDriveConfig& cfg, std::ostream& out);

/// The same for a drive on a real road network (positions through the network's frame).
SimulatedDriveSummary writeRoadDrive(RoadDrive& drive, const maps::RoadNetwork& net,
                                     const SimulatedDriveConfig& cfg, std::ostream& out,
                                     const std::function<void(double)>& progress);

/// Sensor errors of a named scenario: `urban` (the default: bias 0.2 deg/s, body magnetization
/// (4, -6) uT, 2 % odometer scale, GPS 3 m), `paper` (bias sine, a magnet at 300 s, disturbance
/// bursts), `body-effect` (compass gains 1.5 and 0.5), `urban-canyon` (GPS multipath and noise,
/// frequent disturbances), `highway`, `gyro-only` (no compass; a MEMS gyro with a wandering
/// bias and a 1 % scale error). Throws std::invalid_argument for another name.
SimulatedDriveConfig scenario(const std::string& name);

}  // namespace nav::sim
