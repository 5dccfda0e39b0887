// What a careful user types and a hostile file holds: outputs over inputs, outputs that fail
// half way, signals, numbers out of range, lines too long, huge ids (issue 15).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_command.hpp"

namespace nav {
namespace {
namespace fs = std::filesystem;
using test::dataPath;
using test::navigator;
using test::readFile;
using test::runCommand;
using test::TempDir;

/// Names of the files in `dir`, sorted, one per line.
std::string listing(const std::string& dir) { return runCommand("ls -A " + dir).output; }

class Hardening : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " + dataPath("osm/monaco.osm.pbf") +
                         " --out " + map())
                  .exit_code,
              0);
    ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + map() +
                         " --duration 300 --seed 3 --out " + drive())
                  .exit_code,
              0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string map() { return dir_->file("monaco.gpkg"); }
  static std::string drive() { return dir_->file("drive.csv"); }
  static TempDir* dir_;
  TempDir work_;  ///< each test's outputs
};
TempDir* Hardening::dir_ = nullptr;

TEST_F(Hardening,
       GivenAnOutputThatIsAnInputWhenAnyCommandRunsThenExit2NamingBothAndNothingChanges) {
  const std::string drive_copy = work_.file("d.csv");
  fs::copy_file(drive(), drive_copy);
  fs::create_symlink(drive_copy, work_.file("link.csv"));
  const std::string before = readFile(drive_copy);
  const std::string map_before = readFile(map());
  const std::string osm = dataPath("osm/monaco.osm.pbf");
  struct Case {
    std::string cmd, victim;
  };
  const std::vector<Case> cases = {
      {" run --quiet --drive " + drive_copy + " --out " + drive_copy, drive_copy},
      {" run --quiet --drive " + drive_copy + " --out " + work_.file("link.csv"), drive_copy},
      {" run --quiet --drive " + drive_copy + " --out " + work_.file("t.csv") + " --state " +
           drive_copy,
       drive_copy},
      {" run --quiet --drive " + drive_copy + " --map " + map() + " --out " + work_.file("t.csv") +
           " --route-out " + map(),
       map()},
      {" run --quiet --drive " + drive_copy + " --out " + work_.file("t.csv") + " --gpx " +
           work_.file("t.csv"),
       ""},
      {" simulate --quiet --map " + map() + " --duration 10 --out " + map(), map()},
      {" match --quiet --map " + map() + " --gps " + drive_copy + " --route-out " + drive_copy,
       drive_copy},
      {" import --quiet --osm " + osm + " --out " + osm, osm},
  };
  const std::string osm_before = readFile(osm);
  for (const Case& c : cases) {
    const auto r = runCommand(navigator() + c.cmd);
    EXPECT_EQ(r.exit_code, 2) << c.cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("is the same file as"), std::string::npos) << r.output;
  }
  EXPECT_EQ(readFile(drive_copy), before);
  EXPECT_EQ(readFile(map()), map_before);
  EXPECT_EQ(readFile(osm), osm_before);
  EXPECT_FALSE(fs::exists(work_.file("t.csv")));
}

TEST_F(Hardening, GivenASecondOutputThatCannotBeWrittenWhenRunThenTheFirstIsNotWrittenEither) {
  const std::string track = work_.write("t.csv", "old track\n");
  const auto r = runCommand(navigator() + " run --quiet --drive " + drive() + " --map " + map() +
                            " --out " + track + " --route-out " + work_.file("no/such/r.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(readFile(track), "old track\n");
  EXPECT_EQ(listing(work_.path()), "t.csv\n");  // no temporary file left
}

TEST_F(Hardening, GivenATraceFarFromTheMapWhenMatchedThenExit2AsRunAndNoOutput) {
  const std::string trace =
      work_.write("far.gpx",
                  "<?xml version=\"1.0\"?><gpx version=\"1.1\" creator=\"t\" "
                  "xmlns=\"http://www.topografix.com/GPX/1/1\"><trk><trkseg>"
                  "<trkpt lat=\"10.0\" lon=\"10.0\"><time>2024-01-01T00:00:00Z</time></trkpt>"
                  "<trkpt lat=\"10.0001\" lon=\"10.0\"><time>2024-01-01T00:00:01Z</time></trkpt>"
                  "</trkseg></trk></gpx>\n");
  const auto r =
      runCommand(navigator() + " match --quiet --map " + map() + " --gps " + trace +
                 " --route-out " + work_.file("r.csv") + " --out " + work_.file("p.csv"));
  // run's rule for a map that does not cover the input (issue 25): exit 2, said so
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("this map does not cover the trace"), std::string::npos) << r.output;
  EXPECT_EQ(listing(work_.path()), "far.gpx\n");
}

TEST_F(Hardening, GivenOutToStandardOutputOrAFifoWhenRunThenTheTrackIsStreamedWhole) {
  const std::string file = work_.file("t.csv"), piped = work_.file("piped.csv");
  ASSERT_EQ(
      runCommand(navigator() + " run --quiet --drive " + drive() + " --out " + file).exit_code, 0);
  // (In a subshell: runCommand sends the whole command's stderr to its output.)
  const auto r = runCommand("(" + navigator() + " run --quiet --drive " + drive() + " --out - > " +
                            piped + " 2> " + work_.file("summary.txt") + ")");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(readFile(piped), readFile(file));  // stdout holds the track and nothing else
  EXPECT_NE(readFile(work_.file("summary.txt")).find("track rows: 3000"), std::string::npos);
  // A FIFO is written as it goes (no temporary file, no rename over it).
  const std::string fifo = work_.file("track.fifo");
  ASSERT_EQ(runCommand("mkfifo " + fifo).exit_code, 0);
  const auto f =
      runCommand("cat " + fifo + " > " + work_.file("from_fifo.csv") + " & " + navigator() +
                 " run --quiet --drive " + drive() + " --out " + fifo + " > /dev/null; wait");
  EXPECT_EQ(f.exit_code, 0) << f.output;
  EXPECT_EQ(readFile(work_.file("from_fifo.csv")), readFile(file));
  EXPECT_EQ(runCommand("test -p " + fifo + " && echo fifo").output, "fifo\n");
}

TEST_F(Hardening, GivenAnExtractWithoutRoadsWhenImportedThenExit1AndNoMap) {
  const std::string osm = work_.write(
      "paths.osm",
      "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='test'>\n"
      "<node id='1' lat='43.7' lon='7.4' version='1'/>\n"
      "<node id='2' lat='43.701' lon='7.4' version='1'/>\n"
      "<way id='10' version='1'><nd ref='1'/><nd ref='2'/><tag k='highway' v='footway'/></way>\n"
      "</osm>\n");
  const auto r =
      runCommand(navigator() + " import --quiet --osm " + osm + " --out " + work_.file("m.gpkg"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no drivable road"), std::string::npos) << r.output;
  EXPECT_EQ(listing(work_.path()), "paths.osm\n");
}

/// Starts `cmd` in the background, sends `signal` after `after_s`, returns the exit status.
int interrupt(const std::string& cmd, const char* signal, double after_s) {
  const auto r = runCommand("(" + cmd + " & pid=$!; sleep " + std::to_string(after_s) + "; kill -" +
                            signal + " $pid; wait $pid; echo \"rc=$?\")");
  const auto at = r.output.rfind("rc=");
  return at == std::string::npos ? -1 : std::stoi(r.output.substr(at + 3));
}

TEST_F(Hardening, GivenALongSimulationWhenSignalledThenItExits128PlusTheSignalAndLeavesNothing) {
  const std::string cmd = navigator() + " simulate --quiet --map " + map() +
                          " --duration 2000000 --out " + work_.file("long.csv") +
                          " --truth-route " + work_.file("gt.csv");
  EXPECT_EQ(interrupt(cmd, "INT", 0.5), 130);
  EXPECT_EQ(interrupt(cmd, "TERM", 0.5), 143);
  EXPECT_EQ(interrupt(cmd, "HUP", 0.5), 129);
  EXPECT_EQ(listing(work_.path()), "");
}

TEST_F(Hardening, GivenARunWhenTerminatedThenTheOldTrackStaysAndNoTemporaryIsLeft) {
  const std::string long_drive = work_.file("long.csv");
  ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + map() +
                       " --duration 20000 --seed 4 --out " + long_drive)
                .exit_code,
            0);
  const std::string track = work_.write("t.csv", "old track\n");
  const int rc = interrupt(navigator() + " run --quiet --drive " + long_drive + " --map " + map() +
                               " --out " + track + " --route-out " + work_.file("r.csv"),
                           "TERM", 0.3);
  EXPECT_EQ(rc, 143);
  EXPECT_EQ(readFile(track), "old track\n");
  EXPECT_EQ(listing(work_.path()), "long.csv\nt.csv\n");
}

TEST_F(Hardening, GivenConfigNumbersOutOfRangeWhenRunThenExit2NamingTheKey) {
  for (const std::string& line :
       {std::string("gyro.noise_dps = 1e300"), std::string("gyro.noise_dps = 0"),
        std::string("gps.gate_chi2 = -1"), std::string("map.min_confidence = 2")}) {
    const std::string conf = work_.write("bad.conf", line + "\n");
    const auto r = runCommand(navigator() + " run --quiet --drive " + drive() + " --out " +
                              work_.file("t.csv") + " --config " + conf);
    EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.output;
    const std::string key = line.substr(0, line.find(' '));
    EXPECT_NE(r.output.find("bad.conf:1: " + key + ": "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("is outside"), std::string::npos) << r.output;
  }
  const auto dir = runCommand(navigator() + " run --quiet --drive " + drive() + " --out " +
                              work_.file("t.csv") + " --config " + work_.path());
  EXPECT_EQ(dir.exit_code, 2) << dir.output;
  EXPECT_FALSE(fs::exists(work_.file("t.csv")));
  // Every default is inside its range: the printed config reads back as it is.
  const auto all = runCommand(navigator() + " run --print-config");
  const std::string conf = work_.write("all.conf", all.output);
  EXPECT_EQ(runCommand(navigator() + " run --print-config --config " + conf).output, all.output);
}

TEST_F(Hardening,
       GivenAStateFileWithHugeValuesWhenRunThenColdStartNamingTheKeyAndAFiniteStateSaved) {
  const std::string state =
      work_.write("car.state",
                  "# navigator state v2\ngyro_bias_dps = 0.1\nodo_scale = 1\ncompass_calibrated = "
                  "1\nmag_off_x = 1e300\nmag_off_y = 0\nmag_amp_x = 20\nmag_amp_y = 20\n");
  const auto r = runCommand(navigator() + " run --quiet --drive " + drive() + " --out " +
                            work_.file("t.csv") + " --state " + state);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mag_off_x = 1e+300 is outside"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cold start"), std::string::npos) << r.output;
  const std::string saved = readFile(state);
  EXPECT_EQ(saved.find("nan"), std::string::npos) << saved;
  EXPECT_EQ(saved.find("inf"), std::string::npos) << saved;
  EXPECT_NE(saved.find("gyro_bias_dps = "), std::string::npos) << saved;
  EXPECT_EQ(runCommand("stat -c %a " + state).output, "600\n");
}

TEST_F(Hardening, GivenALineOfTwoMebibytesWhenReadThenExit2WithTheLineAndAShortMessage) {
  std::ifstream in(drive());
  std::string head, header, first;
  std::getline(in, head);
  std::getline(in, header);
  std::getline(in, first);
  const std::string big = work_.file("big.csv");
  {
    std::ofstream out(big);
    out << head << '\n' << header << '\n' << first << '\n' << std::string(2u << 20, '7') << '\n';
  }
  const auto r =
      runCommand(navigator() + " run --quiet --drive " + big + " --out " + work_.file("t.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("big.csv:4: the line is longer than 1 MiB"), std::string::npos)
      << r.output.substr(0, 300);
  EXPECT_LT(r.output.size(), 600u);
}

TEST_F(Hardening, GivenARouteWithAHugeIdWhenScoredThenExit2NamingTheCell) {
  const std::string route = work_.write("r.csv", "osm_node_id,piece\n1e300,0\n");
  const std::string gt = work_.write("gt.csv", "from_node_id,to_node_id\n1,2\n");
  const auto r =
      runCommand(navigator() + " eval --route " + route + " --gt-route " + gt + " --map " + map());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("r.csv:2: column osm_node_id: '1e300' is not an integer id"),
            std::string::npos)
      << r.output;
}

TEST_F(Hardening, GivenADurationBeyondAMonthWhenSimulatedThenExit2) {
  const auto r = runCommand(navigator() + " simulate --quiet --map " + map() +
                            " --duration 1e308 --out " + work_.file("d.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("at most 2592000 s (30 days)"), std::string::npos) << r.output;
  EXPECT_EQ(listing(work_.path()), "");
}

}  // namespace
}  // namespace nav
