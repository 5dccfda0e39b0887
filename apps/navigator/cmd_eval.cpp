// navigator eval: route mismatch and accuracy of a matched route against ground truth.
#include <GeographicLib/Geodesic.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/route_score.hpp"
#include "nav/maps/geopackage.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator eval --route ROUTE.csv --gt-route GT.csv --map MAP.gpkg [--json]\n"
    "\n"
    "Scores a matched route (osm_node_id,piece) against a ground-truth route\n"
    "(from_node_id,to_node_id): directed consecutive node pairs compared as sets, weighted by\n"
    "their length on the map. Route mismatch (Newson & Krumm 2009) = (truth not matched +\n"
    "matched not in truth) / truth; route accuracy = common / max(truth, matched).\n"
    "\n";

}  // namespace

int runEval(const Argv& argv) {
  Args args("eval",
            {{"route", "ROUTE.csv", "matched route; required"},
             {"gt-route", "GT.csv", "ground-truth route; required"},
             {"map", "MAP.gpkg", "road map the routes refer to; required"},
             {"json", "", "print the scores as JSON"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const auto matched = readRouteCsv(args.required("route"));
  const auto truth = readTruthRouteCsv(args.required("gt-route"));
  const maps::RoadNetworkData map = maps::readGeoPackage(args.required("map"));
  std::map<Segment, double> lengths;
  const auto& geod = GeographicLib::Geodesic::WGS84();
  for (const auto& r : map.roads) {
    for (std::size_t i = 1; i < r.points.size(); ++i) {
      double s12 = 0.0;
      geod.Inverse(r.points[i - 1].lat_deg, r.points[i - 1].lon_deg, r.points[i].lat_deg,
                   r.points[i].lon_deg, s12);
      lengths[{r.node_ids[i - 1].value(), r.node_ids[i].value()}] = s12;
      lengths[{r.node_ids[i].value(), r.node_ids[i - 1].value()}] = s12;
    }
  }
  const RouteScore s = scoreRoute(truth, matched, [&](const Segment& seg) {
    auto it = lengths.find(seg);
    return it == lengths.end() ? std::nan("") : it->second;
  });
  if (args.has("json")) {
    std::printf(
        "{\"route_accuracy\": %.6f, \"route_mismatch\": %.6f, \"truth_m\": %.2f, "
        "\"matched_m\": %.2f, \"common_m\": %.2f, \"missing_m\": %.2f, \"extra_m\": %.2f, "
        "\"truth_segments\": %zu, \"matched_segments\": %zu, \"unknown_segments\": %zu}\n",
        s.accuracy(), s.mismatch(), s.truth_m, s.matched_m, s.common_m, s.missing_m, s.extra_m,
        s.truth_segments, s.matched_segments, s.unknown_segments);
  } else {
    std::printf("route accuracy: %.4f\nroute mismatch: %.4f\n", s.accuracy(), s.mismatch());
    std::printf(
        "truth %.1f m (%zu segments), matched %.1f m (%zu segments), common %.1f m, "
        "missing %.1f m, extra %.1f m\n",
        s.truth_m, s.truth_segments, s.matched_m, s.matched_segments, s.common_m, s.missing_m,
        s.extra_m);
    if (s.unknown_segments > 0) {
      std::printf("segments not on the map (not weighed): %zu\n", s.unknown_segments);
    }
  }
  return 0;
}

}  // namespace nav::cli
