// The engine with a map (Monaco, real OSM): per-step latency of the push API and the whole
// `navigator run --map` replay of a simulated 50-minute drive, with its peak memory.
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include "bench_data.hpp"
#include "latency.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <optional>

#include "nav/fusion/engine.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav/maps/osm_import.hpp"
#include "nav/sim/road_drive.hpp"
#include "nav/sim/sensor_models.hpp"

namespace {
using namespace nav;
const std::string kExe = NAV_NAVIGATOR_EXE;

const std::string& monacoMap() {
  static const std::string p = bench::importMonaco("/tmp/navigator_bench_engine_monaco.gpkg");
  return p;
}

/// The GPS fix of the drive's 1-Hz epoch at `s`, or nothing (withheld).
using FixAt =
    std::function<std::optional<GpsFix>(const maps::RoadNetwork&, const sim::TruthState&)>;

/// Per-step latency of a 50-minute 10-Hz drive on Monaco with the map: speed and gyro every
/// step, the fix `fix_at` gives once a second.
void engineStepLatency(benchmark::State& state, const FixAt& fix_at) {
  const maps::MemoryRoadNetwork net(maps::readGeoPackage(monacoMap()));
  std::vector<double> ns;
  for (auto _ : state) {
    fusion::Engine engine({}, &net);
    sim::RoadDrive drive(net, {}, 7);
    sim::GyroSimulator gyro({}, 8);
    sim::OdometerSimulator odo({}, 9);
    ns.clear();
    ns.reserve(30000);
    for (int i = 0; i < 30000; ++i) {
      const sim::TruthState& s = drive.step(0.1);
      const std::optional<GpsFix> fix = i % 10 == 0 ? fix_at(net, s) : std::nullopt;
      const auto t0 = std::chrono::steady_clock::now();
      engine.pushSpeed({s.time_s, odo.measureSpeed(s.speed_mps), false});
      if (fix) engine.pushGps(*fix);
      engine.pushGyro({s.time_s, gyro.measure(s.time_s, 0.1, s.yaw_rate_dps)});
      benchmark::DoNotOptimize(engine.estimate());
      ns.push_back(
          std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  bench::reportLatency(state, ns);
}

void BM_EngineStepWithMap(benchmark::State& state) {
  engineStepLatency(
      state, [](const maps::RoadNetwork& net, const sim::TruthState& s) -> std::optional<GpsFix> {
        if (s.time_s >= 600.0 && s.time_s <= 1200.0) return std::nullopt;  // a 10-minute outage
        return bench::truthFix(net, s);
      });
  state.SetLabel("speed + gyro (+ GPS at 1 Hz) push and estimate, matcher epoch every 1 s");
}
BENCHMARK(BM_EngineStepWithMap)->Unit(benchmark::kMillisecond)->Iterations(3);

/// Issue 16's worst case: every minute the receiver jumps 500 m for 5 s (multipath, a bad
/// almanac): the step's tail must stay flat.
void BM_EngineStepWithMapGpsJumps(benchmark::State& state) {
  engineStepLatency(
      state, [](const maps::RoadNetwork& net, const sim::TruthState& s) -> std::optional<GpsFix> {
        GpsFix fix = bench::truthFix(net, s);
        if (s.time_s > 60.0 && std::fmod(s.time_s, 60.0) < 5.0) {  // 500 m north-east, held 5 s
          const LatLon off = net.frame().reverse({s.east_m + 353.6, s.north_m + 353.6});
          fix.lat_deg = off.lat_deg;
          fix.lon_deg = off.lon_deg;
        }
        return fix;
      });
  state.SetLabel("as above without the outage, GPS 500 m off for 5 s every minute");
}
BENCHMARK(BM_EngineStepWithMapGpsJumps)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RunWithMapWholeProcess50Min(benchmark::State& state) {
  static const std::string drive = [] {
    const std::string p = "/tmp/navigator_bench_drive_map_50min.csv";
    if (std::system((kExe + " simulate --quiet --map " + monacoMap() + " --out " + p +
                     " --duration 3000 --seed 4 > /dev/null")
                        .c_str()) != 0) {
      std::abort();
    }
    return p;
  }();
  const std::string cmd =
      kExe + " run --quiet --map " + monacoMap() + " --drive " + drive +
      " --out /tmp/navigator_bench_track_map.csv --gps-outage 600:1200 > /dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("navigator run failed");
  }
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  state.counters["realtime_x"] = benchmark::Counter(
      3000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["children_max_rss_MiB"] = static_cast<double>(u.ru_maxrss) / 1024.0;
  state.SetLabel("3000 s simulated on Monaco, 10 Hz, map load included");
}
BENCHMARK(BM_RunWithMapWholeProcess50Min)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
