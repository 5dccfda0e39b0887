// Checks on the source tree itself, run with the suite: every engine setting has its
// configuration key, and the code stays within its complexity budget (issue 11).
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"

namespace nav {
namespace {
using test::runCommand;

std::string script(const std::string& name) {
  return "python3 " + std::string(NAV_SOURCE_DIR) + "/scripts/" + name + " " + NAV_SOURCE_DIR;
}
}  // namespace

TEST(ProjectChecks, GivenTheEngineConfigWhenItsStructsAreReadThenEachDeclaresAKeyForEveryField) {
  // Each settings struct names its every field in its visitSettings (core/settings.hpp).
  const auto r = runCommand(script("check_config_keys.py"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::size_t at = r.output.find(" keys, declared beside their fields; 0 problems");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_GE(std::stoi(r.output.substr(r.output.rfind('\n', at) + 1)), 200) << r.output;
}

TEST(ProjectChecks, GivenTheProductsCodeWhenMeasuredWithPmccabeThenWithinTheComplexityBudget) {
  // At most three functions of 61-80 lines and none longer; at most three of cyclomatic
  // complexity 16-25 and none higher (scripts/complexity.py; every file must be measured).
  const auto r = runCommand(script("complexity.py"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("functions measured: "), std::string::npos) << r.output;
}

}  // namespace nav
