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
  double heading_rms_deg = 0.0;
  double distance_m = 0.0;
  double odo_scale = 0.0;
  double last_wrong_road_s = -1.0;  ///< last time the engine's road was not the car's
  MapDiagnostics map;
};

struct GridDrive {
  double odo_error = 0.04;  ///< the odometer reads this much long
  double duration_s = 900.0;
  EastNorth start_offset{};   ///< error of the start position given to the engine
  double gps_from_s = 1e300;  ///< GPS fixes (1 Hz, 3 m noise) from this time on
};

/// Drives on the grid from a given start: gyro with a small bias, no compass, an odometer.
GridRun drive(const maps::MemoryRoadNetwork& net, const EngineConfig& cfg, const GridDrive& d) {
  sim::RoadDriveConfig rc;
  rc.map_error_m = 0.0;  // a hand-drawn map is exact
  sim::RoadDrive car(net, rc, 11);
  sim::GyroErrorModel gm;
  gm.bias_dps = 0.1;
  sim::GyroSimulator gyro(gm, 12);
  sim::OdometerErrorModel om;
  om.scale_error = d.odo_error;
  om.pulse_m = 0.4;
  sim::OdometerSimulator odo(om, 13);
  sim::GpsSimulator gps({}, 14);
  EngineConfig c = cfg;
  c.start.position_sd_m = 1.0;  // started where the car is, heading known
  c.start.heading_sd_deg = 1.0;
  Engine e(c, &net);
  const double dt = 0.1;
  GridRun r;
  std::size_t n = 0;
  const sim::TruthState first = car.step(dt);
  e.setStart(net.frame().reverse(
                 {first.east_m + d.start_offset.east_m, first.north_m + d.start_offset.north_m}),
             first.heading_deg);
  for (double t = 2 * dt; t <= d.duration_s; t += dt) {
    const sim::TruthState& s = car.step(dt);
    e.pushOdometer({s.time_s, odo.advance(s.speed_mps * dt), false});
    e.pushSpeed({s.time_s, odo.measureSpeed(s.speed_mps), false});
    e.pushGyro({s.time_s, gyro.measure(s.time_s, dt, s.yaw_rate_dps)});
    if (auto ge = gps.step(s.time_s); ge && s.time_s >= d.gps_from_s) {
      e.pushGps(sim::simulatedFix(net.frame(), s.time_s, {s.east_m, s.north_m}, s.speed_mps,
                                  s.heading_deg, *ge));
    }
    const Estimate est = e.estimate();
    const EastNorth p = net.frame().forward({est.lat_deg, est.lon_deg});
    r.end_error_m = std::hypot(p.east_m - s.east_m, p.north_m - s.north_m);
    r.worst_error_m = std::max(r.worst_error_m, r.end_error_m);
    r.rms_error_m += r.end_error_m * r.end_error_m;
    const double he = wrap180Deg(est.heading_deg - s.heading_deg);
    r.heading_rms_deg += he * he;
    ++n;
    r.distance_m = s.distance_m;
    // Away from junctions (where a metre decides between two roads), is it the car's road?
    const EdgeIndex truth_edge = car.drivenEdges().back();
    const bool mid_block =
        car.offsetM() > 15.0 && car.offsetM() < net.edge(truth_edge).length_m - 15.0;
    if (mid_block && est.way_id != net.edge(truth_edge).way_id.value()) {
      r.last_wrong_road_s = s.time_s;
    }
  }
  r.rms_error_m = std::sqrt(r.rms_error_m / static_cast<double>(std::max<std::size_t>(n, 1)));
  r.heading_rms_deg =
      std::sqrt(r.heading_rms_deg / static_cast<double>(std::max<std::size_t>(n, 1)));
  r.odo_scale = e.estimate().odo_scale;
  r.map = e.diagnostics().map;
  return r;
}

}  // namespace

TEST(
    EngineWithMap,
    GivenAnOdometerReading4PercentLongAndNoGpsWhenTheMapCorrectsPositionThenAlongTrackErrorStaysBounded) {
  const auto net = cityGrid();
  EngineConfig all;  // defaults: road heading, across the road (turns only without it)
  EngineConfig both;
  both.map.junction_turn.with_across_road = true;
  EngineConfig turns_only;
  turns_only.map.across_road.enabled = false;
  EngineConfig across_only;
  across_only.map.junction_turn.enabled = false;
  EngineConfig heading_only;
  heading_only.map.across_road.enabled = heading_only.map.junction_turn.enabled = false;
  const GridRun a = drive(net, all, {});
  const GridRun b = drive(net, both, {});
  const GridRun t = drive(net, turns_only, {});
  const GridRun c = drive(net, across_only, {});
  const GridRun h = drive(net, heading_only, {});
  const auto line = [](const char* what, const GridRun& r) {
    std::printf(
        "[simulated grid, no GPS, odometer +4 %%, %.0f m] %s: RMS error %.2f m, worst %.1f m, "
        "odometer scale %.4f (truth %.4f); turns fused %zu of %zu seen (rejected %zu)\n",
        r.distance_m, what, r.rms_error_m, r.worst_error_m, r.odo_scale, 1.0 / 1.04,
        r.map.turn_fused, r.map.turns_detected, r.map.turn_rejected);
  };
  line("defaults", a);
  line("across the road and turns", b);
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
  // Across the road alone bounds it better: on the road after a turn it sees the old road's
  // along-track error, and the filter's coupling carries it there.
  EXPECT_LT(c.worst_error_m, 15.0);
  EXPECT_LT(c.rms_error_m, 4.0);
  EXPECT_LT(c.rms_error_m, 0.5 * t.rms_error_m);
  EXPECT_LT(std::abs(c.odo_scale - 1.0 / 1.04), 0.004);
  // Turns on top add their corner's own error and nothing the across-road aid had not seen:
  // the defaults fuse turns only when across-road is off, and are the across-road run.
  EXPECT_EQ(a.map.turn_fused, 0u);
  EXPECT_DOUBLE_EQ(a.rms_error_m, c.rms_error_m);
  EXPECT_GT(b.map.turn_fused, 10u);
  EXPECT_GE(b.rms_error_m, c.rms_error_m);
}

TEST(EngineWithMap, GivenAStartOnTheWrongStreetWhenGpsReturnsThenTheEngineLeavesIt) {
  const auto net = cityGrid();
  // Started one block (400 m) off, across the street the car drives: the map holds it there,
  // parallel to the truth, until GPS comes at 120 s.
  GridDrive d;
  d.duration_s = 400.0;
  d.gps_from_s = 120.0;
  sim::RoadDrive probe(net, {}, 11);
  const double heading = probe.step(0.1).heading_deg;
  const bool north_south = std::abs(std::cos(degToRad(heading))) > 0.7;
  d.start_offset = north_south ? EastNorth{400.0, 0.0} : EastNorth{0.0, 400.0};
  const GridRun r = drive(net, EngineConfig{}, d);
  std::printf(
      "[simulated grid] started 400 m off: last on the wrong road at %.1f s (GPS from 120 s); "
      "end error %.1f m\n",
      r.last_wrong_road_s, r.end_error_m);
  EXPECT_GT(r.last_wrong_road_s, 100.0);  // locked in while there was nothing to say otherwise
  EXPECT_LT(r.last_wrong_road_s, 140.0);  // and out within 20 s of GPS (10 fixes disagree)
  EXPECT_LT(r.end_error_m, 10.0);
}

/// A ring road of radius 200 m (a closed way, two-way) with a tangent spur to enter it.
maps::MemoryRoadNetwork ringRoad() {
  test::GridDrawer g;
  constexpr int kNodes = 72;  // a vertex every 5 degrees: 17 m chords
  for (int k = 0; k < kNodes; ++k) {
    const double a = degToRad(5.0 * k);
    g.node(1000 + k, 200.0 * std::sin(a), 200.0 * std::cos(a));
  }
  g.node(2000, -300.0, 200.0);
  g.road(1, {2000, 1000});
  std::vector<std::int64_t> ids;
  for (int k = 0; k <= kNodes; ++k) ids.push_back(1000 + (k % kNodes));
  g.roadFromList(2, ids);
  return g.build();
}

TEST(EngineWithMap, GivenAGyroOnlyCarOnARingRoadWhenRoadHeadingOnBendsIsFedThenTheHeadingHolds) {
  const auto net = ringRoad();
  GridDrive d;
  d.odo_error = 0.0;
  d.duration_s = 600.0;
  // A hand-drawn ring is exact: a bend may then move the position along it too.
  EngineConfig exact;
  exact.map.curve_heading.moves_position = true;
  EngineConfig defaults;  // bends move the heading only (real maps' bends are metres off)
  EngineConfig straights_only;
  straights_only.map.curve_heading.enabled = false;
  const GridRun on = drive(net, exact, d);
  const GridRun heading = drive(net, defaults, d);
  const GridRun off = drive(net, straights_only, d);
  std::printf(
      "[simulated ring road, gyro only, no GPS] bends fed %zu times, moving the position too: "
      "heading RMS %.2f deg, position RMS %.1f m, worst %.1f m | bends fed, heading only "
      "(default): %.2f deg, %.1f m, worst %.1f m | straights only: %.2f deg, %.1f m, worst "
      "%.1f m\n",
      on.map.curve_heading_fused, on.heading_rms_deg, on.rms_error_m, on.worst_error_m,
      heading.heading_rms_deg, heading.rms_error_m, heading.worst_error_m, off.heading_rms_deg,
      off.rms_error_m, off.worst_error_m);
  EXPECT_GT(on.map.curve_heading_fused, 100u);
  EXPECT_EQ(off.map.curve_heading_fused, 0u);
  EXPECT_LT(on.heading_rms_deg, 0.5 * off.heading_rms_deg);
  EXPECT_LT(on.worst_error_m, 0.5 * off.worst_error_m);
  EXPECT_LT(heading.heading_rms_deg, off.heading_rms_deg);
  EXPECT_LT(heading.worst_error_m, off.worst_error_m);
}

// A simulated car never has to leave the map: an extract cut at its border leaves a one-way
// road leading out (here 3 -> 9, a dead end), and the drive keeps to the part from which every
// road can be reached again.
TEST(SimulatedDrive, GivenAOneWayRoadThatLeadsOutWhenTheMainPartIsFoundThenItIsNotInIt) {
  test::GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 200, 0);
  g.node(3, 200, 200);
  g.node(4, 0, 200);
  g.node(9, 400, 200);
  g.road(10, {1, 2});
  g.road(11, {2, 3});
  g.road(12, {3, 4});
  g.road(13, {4, 1});
  g.node(5, -100, 0);
  g.road(15, {1, 5});  // a two-way dead end: the car turns round there, both ways round join
  g.road(14, {3, 9}, maps::Oneway::kForward);  // out of the extract, no way back
  const maps::MemoryRoadNetwork net = g.build();
  const std::vector<bool> main = sim::mainComponent(net);
  ASSERT_EQ(main.size(), net.edgeCount());
  std::size_t in = 0;
  for (std::size_t e = 0; e < net.edgeCount(); ++e) {
    const bool spur = net.edge(EdgeIndex(static_cast<std::uint32_t>(e))).way_id.value() == 14;
    EXPECT_EQ(main[e], !spur) << "edge " << e;
    in += main[e] ? 1 : 0;
  }
  EXPECT_EQ(in, 10u);  // both directions of the five two-way roads
  // and an hour's drive on it never takes the spur
  sim::RoadDrive drive(net, {}, 3);
  for (int i = 0; i < 36000; ++i) drive.step(0.1);
  for (EdgeIndex e : drive.drivenEdges()) EXPECT_NE(net.edge(e).way_id.value(), 14);
}

}  // namespace nav::fusion
