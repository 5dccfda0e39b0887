#include "nav/sim/drive_simulator.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "nav/core/angles.hpp"
#include "nav/core/drive_log.hpp"

namespace nav::sim {

namespace {

/// The columns a simulated drive log has: every sensor the configuration writes, the truth.
std::vector<DriveColumn> driveColumns(const SimulatedDriveConfig& cfg) {
  std::vector<DriveColumn> cols;
  for (std::size_t i = 0; i < kDriveColumnCount; ++i) {
    const auto c = static_cast<DriveColumn>(i);
    const bool compass_col = c == DriveColumn::kMagX || c == DriveColumn::kMagY;
    const bool gps_col = c == DriveColumn::kGpsLat || c == DriveColumn::kGpsLon ||
                         c == DriveColumn::kGpsHdop || c == DriveColumn::kGpsSpeed ||
                         c == DriveColumn::kGpsCourse;
    const bool unused =
        c == DriveColumn::kReverse || c == DriveColumn::kGpsAcc || c == DriveColumn::kGpsAlt;
    if (unused || (compass_col && !cfg.write_compass) || (gps_col && !cfg.write_gps)) continue;
    cols.push_back(c);
  }
  return cols;
}

/// What the world sees of the simulated car, which drives in the frame's plane: its true heading
/// (the grid heading turned by the plane's convergence) and its speed over the ellipsoid.
struct TrueMotion {
  double heading_deg = 0.0;
  double speed_mps = 0.0;
};

TrueMotion trueMotion(const TruthState& s, const LocalFrame& frame) {
  const GridDistortion g = frame.distortionAt({s.east_m, s.north_m});
  return {wrap360Deg(s.heading_deg + radToDeg(g.convergence_rad)), s.speed_mps / g.scale};
}

/// A GPS fix's columns: position with its error, HDOP, speed and (moving) course.
void setGpsColumns(const TruthState& s, const TrueMotion& m, const GpsSimulator::FixError& e,
                   const LocalFrame& frame, const GpsErrorModel& gps, DriveLogRow& row) {
  const LatLon fix = frame.reverse({s.east_m + e.east_m, s.north_m + e.north_m});
  row.set(DriveColumn::kGpsLat, fix.lat_deg);
  row.set(DriveColumn::kGpsLon, fix.lon_deg);
  row.set(DriveColumn::kGpsHdop, gps.hdop);
  row.set(DriveColumn::kGpsSpeed, std::max(0.0, m.speed_mps + e.speed_err_mps));
  if (m.speed_mps > 1.0) {
    // The course errs as the velocity's across-track error does.
    const double course_noise = radToDeg(std::atan2(gps.speed_noise_mps, m.speed_mps));
    const double unit_err = e.speed_err_mps / std::max(gps.speed_noise_mps, 1e-9);
    row.set(DriveColumn::kGpsCourse, wrap360Deg(m.heading_deg + course_noise * unit_err));
  }
}

/// The simulated sensors of one drive, each with its own random stream.
struct Sensors {
  explicit Sensors(const SimulatedDriveConfig& cfg)
      : gyro(cfg.gyro, cfg.seed + 1),
        compass(cfg.compass, cfg.duration_s, cfg.seed + 2),
        odo(cfg.odometer, cfg.seed + 3),
        gps(cfg.gps, cfg.seed + 4) {}
  GyroSimulator gyro;
  CompassSimulator compass;
  OdometerSimulator odo;
  GpsSimulator gps;
};

template <typename Drive>
SimulatedDriveSummary writeDrive(Drive& drive, const LocalFrame& frame,
                                 const SimulatedDriveConfig& cfg, std::ostream& out,
                                 const std::function<void(double)>& progress) {
  Sensors sensors(cfg);
  out << "# simulated drive (navigator sim, seed " << cfg.seed << ")\n";
  DriveLogWriter w(out, driveColumns(cfg), DriveLogWriter::Precision::kCompact);
  SimulatedDriveSummary sum;
  const double dt = 1.0 / cfg.rate_hz;
  const auto n = static_cast<std::size_t>(std::llround(cfg.duration_s * cfg.rate_hz));
  DriveLogRow row;
  for (std::size_t i = 0; i < n; ++i) {
    const TruthState& s = drive.step(dt);
    const TrueMotion m = trueMotion(s, frame);
    row.clearAll();
    row.set(DriveColumn::kTime, s.time_s);
    row.set(DriveColumn::kYawRate, sensors.gyro.measure(s.time_s, dt, s.yaw_rate_dps));
    if (cfg.write_compass) {
      const CompassSample c = sensors.compass.measure(s.time_s, m.heading_deg);
      row.set(DriveColumn::kMagX, c.mag_x);
      row.set(DriveColumn::kMagY, c.mag_y);
    }
    row.set(DriveColumn::kSpeed, sensors.odo.measureSpeed(m.speed_mps));
    row.set(DriveColumn::kOdometer, sensors.odo.advance(m.speed_mps * dt));
    const LatLon truth = frame.reverse({s.east_m, s.north_m});
    row.set(DriveColumn::kTrueLat, truth.lat_deg);
    row.set(DriveColumn::kTrueLon, truth.lon_deg);
    row.set(DriveColumn::kTrueHeading, m.heading_deg);
    if (cfg.write_gps) {
      auto e = sensors.gps.step(s.time_s);
      if (drive.inTunnel()) e.reset();  // no sky in a tunnel
      if (e) {
        setGpsColumns(s, m, *e, frame, cfg.gps, row);
        ++sum.gps_fixes;
        if (e->outlier) ++sum.gps_outliers;
      }
    }
    w.write(row);
    ++sum.rows;
    if (progress && (i & 1023) == 0) progress(static_cast<double>(i) / static_cast<double>(n));
  }
  sum.distance_m = drive.state().distance_m;
  return sum;
}

}  // namespace

SimulatedDriveSummary writeSimulatedDrive(const SimulatedDriveConfig& cfg, std::ostream& out) {
  const LocalFrame frame(cfg.origin);
  UrbanDrive drive(cfg.drive, cfg.seed);
  return writeDrive(drive, frame, cfg, out, {});
}

SimulatedDriveSummary writeRoadDrive(RoadDrive& drive, const maps::RoadNetwork& net,
                                     const SimulatedDriveConfig& cfg, std::ostream& out,
                                     const std::function<void(double)>& progress) {
  return writeDrive(drive, net.frame(), cfg, out, progress);
}

SimulatedDriveConfig scenario(const std::string& name) {
  SimulatedDriveConfig c;
  c.gyro.bias_dps = 0.2;
  c.gyro.noise_dps = 0.05;
  c.compass.noise_ut = 0.3;
  c.compass.off_x_ut = 4.0;
  c.compass.off_y_ut = -6.0;
  c.odometer.scale_error = 0.02;
  c.odometer.pulse_m = 0.4;
  c.gps.noise_m = 3.0;
  if (name == "paper") {
    c.gyro.bias_dps = 0.3;
    c.gyro.bias_sine_amp_dps = 0.1;
    c.compass.steps = {{300.0, 9.0, -2.0}};
    c.compass.burst_mean_interval_s = 60.0;
  } else if (name == "body-effect") {
    c.compass.gain_x = 1.5;
    c.compass.gain_y = 0.5;
  } else if (name == "urban-canyon") {
    c.gps.noise_m = 8.0;
    c.gps.hdop = 2.5;
    c.gps.outlier_probability = 0.05;
    c.gps.outlier_m = 60.0;
    c.compass.burst_mean_interval_s = 45.0;
  } else if (name == "gyro-only") {
    // Dead reckoning as most cars fit it: no compass, a cheap MEMS gyro whose bias wanders
    // with temperature, a gyro scale error.
    c.write_compass = false;
    c.gyro.bias_dps = 0.5;
    c.gyro.bias_sine_amp_dps = 0.15;
    c.gyro.bias_sine_period_s = 1500.0;
    c.gyro.bias_walk_dps_sqrt_s = 0.002;
    c.gyro.scale_error = 0.01;
    c.gyro.noise_dps = 0.1;
  } else if (name != "highway" && name != "ramps" && name != "urban" && !name.empty()) {
    throw std::invalid_argument(
        "unknown scenario '" + name +
        "' (urban, paper, body-effect, urban-canyon, highway, ramps, gyro-only)");
  }
  return c;
}

}  // namespace nav::sim
