#include "nav/fusion/config_keys.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "nav/core/csv_line.hpp"

namespace nav::fusion {
namespace {

/// Walks a settings struct (core/settings.hpp): `f(path, field)` for each number, flag and
/// count, the path its key.
template <class F>
struct SettingsWalker {
  std::string prefix;
  F& f;
  void operator()(const char* name, double& x) { f(prefix + name, ConfigField(&x)); }
  void operator()(const char* name, bool& x) { f(prefix + name, ConfigField(&x)); }
  void operator()(const char* name, int& x) { f(prefix + name, ConfigField(&x)); }
  void operator()(const char* name, std::size_t& x) { f(prefix + name, ConfigField(&x)); }
  template <class Group>
  void operator()(const char* name, Group& group) {
    SettingsWalker<F> inner{prefix + name + ".", f};
    group.visitSettings(inner);
  }
};

template <class F>
void walkSettings(EngineConfig& cfg, F&& f) {
  SettingsWalker<F> w{"", f};
  cfg.visitSettings(w);
}

}  // namespace

ConfigField ConfigKey::field(EngineConfig& cfg) const {
  ConfigField found = static_cast<double*>(nullptr);
  walkSettings(cfg, [&](const std::string& path, ConfigField f) {
    if (path == key) found = f;
  });
  return found;
}

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> k;
    EngineConfig defaults;
    walkSettings(defaults, [&](const std::string& path, ConfigField) { k.push_back({path}); });
    return k;
  }();
  return keys;
}

namespace {

/// The matcher's keys before they were grouped (candidates, emission, transition, ...).
constexpr DeprecatedKey kFlatMatcherKeys[] = {
    {"map.match.offroad_sigmas", "map.match.off_road.sigmas"},
    {"map.match.offroad_min_distance_m", "map.match.off_road.min_distance_m"},
    {"map.match.offroad_switch_penalty", "map.match.off_road.switch_penalty"},
    {"map.match.offroad_max_gap_s", "map.match.off_road.max_gap_s"},
    {"map.match.offroad_per_s", "map.match.off_road.per_s"},
    {"map.match.offroad_break_min_epochs", "map.match.off_road.break_min_epochs"},
    {"map.match.spike_sigmas", "map.match.spikes.sigmas"},
    {"map.match.spike_max_gap_s", "map.match.spikes.max_gap_s"},
    {"map.match.ambiguous_below_confidence", "map.match.ambiguity.below_confidence"},
    {"map.match.ambiguous_second_ratio", "map.match.ambiguity.second_ratio"},
    {"map.match.search_radius_m", "map.match.candidates.search_radius_m"},
    {"map.match.min_search_radius_m", "map.match.candidates.min_search_radius_m"},
    {"map.match.max_candidates", "map.match.candidates.max_candidates"},
    {"map.match.extra_candidate_every_s", "map.match.candidates.extra_candidate_every_s"},
    {"map.match.heading_sd_deg", "map.match.emission.heading_sd_deg"},
    {"map.match.lane_width_m", "map.match.emission.lane_width_m"},
    {"map.match.tunnel_penalty", "map.match.emission.tunnel_penalty"},
    {"map.match.beta_m", "map.match.transition.beta_m"},
    {"map.match.odometer_beta_m", "map.match.transition.odometer_beta_m"},
    {"map.match.beta_per_s", "map.match.transition.beta_per_s"},
    {"map.match.odometer_beta_per_s", "map.match.transition.odometer_beta_per_s"},
    {"map.match.plausible_speed_slack_m", "map.match.transition.plausible_speed_slack_m"},
    {"map.match.route_factor", "map.match.transition.route_factor"},
    {"map.match.route_slack_m", "map.match.transition.route_slack_m"},
    {"map.match.max_speed_mps", "map.match.transition.max_speed_mps"},
    {"map.match.max_settled_per_s", "map.match.transition.max_settled_per_s"},
    {"map.match.backtrack_tolerance_m", "map.match.transition.backtrack_tolerance_m"},
    {"map.match.backtrack_penalty_per_m", "map.match.transition.backtrack_penalty_per_m"},
    {"map.match.standing_odometer_m", "map.match.transition.standing_odometer_m"},
    {"map.match.uturn_penalty", "map.match.transition.uturn_penalty"},
    {"map.match.turn_scale_deg", "map.match.transition.turn_scale_deg"},
};

}  // namespace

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
  static const std::vector<DeprecatedKey> with_matcher = [] {
    std::vector<DeprecatedKey> all = keys;
    for (const DeprecatedKey& k : kFlatMatcherKeys) all.push_back(k);
    return all;
  }();
  return with_matcher;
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
