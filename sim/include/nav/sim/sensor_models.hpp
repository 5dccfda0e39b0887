#pragma once
/// @file sensor_models.hpp
/// Error models of the car's sensors, for simulated drives and tests: gyro, compass (the
/// paper's eqs. 15-16 plus disturbances), speed/odometer and GPS. Deterministic for a seed.

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "nav/core/local_frame.hpp"
#include "nav/core/samples.hpp"

namespace nav::sim {

/// Gyro output of eq. 4: (1 + e) * true rate + bias + noise, bias = constant + sine + walk.
struct GyroErrorModel {
  double bias_dps = 0.0;
  double bias_sine_amp_dps = 0.0;
  double bias_sine_period_s = 2400.0;
  double bias_walk_dps_sqrt_s = 0.0;  ///< random walk of the bias
  double scale_error = 0.0;           ///< e of eq. 4
  double noise_dps = 0.05;            ///< white, per sample
};

class GyroSimulator {
 public:
  GyroSimulator(const GyroErrorModel& m, std::uint64_t seed);
  /// Raw yaw rate at time `t_s` for the true rate; `dt_s` is the step since the last call.
  double measure(double t_s, double dt_s, double true_rate_dps);
  /// The bias at the last measure() call.
  double biasDps() const { return bias_now_dps_; }
  const GyroErrorModel& model() const { return m_; }

 private:
  GyroErrorModel m_;
  std::mt19937_64 rng_;
  double walk_dps_ = 0.0;
  double bias_now_dps_ = 0.0;
};

/// A step change of body magnetization at a time (the paper's magnet, Fig. 2).
struct MagnetizationStep {
  double time_s = 0.0;
  double off_x = 0.0;
  double off_y = 0.0;
};

/// Compass of eqs. 15-16: Vx = rx H cos(psi_m) + mx, Vy = ry H sin(psi_m) + my, with
/// psi_m = true heading - declination, noise, and disturbance bursts.
struct CompassErrorModel {
  double horizontal_field_ut = 30.0;  ///< Hi
  double declination_deg = 0.0;       ///< east positive
  double off_x_ut = 0.0;              ///< body magnetization before any step
  double off_y_ut = 0.0;
  std::vector<MagnetizationStep> steps;
  double gain_x = 1.0;  ///< rx (body effect)
  double gain_y = 1.0;  ///< ry
  double noise_ut = 0.3;
  // Disturbance bursts (traffic, buildings, railways): a field added for a while.
  double burst_mean_interval_s = 0.0;  ///< 0: no bursts
  /// Start of the first burst; none: half the mean interval (a quieter start).
  std::optional<double> burst_first_s;
  double burst_min_s = 2.0;
  double burst_max_s = 10.0;
  double burst_min_ut = 5.0;
  double burst_max_ut = 25.0;
  double burst_ramp_s = 0.5;  ///< rise and fall time
};

class CompassSimulator {
 public:
  /// Plans the bursts over [0, duration_s].
  CompassSimulator(const CompassErrorModel& m, double duration_s, std::uint64_t seed);
  /// Raw (mag_x, mag_y) at `t_s` for a true heading.
  CompassSample measure(double t_s, double true_heading_deg);
  /// True when a burst is active at t_s.
  bool disturbed(double t_s) const;
  /// Body magnetization in force at t_s.
  std::pair<double, double> offsetAt(double t_s) const;
  const CompassErrorModel& model() const { return m_; }

 private:
  struct Burst {
    double start_s, length_s, dx_ut, dy_ut;
  };
  CompassErrorModel m_;
  std::vector<Burst> bursts_;
  std::mt19937_64 rng_;
};

/// Speedometer and odometer: true distance * (1 + scale error), odometer quantised to pulses.
struct OdometerErrorModel {
  double scale_error = 0.02;  ///< measured = true * (1 + scale_error)
  double pulse_m = 0.0;       ///< 0: no quantisation
  double speed_noise_mps = 0.02;
};

class OdometerSimulator {
 public:
  OdometerSimulator(const OdometerErrorModel& m, std::uint64_t seed);
  /// Advances by the true distance step; returns the measured speed.
  double measureSpeed(double true_speed_mps);
  /// Adds a true distance step and returns the measured cumulative odometer.
  double advance(double true_distance_m);
  const OdometerErrorModel& model() const { return m_; }

 private:
  OdometerErrorModel m_;
  std::mt19937_64 rng_;
  double measured_m_ = 0.0;
};

/// GPS receiver: noise, occasional multipath outliers, outages.
struct GpsErrorModel {
  double noise_m = 3.0;  ///< 1-sigma per axis
  double outlier_probability = 0.0;
  double outlier_m = 60.0;  ///< size of a multipath jump
  double rate_hz = 1.0;
  double speed_noise_mps = 0.2;
  double hdop = 1.0;
  struct Outage {
    double start_s, end_s;
  };
  std::vector<Outage> outages;
};

class GpsSimulator {
 public:
  GpsSimulator(const GpsErrorModel& m, std::uint64_t seed);
  /// The east/north error to add at a fix, or nullopt when no fix is due or GPS is out.
  /// Call once per simulation step; fixes come at rate_hz.
  struct FixError {
    double east_m, north_m, speed_err_mps;
    bool outlier;
  };
  std::optional<FixError> step(double t_s);
  bool inOutage(double t_s) const;
  const GpsErrorModel& model() const { return m_; }

 private:
  GpsErrorModel m_;
  std::mt19937_64 rng_;
  double next_fix_s_ = 0.0;
};

/// The fix a receiver reports at `time_s` for the true position (`east_m`, `north_m` in
/// `frame`), speed and heading, with the error `e`: position, speed, and the course (from the
/// velocity, so only above 1 m/s).
GpsFix simulatedFix(const LocalFrame& frame, double time_s, const EastNorth& truth,
                    double speed_mps, double heading_deg, const GpsSimulator::FixError& e,
                    double hdop = 1.0);

}  // namespace nav::sim
