#include "nav/fusion/config_keys.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "nav/core/csv_line.hpp"

namespace nav::fusion {
namespace {
// The key is the field's path itself: the two cannot drift apart.
#define NAV_CONFIG_KEY(path)                                       \
  ConfigKey {                                                      \
#path, [](EngineConfig & c) -> ConfigField { return &c.path; } \
  }
}  // namespace

namespace {
/// Keys of the gyro, the odometer, the vehicle.
std::vector<ConfigKey> sensorKeys() {
  return {
      NAV_CONFIG_KEY(gyro_sign),
      NAV_CONFIG_KEY(gyro.noise_dps),
      NAV_CONFIG_KEY(gyro.heading_walk_dps_sqrt_hz),
      NAV_CONFIG_KEY(gyro.bias_walk_dps_sqrt_s),
      NAV_CONFIG_KEY(gyro.initial_bias_sd_dps),
      NAV_CONFIG_KEY(gyro.bias_rate_walk_dps2_sqrt_s),
      NAV_CONFIG_KEY(gyro.initial_bias_rate_sd_dps2),
      NAV_CONFIG_KEY(gyro.bias_rate_time_constant_s),
      NAV_CONFIG_KEY(gyro.estimate_scale),
      NAV_CONFIG_KEY(gyro.initial_scale_sd),
      NAV_CONFIG_KEY(gyro.scale_walk_sqrt_s),
      NAV_CONFIG_KEY(gyro.max_step_s),
      NAV_CONFIG_KEY(odometer.distance_noise_frac),
      NAV_CONFIG_KEY(odometer.position_walk_m_sqrt_s),
      NAV_CONFIG_KEY(odometer.initial_scale_sd),
      NAV_CONFIG_KEY(odometer.scale_walk_sqrt_s),
      NAV_CONFIG_KEY(vehicle.course_offset_sd_deg),
  };
}

/// Keys of the compass.
std::vector<ConfigKey> compassKeys() {
  return {
      NAV_CONFIG_KEY(compass.noise_frac),
      NAV_CONFIG_KEY(compass.initial_offset_sd_frac),
      NAV_CONFIG_KEY(compass.initial_amp_sd_frac),
      NAV_CONFIG_KEY(compass.gate_chi2),
      NAV_CONFIG_KEY(compass.magnitude_gate_frac),
      NAV_CONFIG_KEY(compass.relearned_offset_sd_sigmas),
      NAV_CONFIG_KEY(compass.drift.offset_walk_frac_sqrt_s),
      NAV_CONFIG_KEY(compass.drift.amp_walk_frac_sqrt_s),
      NAV_CONFIG_KEY(compass.disturbance.window_s),
      NAV_CONFIG_KEY(compass.disturbance.onset_sigmas),
      NAV_CONFIG_KEY(compass.disturbance.end_sigmas),
      NAV_CONFIG_KEY(compass.disturbance.persist_s),
      NAV_CONFIG_KEY(compass.disturbance.shift_time_constant_s),
      NAV_CONFIG_KEY(compass.disturbance.steady_sigmas),
      NAV_CONFIG_KEY(compass.disturbance.end_max_sigma_ratio),
      NAV_CONFIG_KEY(compass.calibration.sectors_required),
      NAV_CONFIG_KEY(compass.calibration.calibrated_offset_sd_frac),
      NAV_CONFIG_KEY(compass.calibration.relearn_min_interval_s),
      NAV_CONFIG_KEY(compass.calibration.recalibrate_after_s),
      NAV_CONFIG_KEY(compass.calibration.max_outlier_fraction),
      NAV_CONFIG_KEY(compass.fit.heading_step_deg),
      NAV_CONFIG_KEY(compass.fit.bias_steps),
      NAV_CONFIG_KEY(compass.fit.outlier_chi2),
      NAV_CONFIG_KEY(compass.fit.rounds),
      NAV_CONFIG_KEY(compass.fit.gauss_newton_iterations),
      NAV_CONFIG_KEY(compass.fit.cauchy_chi2),
      NAV_CONFIG_KEY(compass.learn.keep_turn_deg),
      NAV_CONFIG_KEY(compass.learn.keep_interval_s),
      NAV_CONFIG_KEY(compass.learn.window_s),
      NAV_CONFIG_KEY(compass.learn.fit_interval_s),
      NAV_CONFIG_KEY(compass.learn.straight_fit_interval_s),
      NAV_CONFIG_KEY(compass.learn.fit_sd_inflation),
      NAV_CONFIG_KEY(compass.learn.watch_gate_chi2),
      NAV_CONFIG_KEY(compass.learn.watch_heading_chi2),
      NAV_CONFIG_KEY(compass.fit.block_s),
  };
}

/// Keys of GPS.
std::vector<ConfigKey> gpsKeys() {
  return {
      NAV_CONFIG_KEY(gps.quality.uere_m),
      NAV_CONFIG_KEY(gps.quality.default_sigma_m),
      NAV_CONFIG_KEY(gps.quality.min_sigma_m),
      NAV_CONFIG_KEY(gps.quality.speed_sigma_mps),
      NAV_CONFIG_KEY(gps.error.white_frac),
      NAV_CONFIG_KEY(gps.error.white_correlation_s),
      NAV_CONFIG_KEY(gps.error.bias_frac),
      NAV_CONFIG_KEY(gps.error.dop_white_frac),
      NAV_CONFIG_KEY(gps.error.dop_bias_frac),
      NAV_CONFIG_KEY(gps.error.bias_time_constant_s),
      NAV_CONFIG_KEY(gps.error.bias_level_time_constant_s),
      NAV_CONFIG_KEY(gps.gate_chi2),
      NAV_CONFIG_KEY(gps.reset_after_rejections),
      NAV_CONFIG_KEY(gps.max_age_s),
      NAV_CONFIG_KEY(gps.course.use),
      NAV_CONFIG_KEY(gps.course.min_speed_mps),
      NAV_CONFIG_KEY(gps.course.min_sd_deg),
      NAV_CONFIG_KEY(gps.course.gate_chi2),
      NAV_CONFIG_KEY(gps.course.rejections_to_reset),
      NAV_CONFIG_KEY(gps.speed.use),
      NAV_CONFIG_KEY(gps.speed.min_speed_mps),
      NAV_CONFIG_KEY(gps.speed.gate_chi2),
      NAV_CONFIG_KEY(gps.jump.min_step_m),
      NAV_CONFIG_KEY(gps.jump.max_gap_s),
      NAV_CONFIG_KEY(gps.jump.max_hold_s),
      NAV_CONFIG_KEY(gps.consensus.enabled),
      NAV_CONFIG_KEY(gps.consensus.window_s),
      NAV_CONFIG_KEY(gps.consensus.step_quantile_factor),
      NAV_CONFIG_KEY(gps.consensus.step_chi2),
      NAV_CONFIG_KEY(gps.consensus.min_changes),
      NAV_CONFIG_KEY(gps.consensus.split_fraction),
      NAV_CONFIG_KEY(gps.consensus.switch_margin_s),
      NAV_CONFIG_KEY(gps.consensus.persist_factor),
  };
}

/// Keys of alignment from the GPS motion, standstill, sign checks.
std::vector<ConfigKey> motionKeys() {
  return {
      NAV_CONFIG_KEY(alignment.min_distance_m),
      NAV_CONFIG_KEY(alignment.min_fixes),
      NAV_CONFIG_KEY(alignment.max_heading_sd_deg),
      NAV_CONFIG_KEY(alignment.sd_inflation),
      NAV_CONFIG_KEY(alignment.max_window_s),
      NAV_CONFIG_KEY(alignment.min_scale),
      NAV_CONFIG_KEY(alignment.max_scale),
      NAV_CONFIG_KEY(standstill.max_speed_mps),
      NAV_CONFIG_KEY(standstill.min_stopped_s),
      NAV_CONFIG_KEY(standstill.speed_timeout_s),
      NAV_CONFIG_KEY(standstill.window_s),
      NAV_CONFIG_KEY(standstill.min_window_samples),
      NAV_CONFIG_KEY(standstill.max_spread_sigmas),
      NAV_CONFIG_KEY(standstill.gate_chi2),
      NAV_CONFIG_KEY(standstill.max_bias_jump_dps),
      NAV_CONFIG_KEY(standstill.unchecked_span_s),
      NAV_CONFIG_KEY(sign_check.enabled),
      NAV_CONFIG_KEY(sign_check.min_turn_deg),
      NAV_CONFIG_KEY(sign_check.min_distance_m),
      NAV_CONFIG_KEY(sign_check.min_fixes),
      NAV_CONFIG_KEY(sign_check.min_chi2_ratio),
      NAV_CONFIG_KEY(sign_check.sustained_chi2_ratio),
      NAV_CONFIG_KEY(sign_check.sustained_s),
      NAV_CONFIG_KEY(sign_check.max_window_s),
      NAV_CONFIG_KEY(sign_check.compass_min_turn_deg),
  };
}

/// Keys of time, start, frame and plausibility limits.
std::vector<ConfigKey> clockAndStartKeys() {
  return {
      NAV_CONFIG_KEY(time.max_time_jump_s),
      NAV_CONFIG_KEY(time.max_disorder_s),
      NAV_CONFIG_KEY(time.speed_timeout_s),
      NAV_CONFIG_KEY(time.jump_turn_rate_dps),
      NAV_CONFIG_KEY(time.jump_max_heading_sd_deg),
      NAV_CONFIG_KEY(time.standing_jump_position_sd_m),
      NAV_CONFIG_KEY(start.position_sd_m),
      NAV_CONFIG_KEY(start.heading_sd_deg),
      NAV_CONFIG_KEY(start.warm_position_sd_m),
      NAV_CONFIG_KEY(start.warm_heading_sd_deg),
      NAV_CONFIG_KEY(start.warm_gyro_bias_sd_dps),
      NAV_CONFIG_KEY(start.warm_gyro_scale_sd),
      NAV_CONFIG_KEY(start.warm_odo_scale_sd),
      NAV_CONFIG_KEY(start.warm_compass_offset_sd_frac),
      NAV_CONFIG_KEY(start.warm_compass_amp_sd_frac),
      NAV_CONFIG_KEY(frame.recentre_distance_m),
      NAV_CONFIG_KEY(frame.grid_update_distance_m),
      NAV_CONFIG_KEY(limits.max_yaw_rate_dps),
      NAV_CONFIG_KEY(limits.max_speed_mps),
      NAV_CONFIG_KEY(distance.stuck_min_gps_speed_mps),
      NAV_CONFIG_KEY(distance.stuck_max_sensor_speed_mps),
      NAV_CONFIG_KEY(distance.stuck_confirm_s),
      NAV_CONFIG_KEY(distance.recover_fraction),
      NAV_CONFIG_KEY(distance.gps_speed_timeout_s),
      NAV_CONFIG_KEY(distance.odometer_step_margin_m),
  };
}

/// Keys of the map's feedback.
std::vector<ConfigKey> mapFeedbackKeys() {
  return {
      NAV_CONFIG_KEY(map.epoch_interval_s),
      NAV_CONFIG_KEY(map.lag_epochs),
      NAV_CONFIG_KEY(map.min_confidence),
      NAV_CONFIG_KEY(map.min_speed_mps),
      NAV_CONFIG_KEY(map.min_match_sigma_m),
      NAV_CONFIG_KEY(map.heading_match_sd_deg),
      NAV_CONFIG_KEY(map.gps_quiet_s),
      NAV_CONFIG_KEY(map.compass_recent_s),
      NAV_CONFIG_KEY(map.car_straight_max_turn_deg),
      NAV_CONFIG_KEY(map.road_heading.enabled),
      NAV_CONFIG_KEY(map.road_heading.sd_deg),
      NAV_CONFIG_KEY(map.road_heading.straight_window_m),
      NAV_CONFIG_KEY(map.road_heading.straight_max_turn_deg),
      NAV_CONFIG_KEY(map.road_heading.require_car_straight),
      NAV_CONFIG_KEY(map.road_heading.overconfidence_after),
      NAV_CONFIG_KEY(map.road_heading.overconfidence_max_deg),
      NAV_CONFIG_KEY(map.road_heading.gate_chi2),
      NAV_CONFIG_KEY(map.curve_heading.enabled),
      NAV_CONFIG_KEY(map.curve_heading.min_distance_m),
      NAV_CONFIG_KEY(map.curve_heading.follow_max_deg),
      NAV_CONFIG_KEY(map.curve_heading.tangent_half_window_m),
      NAV_CONFIG_KEY(map.curve_heading.curvature_window_m),
      NAV_CONFIG_KEY(map.curve_heading.path_along_sd_m),
      NAV_CONFIG_KEY(map.curve_heading.moves_position),
      NAV_CONFIG_KEY(map.curve_heading.gate_chi2),
      NAV_CONFIG_KEY(map.across_road.enabled),
      NAV_CONFIG_KEY(map.across_road.sd_m),
      NAV_CONFIG_KEY(map.across_road.lane_offset_m),
      NAV_CONFIG_KEY(map.across_road.max_heading_gap_deg),
      NAV_CONFIG_KEY(map.across_road.heading_gap_sigmas),
      NAV_CONFIG_KEY(map.across_road.gate_chi2),
      NAV_CONFIG_KEY(map.junction_turn.enabled),
      NAV_CONFIG_KEY(map.junction_turn.with_across_road),
      NAV_CONFIG_KEY(map.junction_turn.point_sd_m),
      NAV_CONFIG_KEY(map.junction_turn.match_max_deg),
      NAV_CONFIG_KEY(map.junction_turn.wait_epochs),
      NAV_CONFIG_KEY(map.junction_turn.gate_chi2),
      NAV_CONFIG_KEY(map.junction_turn.detector.min_turn_deg),
      NAV_CONFIG_KEY(map.junction_turn.detector.max_turn_length_m),
      NAV_CONFIG_KEY(map.junction_turn.detector.straight_length_m),
      NAV_CONFIG_KEY(map.junction_turn.detector.straight_max_turn_deg),
      NAV_CONFIG_KEY(map.junction_turn.detector.straight_after_max_turn_deg),
      NAV_CONFIG_KEY(map.junction_turn.detector.arc_min_turn_deg_per_m),
      NAV_CONFIG_KEY(map.junction_turn.detector.sample_spacing_m),
  };
}

/// Keys of the online matcher.
std::vector<ConfigKey> mapMatchKeys() {
  return {
      NAV_CONFIG_KEY(map.match.search_radius_m),
      NAV_CONFIG_KEY(map.match.min_search_radius_m),
      NAV_CONFIG_KEY(map.match.max_candidates),
      NAV_CONFIG_KEY(map.match.extra_candidate_every_s),
      NAV_CONFIG_KEY(map.match.beta_m),
      NAV_CONFIG_KEY(map.match.odometer_beta_m),
      NAV_CONFIG_KEY(map.match.beta_per_s),
      NAV_CONFIG_KEY(map.match.odometer_beta_per_s),
      NAV_CONFIG_KEY(map.match.plausible_speed_slack_m),
      NAV_CONFIG_KEY(map.match.heading_sd_deg),
      NAV_CONFIG_KEY(map.match.lane_width_m),
      NAV_CONFIG_KEY(map.match.tunnel_penalty),
      NAV_CONFIG_KEY(map.match.route_factor),
      NAV_CONFIG_KEY(map.match.route_slack_m),
      NAV_CONFIG_KEY(map.match.max_speed_mps),
      NAV_CONFIG_KEY(map.match.max_settled_per_s),
      NAV_CONFIG_KEY(map.match.backtrack_tolerance_m),
      NAV_CONFIG_KEY(map.match.backtrack_penalty_per_m),
      NAV_CONFIG_KEY(map.match.standing_odometer_m),
      NAV_CONFIG_KEY(map.match.uturn_penalty),
      NAV_CONFIG_KEY(map.match.turn_scale_deg),
      NAV_CONFIG_KEY(map.match.offroad_sigmas),
      NAV_CONFIG_KEY(map.match.offroad_min_distance_m),
      NAV_CONFIG_KEY(map.match.offroad_switch_penalty),
      NAV_CONFIG_KEY(map.match.offroad_max_gap_s),
      NAV_CONFIG_KEY(map.match.offroad_per_s),
      NAV_CONFIG_KEY(map.match.offroad_break_min_epochs),
      NAV_CONFIG_KEY(map.match.spike_sigmas),
      NAV_CONFIG_KEY(map.match.spike_max_gap_s),
      NAV_CONFIG_KEY(map.match.ambiguous_below_confidence),
      NAV_CONFIG_KEY(map.match.ambiguous_second_ratio),
  };
}

void append(std::vector<ConfigKey>& to, const std::vector<ConfigKey>& group) {
  for (const ConfigKey& key : group) to.push_back(key);
}

}  // namespace

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> k;
    append(k, sensorKeys());
    append(k, compassKeys());
    append(k, gpsKeys());
    append(k, motionKeys());
    append(k, clockAndStartKeys());
    append(k, mapFeedbackKeys());
    append(k, mapMatchKeys());
    return k;
  }();
  return keys;
}

const std::vector<DeprecatedKey>& deprecatedConfigKeys() {
  static const std::vector<DeprecatedKey> keys = {
      {"gyro_noise_dps", "gyro.noise_dps"},
      {"gyro_bias_walk_dps_sqrt_s", "gyro.bias_walk_dps_sqrt_s"},
      {"initial_gyro_bias_sd_dps", "gyro.initial_bias_sd_dps"},
      {"estimate_gyro_scale", "gyro.estimate_scale"},
      {"compass_noise_frac", "compass.noise_frac"},
      {"compass_gate_chi2", "compass.gate_chi2"},
      {"magnitude_gate_frac", "compass.magnitude_gate_frac"},
      {"gps_course_min_speed_mps", "gps.course.min_speed_mps"},
      {"distance_noise_frac", "odometer.distance_noise_frac"},
      {"initial_odo_scale_sd", "odometer.initial_scale_sd"},
      {"gps_gate_chi2", "gps.gate_chi2"},
      {"gps_uere_m", "gps.quality.uere_m"},
      {"gps_default_sigma_m", "gps.quality.default_sigma_m"},
      {"stationary_speed_mps", "standstill.max_speed_mps"},
      {"max_time_jump_s", "time.max_time_jump_s"},
      {"map_min_confidence", "map.min_confidence"},
      {"road_heading_sd_deg", "map.road_heading.sd_deg"},
      {"road_lateral_sd_m", "map.across_road.sd_m"},
      {"lane_offset_m", "map.across_road.lane_offset_m"},
      {"road_straight_window_m", "map.road_heading.straight_window_m"},
      {"road_straight_max_turn_deg", "map.road_heading.straight_max_turn_deg"},
      {"map_min_speed_mps", "map.min_speed_mps"},
      {"compass.fit_interval_s", "compass.learn.fit_interval_s"},
      {"compass.fit_sd_inflation", "compass.learn.fit_sd_inflation"},
  };
  return keys;
}

bool isRetiredConfigKey(const std::string& key) {
  static constexpr std::string_view kRetired[] = {
      "compass.uncalibrated_min_turn_deg",
      "compass.uncalibrated_noise_factor",
      "compass.learning_keeps_gyro",
      "compass.teach_gyro_from_sectors",
      "compass.teach_gyro_offset_sd_frac",
      "compass.calibration.consistency_chi2",
      "compass.calibration.check_from_sectors",
      "compass.fit_gate_chi2",
      "compass.fit_trusted_from_sectors",
  };
  for (std::string_view r : kRetired) {
    if (key == r) return true;
  }
  return false;
}

const ConfigKey* findConfigKey(const std::string& name, bool& deprecated) {
  deprecated = false;
  std::string key = name;
  for (const DeprecatedKey& d : deprecatedConfigKeys()) {
    if (name == d.old_key) {
      key = d.key;
      deprecated = true;
    }
  }
  for (const ConfigKey& k : configKeys()) {
    if (key == k.key) return &k;
  }
  return nullptr;
}

namespace {

bool endsWith(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

struct SuffixRange {
  const char* suffix;
  ValueRange range;
};

/// The range of a setting by its unit (the key's suffix), first match wins: no engine setting
/// means anything outside these, and values like 1e300 would make the filter non-finite.
constexpr SuffixRange kRangesByUnit[] = {
    {"_dps_sqrt_hz", {0.0, 10.0}},
    {"_dps_sqrt_s", {0.0, 10.0}},
    {"_dps2_sqrt_s", {0.0, 10.0}},
    {"_dps2", {0.0, 10.0}},
    {"_frac_sqrt_s", {0.0, 100.0}},
    {"_frac", {0.0, 100.0}},
    {"_m_sqrt_s", {0.0, 1e3}},
    {"_sqrt_s", {0.0, 1.0}},
    {"_deg_per_m", {0.0, 360.0}},
    {"_deg", {0.0, 360.0}},
    {"_dps", {0.0, 1000.0}},
    {"_mps", {0.0, 1000.0}},
    {"_m", {0.0, 1e6}},
    {"_s", {0.0, 1e7}},
    {"chi2", {0.0, 1e4}},
    {"sigmas", {0.0, 1e3}},
    {"_sd", {0.0, 1.0}},
    {"_scale", {0.0, 10.0}},
};

}  // namespace

ValueRange configRange(const ConfigKey& key) {
  const std::string_view k = key.key;
  if (k == "gyro_sign") return {-1.0, 1.0};
  if (k == "map.across_road.lane_offset_m") return {-10.0, 10.0};  // < 0: traffic on the left
  if (endsWith(k, "confidence")) return {0.0, 1.0};
  ValueRange r{0.0, 1e6};
  for (const SuffixRange& s : kRangesByUnit) {
    if (endsWith(k, s.suffix)) {
      r = s.range;
      break;
    }
  }
  // A noise of zero would claim a perfect sensor: the filter's innovation could be singular.
  if (k.find("noise") != std::string_view::npos || endsWith(k, "sigma_m")) r.positive = true;
  return r;
}

namespace {

/// "is outside [lo, hi]" for a value out of `r`, empty when inside.
std::string rangeError(double v, const ValueRange& r) {
  if (v >= r.lo && v <= r.hi && (!r.positive || v > 0.0)) return {};
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%.9g is outside %s%g, %g]", v, r.positive ? "(" : "[", r.lo,
                r.hi);
  return buf;
}

struct Setter {
  const std::string& text;
  ValueRange range;
  std::string operator()(double* v) const {
    const auto d = parseFiniteDouble(text);
    if (!d) return "'" + text + "' is not a number";
    if (std::string err = rangeError(*d, range); !err.empty()) return err;
    *v = *d;
    return {};
  }
  std::string operator()(bool* v) const {
    if (text == "1" || text == "true") {
      *v = true;
    } else if (text == "0" || text == "false") {
      *v = false;
    } else {
      return "'" + text + "' is not 0, 1, true or false";
    }
    return {};
  }
  std::string operator()(int* v) const {
    const auto d = parseFiniteDouble(text);
    if (!d || *d != std::floor(*d) || std::abs(*d) > 1e9)
      return "'" + text + "' is not a whole number";
    if (std::string err = rangeError(*d, range); !err.empty()) return err;
    *v = static_cast<int>(*d);
    return {};
  }
  std::string operator()(std::size_t* v) const {
    const auto d = parseFiniteDouble(text);
    if (!d || *d != std::floor(*d) || *d < 0.0 || *d > 1e9) {
      return "'" + text + "' is not a whole number >= 0";
    }
    if (std::string err = rangeError(*d, range); !err.empty()) return err;
    *v = static_cast<std::size_t>(*d);
    return {};
  }
};

struct Printer {
  std::string operator()(double* v) const {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.9g", *v);
    return buf;
  }
  std::string operator()(bool* v) const { return *v ? "true" : "false"; }
  std::string operator()(int* v) const { return std::to_string(*v); }
  std::string operator()(std::size_t* v) const { return std::to_string(*v); }
};
}  // namespace

std::string setConfigValue(EngineConfig& cfg, const ConfigKey& key, const std::string& value) {
  return std::visit(Setter{value, configRange(key)}, key.field(cfg));
}

std::string configValue(EngineConfig& cfg, const ConfigKey& key) {
  return std::visit(Printer{}, key.field(cfg));
}

}  // namespace nav::fusion
