#pragma once
/// @file config_file.hpp
/// The `--config` file (docs/INTERFACES.md): `key = value` lines setting the engine's filter
/// settings (config_keys.hpp) and the sensor conventions of the car. `navigator run` and the
/// C ABI (`nav_engine_create`) read the same files with this one reader.

#include <functional>
#include <optional>
#include <string>

#include "nav/core/samples.hpp"
#include "nav/fusion/engine_config.hpp"

namespace nav::fusion {

/// How the file's compass axes map onto the car's forward and left axes.
struct CompassAxes {
  int forward_src = 0;  ///< 0: file x, 1: file y
  double forward_sign = 1.0;
  int left_src = 1;
  double left_sign = 1.0;
};
/// Parses "x,-y" style text; nullopt if invalid.
std::optional<CompassAxes> parseCompassAxes(const std::string& text);
/// A reading of the file's axes on the car's forward and left axes.
CompassSample onCarAxes(const CompassSample& c, const CompassAxes& a);

/// The settings of a config file that are not EngineConfig fields.
struct ConfigFileSettings {
  std::optional<CompassAxes> compass_axes;  ///< `compass_axes`
  std::optional<std::string> date;          ///< `date`, YYYY-MM-DD (checked by the user)
  std::optional<double> declination_deg;    ///< `declination_deg`
};

/// Reads `path` (`-`: standard input): engine settings into `cfg` (`gyro_sign` too), the others
/// into `settings`. A deprecated key is accepted and `warn` told (message without a prefix).
/// Throws InputError naming the file and the line for an unknown key or a bad value.
void readConfigFile(const std::string& path, EngineConfig& cfg, ConfigFileSettings& settings,
                    const std::function<void(const std::string&)>& warn);

}  // namespace nav::fusion
