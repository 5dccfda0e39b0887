// Pipes everywhere: `-` for standard input and output, FIFOs and /dev/stdin as inputs, each read
// once (a format sniff does not reopen the file), and the summary kept off a streamed output.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"

namespace nav::test {
namespace {

const std::string kRav4 = dataPath("rav4_i280.csv");
const std::string kKubickaGpx = dataPath("kubicka/00000000.gpx");

class Streams : public ::testing::Test {
 protected:
  TempDir dir_;
  std::string nav_ = navigator();
};

TEST_F(Streams, GivenTheRav4LogOnStandardInputWhenRunWithOutDashThenTheTrackIsTheFileRunsTrack) {
  // GIVEN the reference track of a run from the file
  ASSERT_EQ(
      runCommand(nav_ + " run --drive " + kRav4 + " --out " + dir_.file("file.csv")).exit_code, 0);
  // WHEN the same log comes through a pipe and the track goes to standard output
  const CommandResult r =
      runCommand("(gzip -c " + kRav4 + " | " + nav_ + " run --drive - --out - > " +
                 dir_.file("piped.csv") + " 2> " + dir_.file("summary.txt") + ")");
  ASSERT_EQ(r.exit_code, 0) << r.output << readFile(dir_.file("summary.txt"));
  // THEN the tracks are the same bytes and the summary went to standard error
  const std::string piped = readFile(dir_.file("piped.csv"));
  EXPECT_GT(piped.size(), 100000u);
  EXPECT_EQ(piped, readFile(dir_.file("file.csv")));
  EXPECT_NE(readFile(dir_.file("summary.txt")).find("track rows: 6256"), std::string::npos);
}

TEST_F(Streams, GivenAFifoAsTheDriveLogWhenRunThenItIsReadOnceAndTheTrackIsComplete) {
  const std::string fifo = dir_.file("drive.fifo");
  ASSERT_EQ(runCommand("mkfifo " + fifo).exit_code, 0);
  const CommandResult r =
      runCommand("(cat " + kRav4 + " > " + fifo + " & " + nav_ + " run --drive " + fifo +
                 " --out " + dir_.file("t.csv") + "; wait)");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("track rows: 6256"), std::string::npos) << r.output;
}

TEST_F(Streams, GivenAGpxTraceOnStandardInputWhenMatchedThenTheRouteIsTheFilesRoute) {
  const std::string map = dir_.file("k.gpkg");
  ASSERT_EQ(runCommand(nav_ + " import --quiet --osm " +
                       dataPath("kubicka/derived_00000000.osm.pbf") + " --out " + map)
                .exit_code,
            0);
  ASSERT_EQ(runCommand(nav_ + " match --map " + map + " --gps " + kKubickaGpx + " --route-out " +
                       dir_.file("file_route.csv"))
                .exit_code,
            0);
  // /dev/stdin: the format sniff reads the first line and gives it back, no reopen
  const CommandResult r =
      runCommand("(cat " + kKubickaGpx + " | " + nav_ + " match --map " + map +
                 " --gps /dev/stdin --route-out - > " + dir_.file("piped_route.csv") + ")");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string route = readFile(dir_.file("piped_route.csv"));
  EXPECT_EQ(route.rfind("osm_node_id,piece\n", 0), 0u) << "summary mixed into the route";
  EXPECT_EQ(route, readFile(dir_.file("file_route.csv")));
  EXPECT_NE(r.output.find("matched 1500 of 1500 fixes"), std::string::npos) << r.output;
}

TEST_F(Streams, GivenACompressedDriveLogOnStandardInputWhenInspectedThenItIsSummarised) {
  const CommandResult r = runCommand("(gzip -c " + kRav4 + " | " + nav_ + " inspect -)");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rows: 13516"), std::string::npos) << r.output;
}

TEST_F(Streams, GivenABrokenLogOnStandardInputWhenRunThenExit2NamesDashAndTheLine) {
  const CommandResult r = runCommand("(printf 'time_s,yaw_rate_dps\\n0,1\\n1,x\\n' | " + nav_ +
                                     " run --drive - --out " + dir_.file("t.csv") + ")");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("-:3:"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nav::test
