// Issue 25: errors that point at the real mistake, and scores that never call nothing
// perfect. Each case as a new user meets it, through the command line.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

bool says(const CommandResult& r, const std::string& text) {
  return r.output.find(text) != std::string::npos;
}

TEST(Mistakes, GivenAGpxOrNmeaTraceWhenRunAsADriveLogThenTheErrorSaysWhatItIsAndWhatReadsIt) {
  TempDir dir;
  const auto gpx = runCommand(navigator() + " run --drive " + dataPath("kubicka/00000000.gpx") +
                              " --out " + dir.file("t.csv"));
  EXPECT_EQ(gpx.exit_code, 2);
  EXPECT_TRUE(says(gpx, "00000000.gpx:1: this is a GPX (XML) trace, not a drive log"))
      << gpx.output;
  EXPECT_TRUE(says(gpx, "navigator match --gps")) << gpx.output;
  EXPECT_FALSE(says(gpx, "quot")) << gpx.output;  // no talk of CSV quoting
  const auto nmea = runCommand(navigator() + " run --drive " + dataPath("kubicka/00000000.nmea") +
                               " --out " + dir.file("t.csv"));
  EXPECT_EQ(nmea.exit_code, 2);
  EXPECT_TRUE(says(nmea, "this is an NMEA log, not a drive log")) << nmea.output;
}

TEST(Mistakes, GivenASemicolonSeparatedLogWhenRunThenTheErrorNamesTheSeparator) {
  TempDir dir;
  const std::string log = dir.write("semi.csv", "time_s;yaw_rate_dps;speed_mps\n0,0;1,5;10\n");
  const auto r = runCommand(navigator() + " run --drive " + log + " --out " + dir.file("t.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(says(r,
                   "semi.csv:1: the header has no time_s column: its cells are separated by "
                   "';', a drive log's by ','"))
      << r.output;
}

TEST(Mistakes, GivenAStrayArgumentOrAValueToASwitchWhenRunThenExit2NamingIt) {
  TempDir dir;
  const std::string base =
      navigator() + " run --drive " + dataPath("rav4_i280.csv") + " --out " + dir.file("t.csv");
  const auto stray = runCommand(base + " banana");
  EXPECT_EQ(stray.exit_code, 2);
  EXPECT_TRUE(says(stray, "navigator run: unexpected argument 'banana'")) << stray.output;
  const auto robust = runCommand(base + " --smooth robust");
  EXPECT_EQ(robust.exit_code, 2);
  EXPECT_TRUE(says(robust, "unexpected argument 'robust' (--smooth takes no value)"))
      << robust.output;
  // one prefix, not "navigator: navigator run:"
  const auto missing = runCommand(navigator() + " run --out " + dir.file("t.csv"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(says(missing, "navigator run: --drive is required")) << missing.output;
  EXPECT_FALSE(says(missing, "navigator: navigator")) << missing.output;
  // a command that takes one file still refuses a second
  const auto two = runCommand(navigator() + " inspect " + dataPath("rav4_i280.csv") + " extra");
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_TRUE(says(two, "unexpected argument 'extra'")) << two.output;
}

TEST(Mistakes, GivenATraceTheMapDoesNotCoverWhenMatchedThenExit2AsRunSays) {
  TempDir dir;
  const std::string map = dir.file("m.gpkg"), sample = dir.file("s.csv");
  ASSERT_TRUE(monacoMapAndSample(map, sample));
  const auto r = runCommand(navigator() + " match --map " + map + " --gps " +
                            dataPath("kubicka/00000000.gpx") + " --route-out " + dir.file("r.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(says(r, "this map does not cover the trace")) << r.output;
  EXPECT_FALSE(says(r, "nothing matched")) << r.output;
}

TEST(Mistakes, GivenOneMatchedPieceWhenSummarisedThenOnePieceNotOnePieces) {
  TempDir dir;
  const std::string map = dir.file("k.gpkg");
  ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " +
                       dataPath("kubicka/derived_00000000.osm.pbf") + " --out " + map)
                .exit_code,
            0);
  const auto r = runCommand(navigator() + " match --quiet --map " + map + " --gps " +
                            dataPath("kubicka/00000000.gpx") + " --route-out " + dir.file("r.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(says(r, "in 1 piece (0 breaks")) << r.output;
}

TEST(Mistakes, GivenTheUsageLinesWhenPrintedThenTheyListEveryOptionAndScenario) {
  EXPECT_TRUE(
      says(runCommand(navigator() + " inspect --help"), "inspect FILE [--gap-s S] [--json]"));
  const auto sim = runCommand(navigator() + " simulate --help");
  EXPECT_TRUE(says(sim, "ramps")) << sim.output;
  EXPECT_TRUE(says(sim, "gyro-only")) << sim.output;
}

}  // namespace
}  // namespace nav::test
