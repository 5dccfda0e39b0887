#pragma once
/// @file engine_config.hpp
/// Every setting of the engine, grouped by what it tunes; each group is defined beside its
/// algorithm and documented there. The defaults are the groups' own: nothing is overridden
/// here. `navigator run --config FILE` sets any of them by its path (docs/HEADING_FILTER.md).

#include "nav/core/plausibility.hpp"
#include "nav/core/settings.hpp"
#include "nav/fusion/compass_aid.hpp"
#include "nav/fusion/distance_check.hpp"
#include "nav/fusion/gps_aid.hpp"
#include "nav/fusion/heading_alignment.hpp"
#include "nav/fusion/map_aid.hpp"
#include "nav/fusion/process_model.hpp"
#include "nav/fusion/sign_check.hpp"
#include "nav/fusion/standstill.hpp"

namespace nav::fusion {

/// The engine's clock and what it does when the clock jumps.
struct TimeConfig {
  /// A longer gap between gyro samples is a time jump: nothing is integrated over it, the
  /// heading and position widen by what the car could have done in it, the timers restart.
  double max_time_jump_s = 5.0;
  /// Small disorder tolerated between sensors: a gyro sample up to this much older than the
  /// newest is skipped (counted out of order); further back the clock jumped. A compass or
  /// speed sample older than the newest gyro by more than this is stale: skipped.
  double max_disorder_s = 0.5;
  double speed_timeout_s = 1.0;      ///< a speed older than this is not integrated
  double jump_turn_rate_dps = 10.0;  ///< heading widening per second of a jump while moving
  double jump_max_heading_sd_deg = 90.0;
  double standing_jump_position_sd_m = 1.0;  ///< position widening of a jump at a standstill
  /// TRACK.csv's `source` says `gps` (or `map`) only this long after a fix (or a map
  /// correction) moved the position; later rows are dead reckoning (`dr`).
  double correction_fresh_s = 2.5;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, max_time_jump_s);
    NAV_SETTING(v, max_disorder_s);
    NAV_SETTING(v, speed_timeout_s);
    NAV_SETTING(v, jump_turn_rate_dps);
    NAV_SETTING(v, jump_max_heading_sd_deg);
    NAV_SETTING(v, standing_jump_position_sd_m);
    NAV_SETTING(v, correction_fresh_s);
  }
};

/// The uncertainty of the starts the engine is given.
struct StartConfig {
  double position_sd_m = 10.0;  ///< a given start position (--start)
  double heading_sd_deg = 5.0;  ///< a given start heading
  /// A warm start from the state file: a car that may have been moved a little overnight.
  double warm_position_sd_m = 5.0;
  double warm_heading_sd_deg = 3.0;
  double warm_gyro_bias_sd_dps = 0.05;
  double warm_gyro_scale_sd = 0.005;
  double warm_odo_scale_sd = 0.005;
  double warm_compass_offset_sd_frac = 0.03;  ///< of the field amplitude
  double warm_compass_amp_sd_frac = 0.02;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, position_sd_m);
    NAV_SETTING(v, heading_sd_deg);
    NAV_SETTING(v, warm_position_sd_m);
    NAV_SETTING(v, warm_heading_sd_deg);
    NAV_SETTING(v, warm_gyro_bias_sd_dps);
    NAV_SETTING(v, warm_gyro_scale_sd);
    NAV_SETTING(v, warm_odo_scale_sd);
    NAV_SETTING(v, warm_compass_offset_sd_frac);
    NAV_SETTING(v, warm_compass_amp_sd_frac);
  }
};

/// The local frame positions are kept in (without a map; with one, the map's frame).
struct FrameConfig {
  /// Without a map the frame is re-centred on the car when it is this far from its origin (the
  /// heading carried over through the convergence, exactly), keeping the positions small.
  double recentre_distance_m = 5000.0;
  /// The plane's convergence and scale at the car are looked up again after this distance
  /// (they change by 0.002 deg and 1e-5 per 250 m even 500 km from the origin).
  double grid_update_distance_m = 250.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, recentre_distance_m);
    NAV_SETTING(v, grid_update_distance_m);
  }
};

struct EngineConfig {
  GyroConfig gyro;
  OdometerConfig odometer;
  VehicleConfig vehicle;
  CompassConfig compass;
  GpsConfig gps;
  AlignmentConfig alignment;
  StandstillConfig standstill;
  SignCheckConfig sign_check;
  TimeConfig time;
  StartConfig start;
  FrameConfig frame;
  PlausibilityLimits limits;
  DistanceCheckConfig distance;  ///< a stuck speed sensor, an odometer that jumps
  MapAidConfig map;              ///< with a map: matching and feedback
  double gyro_sign = 1.0;        ///< -1 flips a gyro that is positive turning left
  double declination_deg = 0.0;  ///< true = magnetic + declination (the paper's variance)

  /// The filter's process model from the groups above.
  ProcessConfig process() const { return {gyro, odometer, vehicle, gps.error, compass.drift}; }

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, gyro);
    NAV_SETTING(v, odometer);
    NAV_SETTING(v, vehicle);
    NAV_SETTING(v, compass);
    NAV_SETTING(v, gps);
    NAV_SETTING(v, alignment);
    NAV_SETTING(v, standstill);
    NAV_SETTING(v, sign_check);
    NAV_SETTING(v, time);
    NAV_SETTING(v, start);
    NAV_SETTING(v, frame);
    NAV_SETTING(v, limits);
    NAV_SETTING(v, distance);
    NAV_SETTING(v, map);
    NAV_SETTING(v, gyro_sign);
  }
};

}  // namespace nav::fusion
