#pragma once
/// @file config_keys.hpp
/// Every engine setting a `--config` file can set, keyed by its field's path in
/// EngineConfig (`gyro.noise_dps`, `map.road_heading.straight_window_m`, ...), and the
/// keys of earlier versions, still accepted with a deprecation warning. Each settings struct
/// declares its own keys beside its fields (visitSettings, core/settings.hpp); this file walks
/// them and holds no list of its own.

#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include "nav/fusion/engine_config.hpp"

namespace nav::fusion {

/// A setting's field in a config.
using ConfigField = std::variant<double*, bool*, int*, std::size_t*>;

struct ConfigKey {
  std::string key;  ///< the field's path, e.g. "gyro.noise_dps"
  /// The field in `cfg` (found by walking its settings).
  ConfigField field(EngineConfig& cfg) const;
};

/// Every key, in the order of EngineConfig's fields.
const std::vector<ConfigKey>& configKeys();

struct DeprecatedKey {
  const char* old_key;
  const char* key;
};
/// Keys of earlier versions and the keys they now are.
const std::vector<DeprecatedKey>& deprecatedConfigKeys();
/// Keys of earlier versions whose setting is gone (the compass's learning before the batch
/// learner): read, warned about and ignored, so that an old file still loads.
bool isRetiredConfigKey(const std::string& key);

/// The values a numeric setting may take (`positive`: above lo, not equal).
struct ValueRange {
  double lo = 0.0, hi = 1e6;
  bool positive = false;
};
/// A setting's range, from the unit its key ends with (docs/INTERFACES.md lists the rules).
ValueRange configRange(const ConfigKey& key);

/// Sets `key` to the text `value` in `cfg`. Returns an error message, empty on success.
/// Booleans take 0/1/true/false; integers must be whole and not negative where unsigned;
/// numbers must lie in configRange(key).
std::string setConfigValue(EngineConfig& cfg, const ConfigKey& key, const std::string& value);
/// The value of `key` in `cfg` as text.
std::string configValue(EngineConfig& cfg, const ConfigKey& key);
/// The key named `name` (a current or deprecated key); null if none. `deprecated` tells which.
const ConfigKey* findConfigKey(const std::string& name, bool& deprecated);

}  // namespace nav::fusion
