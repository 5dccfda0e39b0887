// navigator import --osm IN --out MAP.gpkg: builds the road map from OpenStreetMap.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/output_file.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/osm_import.hpp"
#include "progress.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator import --osm IN --out MAP.gpkg [--include-service] [--quiet]\n"
    "\n"
    "Builds the road map from OpenStreetMap (.osm.pbf, .osm, .osm.gz, .osm.bz2): the roads a car\n"
    "can drive (motorway to living_street and the *_link classes; service with\n"
    "--include-service), split at intersections, every OSM node id kept, one-way rules, road\n"
    "class, name, maxspeed and turn restrictions. Writes an OGC GeoPackage that QGIS and GDAL\n"
    "open as is (layer `roads`, EPSG:4326, R-tree index), atomically: a failed or interrupted\n"
    "import, or an extract without a drivable road (exit 1), leaves no file.\n"
    "\n";

struct Interrupted {};

/// The summary: text, or one JSON object with the same figures (--json).
void printImportSummary(const std::string& in, const std::string& out,
                        const maps::OsmImportStats& stats, const maps::RoadNetworkData& data,
                        double read_s, double write_s, bool json) {
  double length_km = 0.0;
  for (const auto& r : data.roads) length_km += r.length_m / 1000.0;
  if (json) {
    const nlohmann::json j = {{"osm", in},
                              {"out", out},
                              {"nodes_read", stats.nodes_read},
                              {"ways_read", stats.ways_read},
                              {"drivable_ways", stats.drivable_ways},
                              {"roads", stats.roads},
                              {"length_km", length_km},
                              {"turn_restrictions", stats.restrictions},
                              {"turn_restrictions_skipped", stats.restrictions_skipped},
                              {"missing_nodes", stats.missing_nodes},
                              {"read_s", read_s},
                              {"write_s", write_s}};
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("navigator import: %s -> %s\n", in.c_str(), out.c_str());
  std::printf("read: %zu nodes, %zu ways (%zu drivable) in %.2f s: %.0f nodes/s\n",
              stats.nodes_read, stats.ways_read, stats.drivable_ways, read_s,
              static_cast<double>(stats.nodes_read) / std::max(read_s, 1e-9));
  std::printf(
      "roads: %zu (%.1f km), turn restrictions: %zu (%zu skipped: via ways or unknown "
      "kinds), way nodes outside the extract: %zu\n",
      stats.roads, length_km, stats.restrictions, stats.restrictions_skipped, stats.missing_nodes);
  std::printf("written in %.2f s\n", write_s);
}

}  // namespace

int runImport(const Argv& argv) {
  Args args("import",
            {{"osm", "IN", "OpenStreetMap input; required"},
             {"out", "MAP.gpkg", "the map to write; required"},
             {"include-service", "", "also keep highway=service roads"},
             {"quiet", "", "no progress line"},
             {"json", "", "print the summary as one JSON object"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const std::string in = args.required("osm");
  if (in == "-") {
    throw UsageError(
        "--osm -: import reads a file, its format told by its name (.osm.pbf, .osm, .osm.gz, "
        ".osm.bz2); save standard input to such a file first");
  }
  const std::string out = args.required("out");
  refuseOutputOverInput({in}, {out});
  maps::OsmImportOptions opt;
  opt.include_service = args.has("include-service");
  const auto t0 = std::chrono::steady_clock::now();
  maps::OsmImportStats stats;
  maps::RoadNetworkData data;
  {
    Progress progress("navigator import: reading", args.has("quiet"));
    try {
      data = maps::importOsm(in, opt, stats, [&](double f) {
        if (interrupted()) throw Interrupted{};
        progress.update(f);
      });
    } catch (const Interrupted&) {
      return interruptedExitStatus();
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (interrupted()) return interruptedExitStatus();
  if (stats.roads == 0) {
    std::cerr << "navigator import: no drivable road in " << in << ": no map written\n";
    return 1;
  }
  try {
    maps::writeGeoPackage(out, data, in, [] { return interrupted(); });
  } catch (const maps::WriteStopped&) {
    return interruptedExitStatus();
  }
  const auto t2 = std::chrono::steady_clock::now();
  const double read_s = std::chrono::duration<double>(t1 - t0).count();
  const double write_s = std::chrono::duration<double>(t2 - t1).count();
  printImportSummary(in, out, stats, data, read_s, write_s, args.has("json"));
  return 0;
}

}  // namespace nav::cli
