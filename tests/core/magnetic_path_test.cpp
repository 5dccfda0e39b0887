// Where the World Magnetic Model is found: no source path built in; the environment's
// NAVIGATOR_MAGNETIC_PATH, then GeographicLib's GEOGRAPHICLIB_MAGNETIC_PATH, then beside the
// program (the build tree's share/navigator/magnetic here, the prefix's when installed).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

#include "nav/core/input_error.hpp"
#include "nav/core/magnetic_declination.hpp"

namespace nav {
namespace {

namespace fs = std::filesystem;

class MagneticPath : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("NAVIGATOR_MAGNETIC_PATH");
    ::unsetenv("GEOGRAPHICLIB_MAGNETIC_PATH");
  }
  void TearDown() override { SetUp(); }
};

TEST_F(MagneticPath, GivenNoVariableWhenLookedUpThenTheModelsBesideTheProgramAreUsed) {
  const std::string dir = defaultMagneticDir();
  EXPECT_TRUE(fs::exists(fs::path(dir) / "wmm2025.wmm")) << dir;
  EXPECT_NE(dir.find("share/navigator/magnetic"), std::string::npos) << dir;
  EXPECT_EQ(dir.find(NAV_SOURCE_DIR "/data"), std::string::npos) << "the source tree: " << dir;
  EXPECT_NEAR(worldMagneticDeclination(37.721, -122.472, 2026.9).declination_deg, 12.8, 0.2);
}

TEST_F(MagneticPath, GivenGeographicLibsVariableWhenItHoldsTheModelsThenItIsUsed) {
  const std::string beside = defaultMagneticDir();
  const fs::path copy = fs::path(::testing::TempDir()) / "geographiclib_magnetic";
  fs::create_directories(copy);
  for (const char* f : {"wmm2025.wmm", "wmm2025.wmm.cof"}) {
    fs::copy_file(fs::path(beside) / f, copy / f, fs::copy_options::overwrite_existing);
  }
  ::setenv("GEOGRAPHICLIB_MAGNETIC_PATH", copy.c_str(), 1);
  EXPECT_EQ(defaultMagneticDir(), copy.string());
  // One that does not hold them is passed over.
  ::setenv("GEOGRAPHICLIB_MAGNETIC_PATH", "/nonexistent", 1);
  EXPECT_EQ(defaultMagneticDir(), beside);
}

TEST_F(MagneticPath, GivenNavigatorsVariableWhenItIsWrongThenTheErrorNamesItAndNothingElseIsTried) {
  ::setenv("NAVIGATOR_MAGNETIC_PATH", "/nonexistent/magnetic", 1);
  EXPECT_EQ(defaultMagneticDir(), "/nonexistent/magnetic");
  try {
    worldMagneticDeclination(48.0, 11.0, 2026.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/magnetic"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nav
