// Issue 12's motorway exits and frontage roads: simulated drives that take every ramp and slip
// road they pass (`simulate --scenario ramps`) on Bellevue's I-90, Monaco and north Bayreuth,
// replayed with the map; the engine's online route against the simulator's truth. Simulated.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "run_command.hpp"

namespace nav::test {
namespace {

class RampsOnRealMap : public ::testing::TestWithParam<const char*> {};

TEST_P(RampsOnRealMap, GivenDrivesThatTakeEveryRampWhenReplayedWithTheMapThenTheRouteIsOver099) {
  TempDir dir;
  const std::string map = dir.file("m.gpkg");
  ASSERT_EQ(
      runCommand(navigator() + " import --quiet --osm " + dataPath(GetParam()) + " --out " + map)
          .exit_code,
      0);
  for (int seed : {5, 8}) {
    const std::string drive = dir.file("d.csv"), truth = dir.file("gt.csv");
    ASSERT_EQ(runCommand(navigator() + " simulate --quiet --scenario ramps --duration 1800 --map " +
                         map + " --seed " + std::to_string(seed) + " --out " + drive +
                         " --truth-route " + truth)
                  .exit_code,
              0);
    ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + drive + " --map " + map +
                         " --out " + dir.file("t.csv") + " --route-out " + dir.file("r.csv"))
                  .exit_code,
              0);
    const auto e = runJson(navigator() + " eval --json --route " + dir.file("r.csv") +
                           " --gt-route " + truth + " --map " + map);
    const double accuracy = numberAt(e.json, "/route_accuracy");
    std::printf("[simulated ramps %s seed %d] route accuracy %.4f\n", GetParam(), seed, accuracy);
    EXPECT_GE(accuracy, 0.99) << GetParam() << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(RealMaps, RampsOnRealMap,
                         ::testing::Values("graphhopper/bellevue.osm.gz", "osm/monaco.osm.pbf",
                                           "osm/north-bayreuth.osm.gz"));

}  // namespace
}  // namespace nav::test
