#include "match_config.hpp"

#include <iostream>

#include "nav/fusion/config_file.hpp"

namespace nav::cli {

mapmatch::MatchConfig readMatchConfig(const std::string& path) {
  fusion::EngineConfig cfg;
  fusion::ConfigFileSettings settings;
  fusion::readConfigFile(path, cfg, settings, [](const std::string& message) {
    std::cerr << "navigator: warning: " << message << '\n';
  });
  return cfg.map.match;
}

}  // namespace nav::cli
