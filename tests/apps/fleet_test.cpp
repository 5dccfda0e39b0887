// Issue 16's fleets beyond one machine: `python3 -m navigator.fleet` on a local Dask scheduler
// with two worker processes (loopback) writes what `navigator batch` writes.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

/// summary.csv without its `seconds` column (timings differ from run to run).
std::string withoutSeconds(const std::string& csv) {
  std::string out, line;
  std::size_t at = 0;
  while (at < csv.size()) {
    const std::size_t end = csv.find('\n', at);
    line = csv.substr(at, end - at);
    at = end == std::string::npos ? csv.size() : end + 1;
    // drive,kind,status,seconds,...: cut the fourth field (paths here have no commas)
    std::size_t c = 0;
    for (int k = 0; k < 3 && c != std::string::npos; ++k) c = line.find(',', c + 1);
    const std::size_t c4 = line.find(',', c + 1);
    out += line.substr(0, c) + line.substr(c4) + '\n';
  }
  return out;
}

std::string fleet() {
  return NAV_PYTHON_ENV "NAVIGATOR_LIBRARY=" NAV_LIBNAVIGATOR " PYTHONPATH=" NAV_PYTHON_DIR
                        " /usr/bin/python3 -m navigator.fleet";
}

TEST(Fleet, GivenDrivesWhenRunOnALocalDaskClusterThenTheOutputsAreThoseOfNavigatorBatch) {
  // GIVEN a folder with two drive logs, a trace and a broken drive log
  TempDir dir;
  const std::string map = dir.file("m.gpkg"), drives = dir.file("drives");
  ASSERT_TRUE(monacoMapAndSample(map, dir.file("sample.csv")));
  ASSERT_EQ(runCommand("mkdir -p " + drives).exit_code, 0);
  for (int seed : {1, 2}) {
    ASSERT_EQ(
        runCommand(navigator() + " simulate --quiet --map " + map + " --out " + drives + "/sim" +
                   std::to_string(seed) + ".csv --duration 300 --seed " + std::to_string(seed))
            .exit_code,
        0);
  }
  ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + dir.file("sample.csv") + " --out " +
                       dir.file("t.csv") + " --gpx " + drives + "/trace.gpx")
                .exit_code,
            0);
  dir.write("drives/bad.csv", "time_s,yaw_rate_dps\n0,0.1\n0.1,x\n");
  // WHEN navigator batch and the Dask front end (a local scheduler, two worker processes) run it
  const CommandResult batch = runCommand(navigator() + " batch --quiet --jobs 2 --map " + map +
                                         " --drives " + drives + " --out " + dir.file("batch"));
  EXPECT_EQ(batch.exit_code, 1) << batch.output;
  const CommandResult dask = runCommand(fleet() + " --scheduler local --workers 2 --quiet --map " +
                                        map + " --drives " + drives + " --out " + dir.file("dask"));
  // THEN it exits as batch does, with the same outputs and summary
  EXPECT_EQ(dask.exit_code, 1) << dask.output;
  EXPECT_NE(dask.output.find("with 2 workers: 3 ok, 1 failed"), std::string::npos) << dask.output;
  for (const char* f : {"sim1/track.csv", "sim1/route.csv", "sim2/track.csv", "trace/route.csv",
                        "trace/points.csv"}) {
    const std::string a = readFile(dir.file("batch/") + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(readFile(dir.file("dask/") + f), a) << f;
  }
  EXPECT_EQ(withoutSeconds(readFile(dir.file("dask/summary.csv"))),
            withoutSeconds(readFile(dir.file("batch/summary.csv"))));
  EXPECT_NE(readFile(dir.file("dask/summary.json")).find("bad.csv:3"), std::string::npos);
}

TEST(Fleet, GivenBadUsageWhenRunThenExit2) {
  TempDir dir;
  const CommandResult none =
      runCommand(fleet() + " --scheduler local --map " + dir.file("m.gpkg") + " --drives " +
                 dir.file("nope") + " --out " + dir.file("o"));
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("no such folder or list"), std::string::npos) << none.output;
  const CommandResult flags = runCommand(fleet() + " --map m.gpkg");
  EXPECT_EQ(flags.exit_code, 2) << flags.output;
}

TEST(Fleet, GivenAPythonWithoutDistributedWhenRunThenExit2NamingTheInterpreterAndPackage) {
  // A Python whose site packages (python3-distributed) are out of reach: -S, as a pyenv first
  // on PATH would be.
  TempDir dir;
  const std::string map = dir.file("m.gpkg"), drives = dir.file("drives");
  ASSERT_TRUE(monacoMapAndSample(map, dir.file("sample.csv")));
  ASSERT_EQ(runCommand("mkdir -p " + drives + " && cp " + dir.file("sample.csv") + " " + drives)
                .exit_code,
            0);
  const std::string bare =
      NAV_PYTHON_ENV "NAVIGATOR_LIBRARY=" NAV_LIBNAVIGATOR " PYTHONPATH=" NAV_PYTHON_DIR
                     " /usr/bin/python3 -S -m navigator.fleet";
  const CommandResult r = runCommand(bare + " --scheduler local --map " + map + " --drives " +
                                     drives + " --out " + dir.file("o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("has no module 'distributed' (Dask): install python3-distributed"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("/usr/bin/python3"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nav::test
