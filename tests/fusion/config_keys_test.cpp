// The config keys (fusion/config_keys.hpp): walked from the settings structs' own
// declarations, set by path, and the flat matcher keys of before read as the grouped ones.
#include "nav/fusion/config_keys.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "nav/fusion/config_file.hpp"

namespace nav::fusion {
namespace {

TEST(ConfigKeys, GivenTheSettingsStructsWhenWalkedThenEveryKeyIsItsFieldsPathAndUnique) {
  const std::vector<ConfigKey>& keys = configKeys();
  ASSERT_GE(keys.size(), 200u);
  EXPECT_EQ(keys.front().key, "gyro.noise_dps");  // EngineConfig's first group, its first field
  std::vector<std::string> seen;
  EngineConfig cfg;
  for (const ConfigKey& k : keys) {
    for (const std::string& s : seen) ASSERT_NE(s, k.key);
    seen.push_back(k.key);
    // each key reaches a field of its own
    EXPECT_FALSE(std::visit([](auto* p) { return p == nullptr; }, k.field(cfg))) << k.key;
  }
  bool deprecated = false;
  const ConfigKey* beta = findConfigKey("map.match.transition.beta_m", deprecated);
  ASSERT_NE(beta, nullptr);
  EXPECT_FALSE(deprecated);
  EXPECT_EQ(setConfigValue(cfg, *beta, "4.5"), "");
  EXPECT_DOUBLE_EQ(cfg.map.match.transition.beta_m, 4.5);
  EXPECT_EQ(configValue(cfg, *beta), "4.5");
}

TEST(ConfigKeys, GivenAFileWithTheFlatMatcherKeysOfBeforeWhenReadThenTheyAreTheGroupedOnes) {
  const std::string path = ::testing::TempDir() + "flat_match.cfg";
  {
    std::ofstream f(path);
    f << "map.match.beta_m = 3\nmap.match.offroad_sigmas = 0\nmap.match.spike_max_gap_s = 7\n"
         "map.match.ambiguous_second_ratio = 0.25\nmap.match.candidates.max_candidates = 5\n";
  }
  EngineConfig cfg;
  ConfigFileSettings settings;
  std::vector<std::string> warnings;
  readConfigFile(path, cfg, settings, [&](const std::string& w) { warnings.push_back(w); });
  std::remove(path.c_str());
  EXPECT_DOUBLE_EQ(cfg.map.match.transition.beta_m, 3.0);
  EXPECT_DOUBLE_EQ(cfg.map.match.off_road.sigmas, 0.0);
  EXPECT_DOUBLE_EQ(cfg.map.match.spikes.max_gap_s, 7.0);
  EXPECT_DOUBLE_EQ(cfg.map.match.ambiguity.second_ratio, 0.25);
  EXPECT_EQ(cfg.map.match.candidates.max_candidates, 5u);
  ASSERT_EQ(warnings.size(), 4u);  // the four flat keys, each named with its new name
  EXPECT_NE(warnings[0].find("map.match.transition.beta_m"), std::string::npos) << warnings[0];
}

}  // namespace
}  // namespace nav::fusion
