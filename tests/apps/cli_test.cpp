// The navigator program's help, version and exit codes (docs/CLI.md).
#include <gtest/gtest.h>

#include "run_command.hpp"

namespace nav {
namespace {
using test::navigator;
using test::runCommand;
}  // namespace

TEST(Cli, GivenHelpWhenAskedThenEverySubcommandIsListedAndExitIs0) {
  const auto r = runCommand(navigator() + " --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"import", "inspect", "run", "match", "eval", "simulate"}) {
    EXPECT_NE(r.output.find(sub), std::string::npos) << sub;
  }
}

TEST(Cli, GivenEachSubcommandWhenHelpAskedThenExit0WithUsage) {
  for (const char* sub : {"import", "inspect", "run", "match", "eval", "simulate"}) {
    const auto r = runCommand(navigator() + " " + sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find(std::string("navigator ") + sub), std::string::npos) << r.output;
  }
}

TEST(Cli, GivenVersionWhenAskedThenPrintsSemver) {
  const auto r = runCommand(navigator() + " --version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output.rfind("navigator 0.", 0), 0u) << r.output;
}

TEST(Cli, GivenBadUsageWhenRunThenExit2WithAMessage) {
  EXPECT_EQ(runCommand(navigator()).exit_code, 2);
  auto r = runCommand(navigator() + " frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command"), std::string::npos);
  r = runCommand(navigator() + " inspect --no-such-flag x.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--no-such-flag"), std::string::npos);
  r = runCommand(navigator() + " inspect /no/such/file.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/no/such/file.csv"), std::string::npos);
}

TEST(Cli, GivenImportWithoutItsFilesWhenRunThenExit2AndNamesWhatIsMissing) {
  auto r = runCommand(navigator() + " import --out x.gpkg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--osm is required"), std::string::npos) << r.output;
  r = runCommand(navigator() + " import --osm /no/such.osm.pbf --out /tmp/x.gpkg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/no/such.osm.pbf"), std::string::npos) << r.output;
}

}  // namespace nav
