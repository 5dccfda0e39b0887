// navigator eval --every: the real Kubicka drive subsampled at 10, 30, 60 and 120 s from every
// starting offset, the truth trimmed to the kept fixes (issue 12's bars at 30 and 60 s).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

TEST(EvalEvery, GivenTheKubickaDriveWhenSubsampledFromEveryOffsetThenTheRouteHoldsAt30And60S) {
  TempDir dir;
  const std::string map = dir.file("k.gpkg");
  ASSERT_TRUE(kubickaMap(map));
  const JsonResult r = runJson(navigator() + " eval --json --map " + map + " --gps " +
                               dataPath("kubicka/00000000.gpx") + " --gt-route " +
                               dataPath("kubicka/gt_route_nodes.csv") + " --every 1,10,30,60,120");
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  ASSERT_EQ(r.json["every"].size(), 5u) << r.json.dump(1);
  for (const auto& row : r.json["every"]) {
    std::printf(
        "[real] Kubicka every %d s: %d runs, accuracy mean %.4f worst %.4f, mismatch mean "
        "%.4f worst %.4f\n",
        row["every"].get<int>(), row["runs"].get<int>(), row["accuracy_mean"].get<double>(),
        row["accuracy_worst"].get<double>(), row["mismatch_mean"].get<double>(),
        row["mismatch_worst"].get<double>());
    EXPECT_EQ(row["runs"].get<int>(), row["every"].get<int>());  // every starting offset
  }
  EXPECT_GE(numberAt(r.json, "/every/0/accuracy_mean"), 0.9999);  // 1 s
  EXPECT_GE(numberAt(r.json, "/every/2/accuracy_mean"), 0.998);   // 30 s, issue 12's bar
  EXPECT_GE(numberAt(r.json, "/every/3/accuracy_mean"), 0.99);    // 60 s, issue 12's bar
  EXPECT_GE(numberAt(r.json, "/every/4/accuracy_worst"), 0.98);   // 120 s, the worst offset
}

TEST(EvalEvery, GivenABadIntervalListWhenEvaluatedThenExit2SaysWhatIsExpected) {
  const CommandResult r = runCommand(navigator() + " eval --map x.gpkg --gps y.gpx --gt-route " +
                                     "z.csv --every 0,ten");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--every"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nav::test
