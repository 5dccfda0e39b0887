// Map matching on the real Kubicka drive (1,500 fixes at 1 s, 18,196 directed arcs): offline
// throughput by sampling interval and search radius, online step latency, whole process.
#include <benchmark/benchmark.h>

#include "latency.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/mapmatch/online_matcher.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav/maps/osm_import.hpp"

namespace {
using namespace nav;

const std::string kData = NAV_TEST_DATA_DIR;

const maps::MemoryRoadNetwork& kubicka() {
  static const maps::MemoryRoadNetwork net = [] {
    maps::OsmImportStats stats;
    return maps::MemoryRoadNetwork(
        maps::importOsm(kData + "/kubicka/derived_00000000.osm.pbf", {}, stats));
  }();
  return net;
}

std::vector<mapmatch::Observation> observations(std::size_t every) {
  const auto& net = kubicka();
  const gps::GpsTrace trace = gps::readGpsTrace(kData + "/kubicka/00000000.gpx");
  std::vector<mapmatch::Observation> obs;
  for (std::size_t i = 0; i < trace.fixes.size(); i += every) {
    mapmatch::Observation o;
    o.time_s = trace.fixes[i].time_s;
    o.position = net.frame().forward({trace.fixes[i].lat_deg, trace.fixes[i].lon_deg});
    o.sigma_m = gps::horizontalSigmaM(trace.fixes[i], {});
    obs.push_back(o);
  }
  mapmatch::deriveCourses(obs, {});
  return obs;
}

void BM_MatchOffline(benchmark::State& state) {
  const auto obs = observations(static_cast<std::size_t>(state.range(0)));
  mapmatch::MatchConfig cfg;
  cfg.candidates.search_radius_m = static_cast<double>(state.range(1));
  cfg.candidates.min_search_radius_m =
      cfg.candidates.search_radius_m;  // the radius itself, not 5 sigma
  for (auto _ : state) benchmark::DoNotOptimize(mapmatch::matchTrace(kubicka(), obs, cfg));
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(obs.size()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.SetLabel("every Nth fix, search radius m; GPS only, no precomputed table");
}
BENCHMARK(BM_MatchOffline)
    ->ArgNames({"every", "radius_m"})
    ->Args({1, 50})
    ->Args({5, 50})
    ->Args({10, 50})
    ->Args({30, 50})
    ->Args({1, 30})
    ->Args({1, 100})
    ->Unit(benchmark::kMillisecond);

void BM_OnlineStepLatency(benchmark::State& state) {
  const auto obs = observations(1);
  std::vector<double> ns;
  ns.reserve(obs.size() * 64);
  for (auto _ : state) {
    mapmatch::OnlineMatcher m(kubicka());
    for (const auto& o : obs) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(m.push(o));
      ns.push_back(
          std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  bench::reportLatency(state, ns);
  state.SetLabel("one push per 1 s fix, lag 5, times per step");
}
BENCHMARK(BM_OnlineStepLatency)->Unit(benchmark::kMillisecond);

/// The matcher fed raw GPS that jumps 500 m for 5 fixes every minute (issue 16): each jump
/// is a search from every candidate over the whole distance bound, unless the epoch's work
/// budget (MatchConfig::transition.max_settled_per_s) ends it with a break and a restart.
void BM_OnlineStepLatencyGpsJumps(benchmark::State& state) {
  auto obs = observations(1);
  for (std::size_t i = 60; i < obs.size(); i += 60) {
    for (std::size_t k = i; k < std::min(i + 5, obs.size()); ++k) {
      obs[k].position.east_m += 353.6;
      obs[k].position.north_m += 353.6;
    }
  }
  mapmatch::deriveCourses(obs, {});
  mapmatch::MatchConfig cfg;
  if (state.range(0) == 0) cfg.transition.max_settled_per_s = 0.0;  // unbounded, as before
  std::vector<double> ns;
  ns.reserve(obs.size() * 64);
  for (auto _ : state) {
    mapmatch::OnlineMatcher m(kubicka(), cfg);
    for (const auto& o : obs) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(m.push(o));
      ns.push_back(
          std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  mapmatch::OnlineMatcher counted(kubicka(), cfg);
  for (const auto& o : obs) counted.push(o);
  state.counters["breaks"] = static_cast<double>(counted.breaks());
  state.counters["over_budget"] = static_cast<double>(counted.overBudget());
  bench::reportLatency(state, ns);
  state.SetLabel(state.range(0) ? "500-m jumps every minute, work budget on"
                                : "500-m jumps every minute, no budget");
}
BENCHMARK(BM_OnlineStepLatencyGpsJumps)
    ->ArgName("budget")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

void BM_MatchWholeProcess(benchmark::State& state) {
  static const std::string map = [] {
    const std::string p = "/tmp/navigator_bench_kubicka.gpkg";
    const std::string cmd = std::string(NAV_NAVIGATOR_EXE) + " import --quiet --osm " + kData +
                            "/kubicka/derived_00000000.osm.pbf --out " + p + " > /dev/null";
    if (std::system(cmd.c_str()) != 0) std::abort();
    return p;
  }();
  const std::string cmd = std::string(NAV_NAVIGATOR_EXE) + " match --quiet --map " + map +
                          " --gps " + kData + "/kubicka/00000000.gpx --route-out " +
                          "/tmp/navigator_bench_route.csv > /dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("navigator match failed");
  }
  state.SetLabel("navigator match, 1,500 fixes, map load included");
}
BENCHMARK(BM_MatchWholeProcess)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
