// The off-road state (issue 12): a car leaves a straight road for a car park beside it, parks,
// and drives back onto the road further on, on a hand-drawn map in metres. The engine's track
// has no road while the car is off it, and the route breaks once there, right on both sides.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/sim/sensor_models.hpp"

namespace nav::fusion {
namespace {

/// One road west to east along north = 0: way 10 from node 1 (-100 m) to node 2 (300 m), way 11
/// on to node 3 (700 m). Two-way residential. The car park (not on the map) lies south of it.
maps::MemoryRoadNetwork oneRoad() {
  test::GridDrawer g;
  g.node(1, -100, 0);
  g.node(2, 300, 0);
  g.node(3, 700, 0);
  g.road(10, {1, 2});
  g.road(11, {2, 3});
  return g.build();
}

/// A stretch of the drive at constant speed and yaw rate (clockwise positive).
struct Leg {
  double duration_s, speed_mps, yaw_rate_dps;
};

/// East along the road from (0, 0) to 260 m, right into the car park (south for `aisle_s` at
/// 4 m/s: its lane is 15.3 m + 4 aisle_s from the road), left and east along the lane, parked
/// for 30 s, on east, left and north back to the road at 336 m, right and east to 586 m.
std::vector<Leg> carParkDrive(double aisle_s) {
  return {{26, 10, 0}, {3, 5, 30},  {aisle_s, 4, 0}, {3, 3, -30}, {10, 3, 0}, {30, 0, 0},
          {5, 3, 0},   {3, 3, -30}, {aisle_s, 4, 0}, {3, 5, 30},  {25, 10, 0}};
}
double parkedFromS(double aisle_s) { return 42.0 + aisle_s; }         // the sixth leg
double onRoadAgainS(double aisle_s) { return 83.0 + 2.0 * aisle_s; }  // after the tenth

struct TruthStep {
  double time_s, east_m, north_m, heading_deg, speed_mps, yaw_rate_dps;
};

/// The drive sampled every `dt_s`.
std::vector<TruthStep> carParkTruth(double aisle_s, double dt_s) {
  std::vector<TruthStep> out;
  double t = 0.0, e = 0.0, n = 0.0, h = 90.0;
  for (const Leg& leg : carParkDrive(aisle_s)) {
    for (double s = 0.0; s < leg.duration_s - 1e-9; s += dt_s) {
      const double h_mid = degToRad(h + 0.5 * leg.yaw_rate_dps * dt_s);
      e += leg.speed_mps * dt_s * std::sin(h_mid);
      n += leg.speed_mps * dt_s * std::cos(h_mid);
      h += leg.yaw_rate_dps * dt_s;
      t += dt_s;
      out.push_back({t, e, n, h, leg.speed_mps, leg.yaw_rate_dps});
    }
  }
  return out;
}

std::string routeText(const std::vector<mapmatch::RouteNode>& nodes) {
  std::string s;
  for (const auto& n : nodes) {
    s += std::to_string(n.node.value()) + "/" + std::to_string(n.piece) + " ";
  }
  return s;
}

/// The car park's aisle in seconds at 4 m/s: 4 s puts its lane 31 m from the road, beyond the
/// matcher's search radius (30 m for these fixes); 2 s puts it 23 m away, within it, where the
/// road candidate and the off-road state compete.
class CarPark : public ::testing::TestWithParam<double> {};

TEST_P(
    CarPark,
    GivenACarThatParksBesideTheRoadWhenTheEngineRunsWithTheMapThenItIsOffTheRoadThereAndTheRouteBreaksOnce) {
  const double aisle_s = GetParam();
  const double parked_from_s = parkedFromS(aisle_s), parked_to_s = parked_from_s + 30.0;
  const double on_road_again_s = onRoadAgainS(aisle_s);
  // GIVEN the road, the drive through the car park, a gyro with a small bias, an odometer
  // and GPS at 1 Hz with 3 m of noise
  const maps::MemoryRoadNetwork net = oneRoad();
  const double dt = 0.1;
  const std::vector<TruthStep> truth = carParkTruth(aisle_s, dt);
  sim::GyroErrorModel gm;
  gm.bias_dps = 0.1;
  sim::GyroSimulator gyro(gm, 12);
  sim::OdometerErrorModel om;
  om.pulse_m = 0.4;
  sim::OdometerSimulator odo(om, 13);
  sim::GpsSimulator gps({}, 14);
  EngineConfig cfg;
  cfg.start.position_sd_m = 1.0;
  cfg.start.heading_sd_deg = 1.0;
  Engine engine(cfg, &net);
  const EastNorth origin = net.geometry(*test::edgeOf(net, 10, 1))[0];
  const auto at = [&](double e, double n) {
    return net.frame().reverse({origin.east_m + 100.0 + e, origin.north_m + n});
  };
  engine.setStart(at(0.0, 0.0), 90.0);
  // WHEN the engine replays it, the route gathered as `navigator run` gathers it
  mapmatch::RouteDecisions decisions;
  std::size_t epochs = 0, parked_rows = 0, parked_on_road = 0, road_rows = 0, wrong_road = 0;
  for (const TruthStep& s : truth) {
    engine.pushOdometer({s.time_s, odo.advance(s.speed_mps * dt), false});
    engine.pushSpeed({s.time_s, odo.measureSpeed(s.speed_mps), false});
    engine.pushGyro({s.time_s, gyro.measure(s.time_s, dt, s.yaw_rate_dps)});
    if (auto ge = gps.step(s.time_s)) {
      const EastNorth p = net.frame().forward(at(s.east_m, s.north_m));
      engine.pushGps(sim::simulatedFix(net.frame(), s.time_s, p, s.speed_mps, s.heading_deg, *ge));
    }
    if (engine.matcherEpochs() != epochs) {
      epochs = engine.matcherEpochs();
      decisions.add(engine.laggedMatch());
    }
    const std::int64_t way = engine.estimate().way_id;  // TRACK.csv's way_id (0: empty)
    if (s.time_s >= parked_from_s && s.time_s < parked_to_s) {
      ++parked_rows;
      parked_on_road += way != 0 ? 1 : 0;
    }
    const bool first_road = s.time_s > 3.0 && s.time_s < 24.0;
    const bool second_road = s.time_s > on_road_again_s + 3.0;
    if (first_road || second_road) {
      ++road_rows;
      wrong_road += way != (first_road ? 10 : 11) ? 1 : 0;
    }
  }
  decisions.add(engine.lastMatch());
  const auto pieces = mapmatch::routeThrough(net, decisions.points(), 10.0, 20000.0);
  const std::string route = routeText(mapmatch::routeNodes(net, pieces));
  std::printf(
      "[car park, lane %.0f m from the road] parked rows on a road %zu of %zu, road rows on the "
      "wrong road %zu of %zu, route %s\n",
      15.3 + 4.0 * aisle_s, parked_on_road, parked_rows, wrong_road, road_rows, route.c_str());
  // THEN the parked car is on no road, the car on the road is on its road, and the route is
  // node 1 to 2 (piece 0), then 2 to 3 (piece 1): one break, no U-turn, no road in between
  EXPECT_EQ(parked_on_road, 0u);
  EXPECT_EQ(wrong_road, 0u);
  EXPECT_EQ(route, "1/0 2/0 2/1 3/1 ");
}

// Offline from GPS alone (sigma 5 m, no heading while parked) the lane 31 m from the road is
// told apart; the one 23 m away, parked parallel to the road, is not (to GPS alone it looks like
// a fix 4.6 sigma off the road: the Kubicka drive has stretches 20 m off its road).
TEST(CarPark, GivenTheSameDriveAsAGpsTraceWhenMatchedOfflineThenItsParkedFixesAreOffTheRoad) {
  const double aisle_s = 4.0;
  const double parked_from_s = parkedFromS(aisle_s);
  // GIVEN the drive as 1-Hz fixes with 3 m of noise, the odometer's distance and the gyro's
  // turn between them (what `navigator match` reads from a drive log)
  const maps::MemoryRoadNetwork net = oneRoad();
  const std::vector<TruthStep> truth = carParkTruth(aisle_s, 1.0);
  const EastNorth origin = net.geometry(*test::edgeOf(net, 10, 1))[0];
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 3.0);
  std::vector<mapmatch::Observation> obs;
  double last_heading = 90.0;
  for (const TruthStep& s : truth) {
    mapmatch::Observation o;
    o.time_s = s.time_s;
    o.position = {origin.east_m + 100.0 + s.east_m + noise(rng),
                  origin.north_m + s.north_m + noise(rng)};
    o.distance_since_prev_m = s.speed_mps;
    o.turn_since_prev_rad = degToRad(s.heading_deg - last_heading);
    last_heading = s.heading_deg;
    obs.push_back(o);
  }
  mapmatch::deriveCourses(obs, {});
  // WHEN matched offline
  const mapmatch::MatchResult res = mapmatch::matchTrace(net, obs);
  std::size_t parked_off = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i].time_s > parked_from_s && truth[i].time_s <= parked_from_s + 30.0) {
      parked_off += res.epochs[i].offroad ? 1 : 0;
    }
  }
  const std::string route = routeText(mapmatch::routeNodes(net, res.pieces));
  std::printf(
      "[car park offline, lane %.0f m] off the road %zu fixes (parked %zu of 30), route %s\n",
      15.3 + 4.0 * aisle_s, res.offroad, parked_off, route.c_str());
  // THEN every parked fix is off the road and the route breaks once, right on both sides
  EXPECT_EQ(parked_off, 30u);
  EXPECT_EQ(route, "1/0 2/0 2/1 3/1 ");
}

INSTANTIATE_TEST_SUITE_P(Lanes, CarPark, ::testing::Values(4.0, 2.0),
                         [](const auto& p) { return p.param > 3.0 ? "Far" : "Near"; });

}  // namespace
}  // namespace nav::fusion
