// The engine's real-time rule, checked: no heap allocation per sample once it has started.
// This program replaces the global operator new to count allocations (its own binary, so the
// count sees nothing but this test).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "../maps/grid.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/maps/osm_import.hpp"
#include "nav/sim/road_drive.hpp"
#include "nav/sim/sensor_models.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
bool g_counting = false;  ///< only the engine's calls count, not the simulator's
}  // namespace

// These replace the global allocation functions: a pointer from this operator new is freed by
// this operator delete (GCC cannot see that and warns).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace nav::fusion {
namespace {

maps::MemoryRoadNetwork grid() {
  test::GridDrawer g;
  const auto id = [](int i, int j) { return static_cast<std::int64_t>(100 + 10 * i + j); };
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) g.node(id(i, j), 150.0 * i, 150.0 * j);
  }
  std::int64_t way = 1;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 5; ++j) {
      g.road(way++, {id(i, j), id(i, j + 1)});
      g.road(way++, {id(j, i), id(j + 1, i)});
    }
  }
  return g.build();
}

class EngineRealTime : public ::testing::TestWithParam<const char*> {};

TEST_P(EngineRealTime,
       GivenAnEngineWithAMapAfterStartUpWhenAnHourOfSamplesIsPushedThenNothingIsAllocated) {
  maps::OsmImportStats stats;
  const maps::MemoryRoadNetwork net = std::string(GetParam()) == "grid"
                                          ? grid()
                                          : maps::MemoryRoadNetwork(maps::importOsm(
                                                std::string(NAV_TEST_DATA_DIR) + "/" + GetParam(),
                                                maps::OsmImportOptions{}, stats));
  sim::RoadDrive car(net, {}, 3);
  sim::GyroSimulator gyro({}, 4);
  sim::CompassErrorModel cm;
  cm.burst_mean_interval_s = 60.0;
  sim::CompassSimulator compass(cm, 4000.0, 5);
  sim::OdometerSimulator odo({}, 6);
  sim::GpsSimulator gps({}, 7);
  Engine e({}, &net);
  const double dt = 0.1;
  std::size_t at_start = 0;
  std::size_t samples = 0;
  for (double t = dt; t <= 3900.0; t += dt) {
    if (std::abs(t - 300.0) < 0.5 * dt) at_start = g_allocations.load();  // after start-up
    const sim::TruthState& s = car.step(dt);
    const CompassSample c = compass.measure(s.time_s, s.heading_deg);
    const auto ge = gps.step(s.time_s);
    g_counting = true;
    e.pushOdometer({s.time_s, odo.advance(s.speed_mps * dt), false});
    e.pushSpeed({s.time_s, odo.measureSpeed(s.speed_mps), false});
    e.pushGyro({s.time_s, gyro.measure(s.time_s, dt, s.yaw_rate_dps)});
    e.pushCompass(c);
    const bool outage = s.time_s > 1200.0 && s.time_s < 1800.0;
    if (ge && !outage) {
      e.pushGps(sim::simulatedFix(net.frame(), s.time_s, {s.east_m, s.north_m}, s.speed_mps,
                                  s.heading_deg, *ge));
    }
    const Estimate est = e.estimate();
    g_counting = false;
    if (std::isfinite(est.lat_deg)) ++samples;
  }
  const std::size_t during = g_allocations.load() - at_start;
  std::printf(
      "[simulated, %s] %zu estimates over an hour; engine allocations: %zu in the first 300 s, "
      "%zu after\n",
      GetParam(), samples, at_start, during);
  EXPECT_GT(samples, 38000u);
  EXPECT_GT(e.diagnostics().map.across_fused, 100u);  // the outage was map-aided
  EXPECT_EQ(during, 0u);
}

INSTANTIATE_TEST_SUITE_P(Maps, EngineRealTime, ::testing::Values("grid", "osm/monaco.osm.pbf"),
                         [](const auto& param_info) {
                           return std::string(param_info.param) == "grid" ? "Grid" : "Monaco";
                         });

}  // namespace
}  // namespace nav::fusion
