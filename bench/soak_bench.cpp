// A 24-hour soak of the engine with a map (Monaco, real OSM): a simulated car drives a day at
// 10 Hz, GPS at 1 Hz with a 10-minute outage every hour, the track scored as it goes. Per
// simulated hour: the wall time, the resident memory, and whether the filter's covariance
// stayed symmetric positive definite (checked every 100 steps). Flat is the bar: the last
// hour no slower and no bigger than the second (the first includes the start-up).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "bench_data.hpp"
#include "nav/core/track_score.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav/sim/road_drive.hpp"
#include "nav/sim/sensor_models.hpp"

namespace {
using namespace nav;

/// Resident memory now, MiB (/proc/self/statm).
double residentMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

void BM_Soak24Hours(benchmark::State& state) {
  const maps::MemoryRoadNetwork net(
      maps::readGeoPackage(bench::importMonaco("/tmp/navigator_bench_soak_monaco.gpkg")));
  constexpr int kStepsPerHour = 36000;
  constexpr int kHours = 24;
  for (auto _ : state) {
    fusion::Engine engine({}, &net);
    sim::RoadDrive drive(net, {}, 11);
    sim::GyroSimulator gyro({}, 12);
    sim::OdometerSimulator odo({}, 13);
    ScoringOptions so;
    TrackScorer scorer(so);
    std::vector<double> hour_ms, hour_mib;
    std::size_t spd_failures = 0;
    for (int h = 0; h < kHours; ++h) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < kStepsPerHour; ++i) {
        const sim::TruthState& s = drive.step(0.1);
        engine.pushSpeed({s.time_s, odo.measureSpeed(s.speed_mps), false});
        const double in_hour = s.time_s - 3600.0 * h;
        if (i % 10 == 0 && (in_hour < 1800.0 || in_hour > 2400.0)) {
          engine.pushGps(bench::truthFix(net, s));
        }
        engine.pushGyro({s.time_s, gyro.measure(s.time_s, 0.1, s.yaw_rate_dps)});
        const Estimate e = engine.estimate();
        scorer.addHeading(s.time_s, e.heading_deg, e.heading_sd_deg, s.heading_deg);
        scorer.addPosition(s.time_s, {e.lat_deg, e.lon_deg}, e.pos_sd_m,
                           net.frame().reverse({s.east_m, s.north_m}));
        if (i % 100 == 0 && !engine.filter().covarianceHealthy()) ++spd_failures;
      }
      hour_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      hour_mib.push_back(residentMiB());
    }
    const fusion::Diagnostics d = engine.diagnostics();
    state.counters["hour2_ms"] = hour_ms[1];
    state.counters["hour24_ms"] = hour_ms.back();
    state.counters["slowest_hour_ms"] = *std::max_element(hour_ms.begin() + 1, hour_ms.end());
    state.counters["rss_hour2_MiB"] = hour_mib[1];
    state.counters["rss_hour24_MiB"] = hour_mib.back();
    state.counters["spd_failures"] = static_cast<double>(spd_failures);
    state.counters["filter_recoveries"] = static_cast<double>(d.filter_recoveries);
    state.counters["heading_rms_deg"] = scorer.heading().rms;
    state.counters["position_rms_m"] = scorer.position().rms;
    std::printf("hour  wall_ms  rss_MiB\n");
    for (int h = 0; h < kHours; ++h)
      std::printf("%4d  %7.0f  %7.1f\n", h + 1, hour_ms[h], hour_mib[h]);
  }
  state.SetLabel("864,000 steps (24 h at 10 Hz), map, GPS 1 Hz with a 10-min outage an hour");
}
BENCHMARK(BM_Soak24Hours)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
