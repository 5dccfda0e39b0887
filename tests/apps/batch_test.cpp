// navigator batch: a fleet's drives on threads sharing one map, each drive's outputs in its own
// folder, one summary, a bad drive reported and skipped.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

std::size_t lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n;
}

class Batch : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = dir_.file("m.gpkg");
    ASSERT_TRUE(monacoMapAndSample(map_, dir_.file("sample.csv")));
    ASSERT_EQ(runCommand("mkdir -p " + drives()).exit_code, 0);
    for (int seed : {1, 2, 3}) {
      ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + map_ + " --out " + drives() +
                           "/sim" + std::to_string(seed) + ".csv --duration 300 --seed " +
                           std::to_string(seed))
                    .exit_code,
                0);
    }
    // a GPS trace: the sample's track as GPX
    ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + dir_.file("sample.csv") +
                         " --out " + dir_.file("t.csv") + " --gpx " + drives() + "/trace.gpx")
                  .exit_code,
              0);
  }
  std::string drives() const { return dir_.file("drives"); }
  std::string out() const { return dir_.file("out"); }

  TempDir dir_;
  std::string map_;
};

TEST_F(Batch, GivenAFolderWithABadDriveWhenRunThenTheOthersSucceedAndTheBadOneIsReported) {
  // GIVEN three drive logs, a trace and a drive log broken at its third row
  dir_.write("drives/bad.csv", "time_s,yaw_rate_dps,speed_mps\n0.0,0.1,5\n0.1,oops,5\n");
  dir_.write("drives/README.txt", "not a drive\n");
  // WHEN the batch runs on two threads
  const JsonResult r = runJson(navigator() + " batch --quiet --json --jobs 2 --map " + map_ +
                               " --drives " + drives() + " --out " + out());
  // THEN it says a drive failed (exit 1), ran the others, and names the bad one's line
  EXPECT_EQ(r.exit_code, 1) << r.errors;
  EXPECT_EQ(numberAt(r.json, "/succeeded"), 4.0);
  EXPECT_EQ(numberAt(r.json, "/failed"), 1.0);
  ASSERT_EQ(r.json["drives"].size(), 5u) << "README.txt is not a drive";
  const auto& bad = r.json["drives"][0];
  EXPECT_EQ(bad["stem"], "bad");
  EXPECT_EQ(bad["status"], "failed");
  EXPECT_NE(bad["error"].get<std::string>().find("bad.csv:3"), std::string::npos) << bad;
  // each drive's outputs in a folder of its own; the trace matched, the logs replayed
  for (const char* f : {"sim1/track.csv", "sim1/route.csv", "sim1/summary.json", "trace/route.csv",
                        "trace/points.csv", "trace/summary.json"}) {
    EXPECT_EQ(runCommand("test -s " + out() + "/" + f).exit_code, 0) << f;
  }
  EXPECT_NE(runCommand("test -e " + out() + "/bad/track.csv").exit_code, 0) << "nothing half";
  const std::string csv = readFile(out() + "/summary.csv");
  EXPECT_EQ(lines(csv), 6u) << csv;
  EXPECT_NE(csv.find(",drive_log,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",trace,ok,"), std::string::npos) << csv;
  // the summary carries each drive's scores: sim1 with the map as `run` alone gives it (1.37 m
  // RMS, 0.07 deg), well inside what the engine holds on a simulated urban drive
  EXPECT_EQ(r.json["drives"][1]["stem"], "sim1");
  const double rms = numberAt(r.json, "/drives/1/summary/truth/position_error_m/rms");
  EXPECT_GT(rms, 0.5);
  EXPECT_LT(rms, 3.0);
  EXPECT_LT(numberAt(r.json, "/drives/1/summary/truth/heading_error_deg/rms"), 0.5);
}

TEST_F(Batch, GivenDrivesWhenRunOnTwoThreadsThenEachTrackIsTheOneRunAloneWrites) {
  // GIVEN the drives WHEN the batch runs them on two threads sharing the map
  ASSERT_EQ(runCommand(navigator() + " batch --quiet --jobs 2 --map " + map_ + " --drives " +
                       drives() + " --out " + out())
                .exit_code,
            0);
  // THEN every track and route is byte for byte what `navigator run` writes alone
  for (const char* stem : {"sim1", "sim2", "sim3"}) {
    const std::string alone = dir_.file(std::string(stem) + "_alone.csv");
    const std::string route = dir_.file(std::string(stem) + "_route.csv");
    ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + drives() + "/" + stem +
                         ".csv --map " + map_ + " --out " + alone + " --route-out " + route)
                  .exit_code,
              0);
    EXPECT_EQ(readFile(out() + "/" + stem + "/track.csv"), readFile(alone)) << stem;
    EXPECT_EQ(readFile(out() + "/" + stem + "/route.csv"), readFile(route)) << stem;
  }
}

TEST_F(Batch, GivenAListWhenRunThenItsPathsAreTakenRelativeToItAndAForeignOneIsRefused) {
  dir_.write("list.txt", "# two drives\ndrives/sim1.csv\n\ndrives/trace.gpx\n");
  const CommandResult ok = runCommand(navigator() + " batch --quiet --jobs 1 --map " + map_ +
                                      " --drives " + dir_.file("list.txt") + " --out " + out());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("2 drives"), std::string::npos) << ok.output;
  dir_.write("list2.txt", "drives/sim1.csv\ndrives/notes.txt\n");
  const CommandResult bad = runCommand(navigator() + " batch --quiet --map " + map_ + " --drives " +
                                       dir_.file("list2.txt") + " --out " + out());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("list2.txt:2"), std::string::npos) << bad.output;
}

TEST_F(Batch,
       GivenHostileAndClashingDriveNamesWhenRunThenEveryFolderIsInsideOutdirAndNoInputIsTouched) {
  // GIVEN drives named "...csv" (stem ".."), "..csv" (stem "."), and sim1.csv beside sim1.csv.gz,
  // and a track.csv in OUTDIR's parent that must survive
  ASSERT_EQ(runCommand("rm " + drives() + "/sim2.csv " + drives() + "/sim3.csv " + drives() +
                       "/trace.gpx && cp " + drives() + "/sim1.csv " + drives() + "/...csv && cp " +
                       drives() + "/sim1.csv " + drives() + "/..csv && gzip -c " + drives() +
                       "/sim1.csv > " + drives() + "/sim1.csv.gz")
                .exit_code,
            0);
  const std::string before = readFile(drives() + "/sim1.csv");
  dir_.write("track.csv", "keep me\n");
  // WHEN the batch runs into OUTDIR, and again with OUTDIR the drives' own folder
  const JsonResult r = runJson(navigator() + " batch --quiet --json --jobs 2 --map " + map_ +
                               " --drives " + drives() + " --out " + out());
  const CommandResult in_place = runCommand(navigator() + " batch --quiet --jobs 2 --map " + map_ +
                                            " --drives " + drives() + " --out " + drives());
  // THEN every drive ran into a folder of its own inside OUTDIR (suffixes where names met)
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  ASSERT_EQ(r.json["drives"].size(), 4u);
  std::vector<std::string> stems;
  for (const auto& d : r.json["drives"]) stems.push_back(d["stem"]);
  EXPECT_EQ(stems, (std::vector<std::string>{"_..", "_.", "sim1", "sim1-2"}));
  for (const std::string& stem : stems) {
    EXPECT_EQ(runCommand("test -s '" + out() + "/" + stem + "/track.csv'").exit_code, 0) << stem;
  }
  EXPECT_EQ(readFile(dir_.file("track.csv")), "keep me\n") << "OUTDIR's parent untouched";
  EXPECT_NE(runCommand("test -e " + out() + "/track.csv").exit_code, 0) << "nothing in OUTDIR";
  // AND into the drives' own folder the inputs are untouched (each drive in its own subfolder)
  EXPECT_EQ(in_place.exit_code, 0) << in_place.output;
  EXPECT_EQ(readFile(drives() + "/sim1.csv"), before);
  EXPECT_EQ(runCommand("test -s " + drives() + "/_./track.csv").exit_code, 0);
}

TEST_F(Batch, GivenAListWhoseDriveIsAnotherDrivesOutputWhenRunThenExit2AndNothingRuns) {
  // GIVEN a list naming a drive at out/sim1/track.csv (where sim1's track would go)
  ASSERT_EQ(runCommand("mkdir -p " + out() + "/sim1 && cp " + drives() + "/sim2.csv " + out() +
                       "/sim1/track.csv")
                .exit_code,
            0);
  dir_.write("list.txt", "drives/sim1.csv\nout/sim1/track.csv\n");
  const std::string before = readFile(out() + "/sim1/track.csv");
  // WHEN the batch runs
  const CommandResult r = runCommand(navigator() + " batch --quiet --map " + map_ + " --drives " +
                                     dir_.file("list.txt") + " --out " + out());
  // THEN it refuses before any drive runs and the input is as it was
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is the same file as the input"), std::string::npos) << r.output;
  EXPECT_EQ(readFile(out() + "/sim1/track.csv"), before);
}

TEST_F(Batch, GivenASymlinkLoopInTheFolderWhenRunThenItIsSkippedAndReported) {
  ASSERT_EQ(runCommand("ln -s loop.csv " + drives() + "/loop.csv").exit_code, 0);
  const CommandResult r = runCommand(navigator() + " batch --quiet --jobs 2 --map " + map_ +
                                     " --drives " + drives() + " --out " + out());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("loop.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("skipped"), std::string::npos) << r.output;
  EXPECT_EQ(runCommand("test -s " + out() + "/sim3/track.csv").exit_code, 0);
}

TEST_F(Batch, GivenBadUsageWhenRunThenExit2AndNothingRuns) {
  const CommandResult missing = runCommand(navigator() + " batch --map " + map_ + " --drives " +
                                           dir_.file("nope") + " --out " + out());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("no such folder or list"), std::string::npos);
  const CommandResult no_map = runCommand(navigator() + " batch --map " + dir_.file("no.gpkg") +
                                          " --drives " + drives() + " --out " + out());
  EXPECT_EQ(no_map.exit_code, 2) << no_map.output;
  const CommandResult jobs = runCommand(navigator() + " batch --jobs 0 --map " + map_ +
                                        " --drives " + drives() + " --out " + out());
  EXPECT_EQ(jobs.exit_code, 2);
}

}  // namespace
}  // namespace nav::test
