// Road map: import throughput, load time and memory, nearest-edge and bounded-route latency.
// Release build; data from tests/data.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdlib>
#include <random>

#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav/maps/osm_import.hpp"
#include "nav/maps/router.hpp"

namespace {
using namespace nav;
using namespace nav::maps;

const std::string kMonacoPbf = std::string(NAV_TEST_DATA_DIR) + "/osm/monaco.osm.pbf";

const std::string& monacoMap() {
  static const std::string path = [] {
    // Imported by a separate process, so that this one's memory is the loaded map's alone.
    const std::string p = "/tmp/navigator_bench_monaco.gpkg";
    const std::string cmd = std::string(NAV_NAVIGATOR_EXE) + " import --quiet --osm " + kMonacoPbf +
                            " --out " + p + " > /dev/null";
    if (std::system(cmd.c_str()) != 0) std::abort();
    return p;
  }();
  return path;
}

const MemoryRoadNetwork& monaco() {
  static const MemoryRoadNetwork net(readGeoPackage(monacoMap()));
  return net;
}

double maxRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void BM_LoadMonacoMap(benchmark::State& state) {
  const std::string& path = monacoMap();
  for (auto _ : state) {
    const MemoryRoadNetwork net(readGeoPackage(path));
    benchmark::DoNotOptimize(net.edgeCount());
  }
  state.counters["graph_MiB"] = static_cast<double>(monaco().memoryBytes()) / (1024.0 * 1024.0);
  // Peak of this process so far: the benchmark library plus loading the map (nothing imported).
  state.counters["process_max_rss_MiB"] = maxRssMiB();
  state.SetLabel("GeoPackage read + graph + R-tree");
}
BENCHMARK(BM_LoadMonacoMap)->Unit(benchmark::kMillisecond);

std::vector<EastNorth> queryPoints(const MemoryRoadNetwork& net, std::size_t n) {
  std::mt19937_64 rng(1);
  std::vector<EastNorth> pts;
  std::uniform_int_distribution<std::uint32_t> pick(
      0, static_cast<std::uint32_t>(net.edgeCount() - 1));
  std::normal_distribution<double> jitter(0.0, 10.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto g = net.geometry(EdgeIndex(pick(rng)));
    pts.push_back({g[0].east_m + jitter(rng), g[0].north_m + jitter(rng)});
  }
  return pts;
}

void BM_NearestEdges50m(benchmark::State& state) {
  const MemoryRoadNetwork& net = monaco();
  const auto pts = queryPoints(net, 1024);
  std::vector<EdgeProjection> out;
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    net.nearestEdges(pts[i++ & 1023], 50.0, out);
    found += out.size();
  }
  state.counters["candidates"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_NearestEdges50m);

void BM_BoundedRoute(benchmark::State& state) {
  const MemoryRoadNetwork& net = monaco();
  const double bound = static_cast<double>(state.range(0));
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<std::uint32_t> pick(
      0, static_cast<std::uint32_t>(net.edgeCount() - 1));
  // Targets within 70 % of the bound (as the crow flies) of the source: most are reachable.
  std::vector<std::pair<EdgePosition, EdgePosition>> pairs;
  std::vector<EdgeProjection> near;
  while (pairs.size() < 256) {
    const EdgeIndex src(pick(rng));
    net.nearestEdges(net.geometry(src)[0], 0.7 * bound, near);
    if (near.empty()) continue;
    const EdgeProjection& dst = near[rng() % near.size()];
    pairs.push_back({{src, 0.0}, {dst.edge, dst.offset_m}});
  }
  Router router(net);
  RouteResult r;
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ & 255];
    found += router.route(a, b, {bound}, r) ? 1 : 0;
  }
  state.counters["found_frac"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
  state.SetLabel("Monaco, targets within 0.7 x bound of the source");
}
BENCHMARK(BM_BoundedRoute)->Arg(200)->Arg(2000);

void BM_ImportMonaco(benchmark::State& state) {
  OsmImportStats stats;
  for (auto _ : state) {
    benchmark::DoNotOptimize(importOsm(kMonacoPbf, {}, stats));
  }
  state.counters["osm_nodes_per_s"] = benchmark::Counter(
      static_cast<double>(stats.nodes_read) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.SetLabel("monaco.osm.pbf, 180k nodes, read + split (no write)");
}
BENCHMARK(BM_ImportMonaco)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
