// The engine with a road map on a hand-drawn grid in metres: what the map's feedback does to
// dead reckoning with no GPS at all (simulated sensors, the simulator's car on the grid).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/sim/road_drive.hpp"
#include "nav/sim/sensor_models.hpp"

namespace nav::fusion {
namespace {

/// A 6 x 6 grid of two-way residential streets, blocks of 400 m.
maps::MemoryRoadNetwork cityGrid() {
  test::GridDrawer g;
  constexpr int kN = 6;
  constexpr double kBlock = 400.0;
  const auto id = [](int i, int j) { return static_cast<std::int64_t>(100 + 10 * i + j); };
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) g.node(id(i, j), kBlock * i, kBlock * j);
  }
  std::int64_t way = 1;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j + 1 < kN; ++j) {
      g.road(way++, {id(i, j), id(i, j + 1)});  // north-south
      g.road(way++, {id(j, i), id(j + 1, i)});  // east-west
    }
  }
  return g.build();
}

struct GridRun {
  double end_error_m = 0.0;
  double worst_error_m = 0.0;
  double rms_error_m = 0.0;
  double distance_m = 0.0;
  double odo_scale = 0.0;
  MapAidCounters map;
};

/// Drives `duration_s` on the grid from a known start with no GPS: gyro with a small bias,
/// no compass, an odometer reading `odo_error` long.
GridRun drive(const maps::MemoryRoadNetwork& net, const EngineConfig& cfg, double odo_error,
              double duration_s) {
  sim::RoadDriveConfig rc;
  rc.map_error_m = 0.0;  // a hand-drawn map is exact
  sim::RoadDrive car(net, rc, 11);
  sim::GyroErrorModel gm;
  gm.bias_dps = 0.1;
  sim::GyroSimulator gyro(gm, 12);
  sim::OdometerErrorModel om;
  om.scale_error = odo_error;
  om.pulse_m = 0.4;
  sim::OdometerSimulator odo(om, 13);
  Engine e(cfg, &net);
  const double dt = 0.1;
  GridRun r;
  std::size_t n = 0;
  const sim::TruthState first = car.step(dt);
  e.setStart(net.frame().reverse({first.east_m, first.north_m}), 1.0, first.heading_deg, 1.0);
  for (double t = 2 * dt; t <= duration_s; t += dt) {
    const sim::TruthState& s = car.step(dt);
    e.pushOdometer({s.time_s, odo.advance(s.speed_mps * dt), false});
    e.pushSpeed({s.time_s, odo.measureSpeed(s.speed_mps), false});
    e.pushGyro({s.time_s, gyro.measure(s.time_s, dt, s.yaw_rate_dps)});
    const Estimate est = e.estimate();
    const EastNorth p = net.frame().forward({est.lat_deg, est.lon_deg});
    r.end_error_m = std::hypot(p.east_m - s.east_m, p.north_m - s.north_m);
    r.worst_error_m = std::max(r.worst_error_m, r.end_error_m);
    r.rms_error_m += r.end_error_m * r.end_error_m;
    ++n;
    r.distance_m = s.distance_m;
  }
  r.rms_error_m = std::sqrt(r.rms_error_m / static_cast<double>(std::max<std::size_t>(n, 1)));
  r.odo_scale = e.estimate().odo_scale;
  r.map = e.mapAid()->counters();
  return r;
}

}  // namespace

TEST(
    EngineWithMap,
    GivenAnOdometerReading4PercentLongAndNoGpsWhenTheMapCorrectsPositionThenAlongTrackErrorStaysBounded) {
  const auto net = cityGrid();
  EngineConfig all;  // road heading, across the road, along it at turns
  EngineConfig turns_only;
  turns_only.map.across_feedback = false;
  EngineConfig across_only;
  across_only.map.turn_feedback = false;
  EngineConfig heading_only;
  heading_only.map.position_feedback = false;
  const GridRun a = drive(net, all, 0.04, 900.0);
  const GridRun t = drive(net, turns_only, 0.04, 900.0);
  const GridRun c = drive(net, across_only, 0.04, 900.0);
  const GridRun h = drive(net, heading_only, 0.04, 900.0);
  const auto line = [](const char* what, const GridRun& r) {
    std::printf(
        "[simulated grid, no GPS, odometer +4 %%, %.0f m] %s: RMS error %.2f m, worst %.1f m, "
        "odometer scale %.4f (truth %.4f); turns fused %zu of %zu seen (rejected %zu)\n",
        r.distance_m, what, r.rms_error_m, r.worst_error_m, r.odo_scale, 1.0 / 1.04,
        r.map.turn_fused, r.map.turns_detected, r.map.turn_rejected);
  };
  line("all feedback", a);
  line("along at turns only", t);
  line("across the road only", c);
  line("no position feedback", h);
  EXPECT_GT(a.distance_m, 5000.0);
  // Without position feedback the odometer's 4 % grows unchecked (back and forth on the grid
  // it partly cancels).
  EXPECT_GT(h.worst_error_m, 50.0);
  // Turns alone cut it (between turns it grows again along the straights), and calibrate the
  // odometer.
  EXPECT_GT(t.map.turns_detected, 10u);
  EXPECT_GE(t.map.turn_fused * 10, t.map.turns_detected * 9);  // 90 % matched to junctions
  EXPECT_LT(t.rms_error_m, 0.25 * h.rms_error_m);
  EXPECT_LT(t.worst_error_m, 0.5 * h.worst_error_m);
  EXPECT_LT(std::abs(t.odo_scale - 1.0 / 1.04), 0.004);
  // All together: the best of both.
  EXPECT_LT(a.worst_error_m, 15.0);
  EXPECT_LT(a.rms_error_m, 4.0);
  EXPECT_LT(a.rms_error_m, c.rms_error_m);
  EXPECT_LT(std::abs(a.odo_scale - 1.0 / 1.04), 0.004);
}

}  // namespace nav::fusion
