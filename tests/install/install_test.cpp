// Install and embed: `cmake --install` into a prefix that is then moved; a CMake project
// (find_package(navigator), navigator::navigator), a pkg-config build, the installed program
// and the Python binding all work from the moved prefix alone (install_test.sh).
#include <gtest/gtest.h>

#include "run_command.hpp"

namespace nav::test {

TEST(Install, GivenAnInstallIntoAMovedPrefixWhenProgramsAreBuiltAgainstItThenTheyRunFromItAlone) {
  const CommandResult r = runCommand("bash " NAV_SOURCE_DIR "/tests/install/install_test.sh " +
                                     std::string(NAV_BUILD_DIR) + " " NAV_SOURCE_DIR);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no source or build path in the installed files"), std::string::npos);
  EXPECT_NE(r.output.find("/moved/share/navigator/magnetic"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pkg-config: 0.1.0, libnavigator 0.1.0 (ABI 1)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("after 60 s: 48.100000,11.508"), std::string::npos) << r.output;
  // the README's pkg-config recipe, copied literally, builds a program that starts (issue 25)
  EXPECT_NE(r.output.find("README recipe: builds and runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("python: libnavigator 0.1.0 from"), std::string::npos) << r.output;
}

}  // namespace nav::test
