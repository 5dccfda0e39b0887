#include "nav/fusion/config_file.hpp"

#include <vector>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/key_value_file.hpp"
#include "nav/fusion/config_keys.hpp"

namespace nav::fusion {
namespace {

/// One axis of "x,-y": the source axis and its sign; false if not x or y.
bool parseAxis(std::string p, int& src, double& sign) {
  p = trimSpaces(p);
  sign = 1.0;
  if (!p.empty() && (p[0] == '-' || p[0] == '+')) {
    sign = p[0] == '-' ? -1.0 : 1.0;
    p.erase(0, 1);
  }
  if (p == "x") {
    src = 0;
  } else if (p == "y") {
    src = 1;
  } else {
    return false;
  }
  return true;
}

/// A line whose key is one of EngineConfig's (or a retired or deprecated name of one).
void applyEngineSetting(const KeyValueEntry& e, const std::string& path, EngineConfig& cfg,
                        const std::function<void(const std::string&)>& warn) {
  const std::string where = path + ":" + std::to_string(e.line) + ": '" + e.key + "'";
  if (isRetiredConfigKey(e.key)) {
    if (warn) warn(where + " is no longer used; ignored");
    return;
  }
  bool deprecated = false;
  const ConfigKey* k = findConfigKey(e.key, deprecated);
  if (!k) throw InputError(path, e.line, "unknown setting '" + e.key + "'");
  if (deprecated && warn) warn(where + " is deprecated; its name is now '" + k->key + "'");
  const std::string err = setConfigValue(cfg, *k, e.value);
  if (!err.empty()) throw InputError(path, e.line, std::string(k->key) + ": " + err);
}

/// One `key = value` line.
void applyLine(const KeyValueEntry& e, const std::string& path, EngineConfig& cfg,
               ConfigFileSettings& s, const std::function<void(const std::string&)>& warn) {
  const std::string& key = e.key;
  const std::string& val = e.value;
  if (key == "compass_axes") {
    auto ax = parseCompassAxes(val);
    if (!ax) throw InputError(path, e.line, "compass_axes: '" + val + "' is not like x,-y");
    s.compass_axes = *ax;
  } else if (key == "date") {
    s.date = val;
  } else if (key == "declination_deg") {
    auto d = parseFiniteDouble(val);
    if (!d) throw InputError(path, e.line, "declination_deg: '" + val + "' is not a number");
    s.declination_deg = d;
  } else if (key == "gyro_sign") {
    if (val == "1" || val == "+1") {
      cfg.gyro_sign = 1.0;
    } else if (val == "-1") {
      cfg.gyro_sign = -1.0;
    } else {
      throw InputError(path, e.line, "gyro sign must be 1 or -1, not '" + val + "'");
    }
  } else {
    applyEngineSetting(e, path, cfg, warn);
  }
}

}  // namespace

std::optional<CompassAxes> parseCompassAxes(const std::string& text) {
  std::vector<std::string> parts;
  splitCsvLine(text, parts);
  if (parts.size() != 2) return std::nullopt;
  CompassAxes a;
  if (!parseAxis(parts[0], a.forward_src, a.forward_sign) ||
      !parseAxis(parts[1], a.left_src, a.left_sign) || a.forward_src == a.left_src) {
    return std::nullopt;
  }
  return a;
}

CompassSample onCarAxes(const CompassSample& c, const CompassAxes& a) {
  const double src[2] = {c.mag_x, c.mag_y};
  return {c.time_s, a.forward_sign * src[a.forward_src], a.left_sign * src[a.left_src]};
}

void readConfigFile(const std::string& path, EngineConfig& cfg, ConfigFileSettings& settings,
                    const std::function<void(const std::string&)>& warn) {
  for (const KeyValueEntry& e : readKeyValueFile(path).entries)
    applyLine(e, path, cfg, settings, warn);
}

}  // namespace nav::fusion
