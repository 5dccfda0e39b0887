#pragma once
/// @file urban_drive.hpp
/// A synthetic urban drive in a local plane: straights, 90-degree turns and stops, with a
/// realistic speed profile. The truth the sensor models and the tests work from.

#include <cstdint>
#include <random>

namespace nav::sim {

/// One instant of the true motion.
struct TruthState {
  double time_s = 0.0;
  double east_m = 0.0;
  double north_m = 0.0;
  double heading_deg = 0.0;  ///< [0, 360), clockwise from true north
  double yaw_rate_dps = 0.0;
  double speed_mps = 0.0;
  double distance_m = 0.0;  ///< driven so far
};

struct UrbanDriveConfig {
  double min_leg_m = 150.0;
  double max_leg_m = 600.0;
  double min_cruise_mps = 8.0;
  double max_cruise_mps = 16.0;
  double turn_speed_mps = 5.0;
  double turn_radius_m = 12.0;
  double accel_mps2 = 1.5;
  double stop_probability = 0.35;  ///< at the end of a leg, instead of a turn
  double turn_after_stop_probability = 0.6;
  double min_stop_s = 5.0;
  double max_stop_s = 20.0;
  double initial_heading_deg = 0.0;
  /// Turns that keep the car near its start (each turn is chosen to head back when far away).
  double home_radius_m = 1500.0;
};

/// Steps the drive in fixed time steps; deterministic for a seed.
class UrbanDrive {
 public:
  UrbanDrive(const UrbanDriveConfig& cfg, std::uint64_t seed);
  /// Advances by dt_s and returns the new truth.
  const TruthState& step(double dt_s);
  const TruthState& state() const { return s_; }
  bool inTunnel() const { return false; }

 private:
  enum class Phase { kLeg, kTurn, kStopped };
  void startLeg();
  void startTurn();
  UrbanDriveConfig cfg_;
  std::mt19937_64 rng_;
  TruthState s_;
  Phase phase_ = Phase::kLeg;
  double leg_left_m_ = 0.0;
  double cruise_mps_ = 0.0;
  double end_speed_mps_ = 0.0;  ///< speed at the end of the leg: turn speed or 0 for a stop
  double turn_left_deg_ = 0.0;
  double turn_sign_ = 1.0;
  double stop_left_s_ = 0.0;
};

}  // namespace nav::sim
