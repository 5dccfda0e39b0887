// The position engine's acceptance on simulated 30-minute drives over the real maps of the
// repository (Monaco, north Bayreuth), with a 10-minute GPS outage: with the map, with its
// road-heading feedback off, with all feedback off, and without the map, side by side.
// Every figure printed here is simulated.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "run_command.hpp"

namespace nav {
namespace {
using test::dataPath;
using test::navigator;
using test::numberAt;
using test::runCommand;
using test::runJson;
using test::TempDir;

/// What one replay of a drive gave against the simulator's truth.
struct Figures {
  double heading_rms_deg = 0.0;
  double outage_worst_m = 0.0;
  double outage_drift_pct = 0.0;
  double heading_within_3sd = 0.0;
  double position_within_3sd = 0.0;
  double route_accuracy = 0.0;  ///< with --map only
};

/// "osm/north-bayreuth.osm.gz" -> "north-bayreuth".
std::string extractName(const std::string& path) {
  return path.substr(path.find('/') + 1, path.find('.') - path.find('/') - 1);
}

class EngineOnRealMap : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    map_ = dir_.file("map.gpkg");
    ASSERT_EQ(
        runCommand(navigator() + " import --quiet --osm " + dataPath(GetParam()) + " --out " + map_)
            .exit_code,
        0);
  }

  /// Simulates `scenario` for 30 minutes with `seed`, writing the drive and its truth route.
  void simulate(const std::string& scenario, int seed) {
    ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + map_ + " --out " + drive() +
                         " --duration 1800 --seed " + std::to_string(seed) + " --scenario " +
                         scenario + " --truth-route " + truth())
                  .exit_code,
              0);
  }

  /// Replays the drive with GPS withheld from 600 s to 1200 s. `flags`: "--map" variants.
  Figures replay(const std::string& flags, bool with_map) {
    const std::string route = dir_.file("route.csv");
    std::string cmd = navigator() + " run --quiet --drive " + drive() + " --out " +
                      dir_.file("track.csv") + " --gps-outage 600:1200 " + flags;
    if (with_map) cmd += " --map " + map_ + " --route-out " + route;
    const auto r = runJson(cmd + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.errors;
    Figures f;
    f.heading_rms_deg = numberAt(r.json, "/truth/heading_error_deg/rms");
    f.outage_worst_m = numberAt(r.json, "/truth/outages/0/worst_error_m");
    f.outage_drift_pct = 100.0 * numberAt(r.json, "/truth/outages/0/drift_fraction");
    f.heading_within_3sd = numberAt(r.json, "/truth/heading_consistency/within_3sd");
    f.position_within_3sd = numberAt(r.json, "/truth/position_consistency/within_3sd");
    if (with_map) {
      const auto e = runJson(navigator() + " eval --json --route " + route + " --gt-route " +
                             truth() + " --map " + map_);
      f.route_accuracy = numberAt(e.json, "/route_accuracy");
    }
    return f;
  }

  std::string drive() const { return dir_.file("drive.csv"); }
  std::string truth() const { return dir_.file("truth_route.csv"); }
  std::string mapName() const { return extractName(GetParam()); }

  TempDir dir_;
  std::string map_;
};

TEST_P(
    EngineOnRealMap,
    GivenEachScenarioWithATenMinuteOutageWhenReplayedWithTheMapThenWorstUnder15mHeadingUnder1DegRouteOver099) {
  for (const char* sc : {"urban", "paper", "body-effect", "urban-canyon", "highway"}) {
    for (int seed : {5, 6}) {
      simulate(sc, seed);
      const Figures on = replay("", true);
      const Figures heading_off = replay("--no-road-heading", true);
      const Figures all_off = replay("--no-road-feedback", true);
      const Figures no_map = replay("", false);
      std::printf(
          "[simulated %s %s seed %d] with map: heading RMS %.3f deg, outage worst %.2f m, "
          "route %.4f | road heading off: %.3f deg, %.2f m | all feedback off: %.3f deg, "
          "%.2f m | no map: worst %.2f m, end %.2f %% of distance\n",
          mapName().c_str(), sc, seed, on.heading_rms_deg, on.outage_worst_m, on.route_accuracy,
          heading_off.heading_rms_deg, heading_off.outage_worst_m, all_off.heading_rms_deg,
          all_off.outage_worst_m, no_map.outage_worst_m, no_map.outage_drift_pct);
      EXPECT_LE(on.outage_worst_m, 15.0) << sc << ' ' << seed;
      EXPECT_LE(on.heading_rms_deg, 1.0) << sc << ' ' << seed;
      EXPECT_GE(on.route_accuracy, 0.99) << sc << ' ' << seed;
      EXPECT_LE(no_map.outage_drift_pct, 2.0) << sc << ' ' << seed;
      // The reported uncertainty holds with the map's feedback too.
      EXPECT_GT(on.heading_within_3sd, 0.95) << sc << ' ' << seed;
      EXPECT_GT(on.position_within_3sd, 0.95) << sc << ' ' << seed;
      // With all feedback off the map changes nothing of the position: the no-map run's.
      EXPECT_NEAR(all_off.outage_worst_m, no_map.outage_worst_m, 0.01) << sc << ' ' << seed;
      // With a compass the heading is the compass's: the road's feedback costs it nothing
      // (0.07-0.11 deg in every case, on or off) ...
      EXPECT_LE(on.heading_rms_deg, all_off.heading_rms_deg + 0.01) << sc << ' ' << seed;
      EXPECT_LE(heading_off.heading_rms_deg, all_off.heading_rms_deg + 0.01) << sc << ' ' << seed;
      // ... and the position in the outage at most 3 m (measured: up to 2.4 m more than without
      // feedback on north Bayreuth's highway, up to 1.4 m less on Monaco's).
      EXPECT_LE(on.outage_worst_m, all_off.outage_worst_m + 3.0) << sc << ' ' << seed;
      EXPECT_LE(heading_off.outage_worst_m, all_off.outage_worst_m + 3.0) << sc << ' ' << seed;
    }
  }
}

// Without a compass (as most cars fit dead reckoning) and with a MEMS gyro whose bias wanders,
// the road is what keeps the heading, and with it the position, in the outage. The road's
// position across it already holds the heading (one filter: an off heading drives the car off
// the road), so the road's heading is measured on its own against no feedback, and on top of
// the position feedback must not cost anything.
TEST_P(EngineOnRealMap,
       GivenAGyroOnlyCarInATenMinuteOutageWhenRoadFeedbackIsOnThenHeadingAndPositionErrorsShrink) {
  for (int seed : {5, 6}) {
    simulate("gyro-only", seed);
    const Figures on = replay("", true);
    const Figures position_only = replay("--no-road-heading", true);
    const std::string no_position =
        dir_.write("heading_only.conf",
                   "map.across_road.enabled = false\nmap.junction_turn.enabled = false\n");
    const Figures heading_only = replay("--config " + no_position, true);
    const Figures all_off = replay("--no-road-feedback", true);
    std::printf(
        "[simulated %s gyro-only seed %d] heading RMS deg / outage worst m / route: all feedback "
        "%.3f / %.2f / %.4f | position only %.3f / %.2f / %.4f | heading only %.3f / %.2f / %.4f "
        "| none %.3f / %.2f / %.4f\n",
        mapName().c_str(), seed, on.heading_rms_deg, on.outage_worst_m, on.route_accuracy,
        position_only.heading_rms_deg, position_only.outage_worst_m, position_only.route_accuracy,
        heading_only.heading_rms_deg, heading_only.outage_worst_m, heading_only.route_accuracy,
        all_off.heading_rms_deg, all_off.outage_worst_m, all_off.route_accuracy);
    EXPECT_LT(heading_only.heading_rms_deg, 0.8 * all_off.heading_rms_deg) << seed;
    EXPECT_LT(on.heading_rms_deg, 0.8 * all_off.heading_rms_deg) << seed;
    EXPECT_LE(on.heading_rms_deg, position_only.heading_rms_deg) << seed;
    EXPECT_LE(on.outage_worst_m, 15.0) << seed;
    EXPECT_LT(3.0 * on.outage_worst_m, all_off.outage_worst_m) << seed;
    EXPECT_GE(on.route_accuracy, all_off.route_accuracy) << seed;
    EXPECT_GT(on.heading_within_3sd, 0.95) << seed;
    EXPECT_GT(on.position_within_3sd, 0.95) << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(RealMaps, EngineOnRealMap,
                         ::testing::Values("osm/monaco.osm.pbf", "osm/north-bayreuth.osm.gz"),
                         [](const auto& param_info) {
                           return extractName(param_info.param) == "monaco"
                                      ? std::string("Monaco")
                                      : std::string("NorthBayreuth");
                         });

}  // namespace
}  // namespace nav
