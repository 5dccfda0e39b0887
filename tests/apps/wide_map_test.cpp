// Issue 16's frame that does not bend: one drive replayed on a city map and on that map tiled
// ten times over 13.5 deg of longitude, the drive at the tiled map's west end (~540 km from its
// middle, where its plane turns road bearings by ~4.7 deg). Every figure here is simulated.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "nav/core/angles.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "run_command.hpp"

namespace nav {
namespace {
using test::dataPath;
using test::navigator;
using test::numberAt;
using test::runCommand;
using test::runJson;
using test::TempDir;

constexpr int kCopies = 10;
constexpr double kCopyStepDeg = 1.5;
constexpr std::int64_t kWayIdStep = 400'000'000;  // above Monaco's largest way id (3.98e8)
constexpr std::int64_t kNodeIdStep = 10'000'000'000;

/// `data` and kCopies - 1 copies of it laid east of it, kCopyStepDeg apart, each with fresh
/// OSM node and way ids (the tiler of the issue; copy 0 is the original).
maps::RoadNetworkData tiledEast(const maps::RoadNetworkData& data) {
  maps::RoadNetworkData out;
  for (int i = 0; i < kCopies; ++i) {
    for (maps::RoadRecord r : data.roads) {
      r.fid = 0;
      r.way_id = OsmWayId(r.way_id.value() + i * kWayIdStep);
      for (OsmNodeId& n : r.node_ids) n = OsmNodeId(n.value() + i * kNodeIdStep);
      for (LatLon& p : r.points) p.lon_deg += i * kCopyStepDeg;
      out.roads.push_back(std::move(r));
    }
    for (maps::TurnRestriction t : data.restrictions) {
      t.from_way = OsmWayId(t.from_way.value() + i * kWayIdStep);
      t.to_way = OsmWayId(t.to_way.value() + i * kWayIdStep);
      t.via_node = OsmNodeId(t.via_node.value() + i * kNodeIdStep);
      out.restrictions.push_back(t);
    }
  }
  return out;
}

struct Figures {
  double heading_rms_deg = 0.0;
  double position_rms_m = 0.0;
  double outage_worst_m = 0.0;
  double road_heading_fused = 0.0;
  double route_accuracy = 0.0;
};

class WideMap : public ::testing::Test {
 protected:
  void SetUp() override {
    city_ = dir_.file("monaco.gpkg");
    tiled_ = dir_.file("tiled.gpkg");
    ASSERT_EQ(runCommand(navigator() + " import --quiet --osm " + dataPath("osm/monaco.osm.pbf") +
                         " --out " + city_)
                  .exit_code,
              0);
    maps::writeGeoPackage(tiled_, tiledEast(maps::readGeoPackage(city_)), "monaco tiled x10");
  }

  Figures replay(const std::string& map) {
    const std::string route = dir_.file("route.csv");
    const auto r = runJson(navigator() + " run --quiet --drive " + dir_.file("drive.csv") +
                           " --map " + map + " --out " + dir_.file("track.csv") + " --route-out " +
                           route + " --gps-outage 600:1200 --json");
    EXPECT_EQ(r.exit_code, 0) << r.errors;
    Figures f;
    f.heading_rms_deg = numberAt(r.json, "/truth/heading_error_deg/rms");
    f.position_rms_m = numberAt(r.json, "/truth/position_error_m/rms");
    f.outage_worst_m = numberAt(r.json, "/truth/outages/0/worst_error_m");
    f.road_heading_fused = numberAt(r.json, "/map/road_heading_fused");
    const auto e = runJson(navigator() + " eval --json --route " + route + " --gt-route " +
                           dir_.file("truth.csv") + " --map " + map);
    f.route_accuracy = numberAt(e.json, "/route_accuracy");
    return f;
  }

  TempDir dir_;
  std::string city_, tiled_;
};

TEST_F(WideMap, GivenOneDriveWhenReplayedOnTheCityAndOnItTiledTenTimesThenTheErrorsAgree) {
  // GIVEN the tiled map: 13.5 deg wide, its plane turned ~4.7 deg at the drive
  const maps::MemoryRoadNetwork tiled(maps::readGeoPackage(tiled_));
  const LatLon monaco{43.7384, 7.4246};
  const double convergence_deg =
      radToDeg(tiled.frame().distortionAt(tiled.frame().forward(monaco)).convergence_rad);
  EXPECT_LT(convergence_deg, -4.0) << "the case the test is about";
  for (int seed : {5, 7}) {
    ASSERT_EQ(runCommand(navigator() + " simulate --quiet --map " + city_ + " --out " +
                         dir_.file("drive.csv") + " --duration 1800 --seed " +
                         std::to_string(seed) + " --truth-route " + dir_.file("truth.csv"))
                  .exit_code,
              0);
    // WHEN the drive is replayed with a 10-minute outage on each map
    const Figures city = replay(city_);
    const Figures wide = replay(tiled_);
    std::printf(
        "[simulated monaco seed %d] city map: heading RMS %.3f deg, position RMS %.2f m, outage "
        "worst %.2f m, road headings fused %.0f, route %.4f | tiled x10 (13.5 deg wide): %.3f "
        "deg, %.2f m, %.2f m, %.0f, %.4f\n",
        seed, city.heading_rms_deg, city.position_rms_m, city.outage_worst_m,
        city.road_heading_fused, city.route_accuracy, wide.heading_rms_deg, wide.position_rms_m,
        wide.outage_worst_m, wide.road_heading_fused, wide.route_accuracy);
    // THEN position and heading errors are within 20 % of each other, and so is the feedback
    EXPECT_NEAR(wide.heading_rms_deg, city.heading_rms_deg, 0.2 * city.heading_rms_deg);
    EXPECT_NEAR(wide.position_rms_m, city.position_rms_m, 0.2 * city.position_rms_m);
    EXPECT_NEAR(wide.outage_worst_m, city.outage_worst_m, 0.2 * city.outage_worst_m);
    EXPECT_NEAR(wide.road_heading_fused, city.road_heading_fused, 0.2 * city.road_heading_fused);
    EXPECT_NEAR(wide.route_accuracy, city.route_accuracy, 0.005);
  }
}

}  // namespace
}  // namespace nav
