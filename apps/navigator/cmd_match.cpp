// navigator match: map-matches a plain GPS trace (GPX, NMEA or a drive log).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "map_area.hpp"
#include "match_config.hpp"
#include "match_job.hpp"
#include "nav/core/angles.hpp"
#include "nav/core/output_file.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "report_model.hpp"
#include "report_page.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator match --map MAP.gpkg --gps TRACE --route-out ROUTE.csv [OPTIONS]\n"
    "\n"
    "Map-matches a GPS trace: GPX 1.0/1.1, NMEA 0183 (sentences grouped by epoch, any order and\n"
    "talker; a gpspipe -r capture too) or a drive log (CSV v1; its speed or odometer then gives\n"
    "the distance the car moved between fixes). TRACE may be - (standard input).\n"
    "A hidden Markov model (Newson & Krumm) decoded with Viterbi; the course, when known, is\n"
    "compared with the road's bearing. Writes ROUTE.csv (osm_node_id,piece) and, with --out,\n"
    "one row per fix. A bad file exits 2 with its line; a bad fix is skipped and counted.\n"
    "\n";

MatchOptions readOptions(const Args& args) {
  MatchOptions o;
  o.map_path = args.required("map");
  o.gps_path = args.required("gps");
  o.route_path = args.required("route-out");
  o.points_path = args.value("out");
  const double every = args.number("every").value_or(1.0);
  if (every < 1.0) throw UsageError("option --every must be at least 1");
  o.every = static_cast<std::size_t>(every);
  o.use_heading = !args.has("no-heading");
  o.json = args.has("json");
  o.report_path = args.value("report");
  o.gt_route_path = args.value("gt-route");
  if (o.gt_route_path && !o.report_path) {
    throw UsageError(
        "navigator match: --gt-route draws on the report: give --report too (see "
        "navigator match --help)");
  }
  if (auto m = args.value("map-load")) o.map_load = parseMapLoad(*m);
  if (auto c = args.value("config")) o.cfg = readMatchConfig(*c);
  if (auto r = args.number("radius")) o.cfg.candidates.search_radius_m = *r;
  if (auto s = args.number("sigma")) o.quality.default_sigma_m = *s;
  return o;
}

/// The summary as text, from the figures of the JSON one.
void printSummary(const nlohmann::json& j) {
  const nlohmann::json& t = j["trace"];
  std::printf("navigator match: %s on %s -> %s\n", j["gps"].get<std::string>().c_str(),
              j["map"].get<std::string>().c_str(), j["route_out"].get<std::string>().c_str());
  std::printf(
      "trace: %s, %zu fixes kept of %zu; skipped: %zu invalid, %zu bad checksum, %zu "
      "without a fix\n",
      t["format"].get<std::string>().c_str(), t["kept"].get<std::size_t>(),
      t["fixes"].get<std::size_t>(), t["skipped_invalid"].get<std::size_t>(),
      t["skipped_checksum"].get<std::size_t>(), t["skipped_no_fix"].get<std::size_t>());
  const auto no_checksum = t["nmea_no_checksum"].get<std::size_t>();
  const auto not_nmea = t["nmea_not_nmea"].get<std::size_t>();
  if (t["format"] == "nmea" && (no_checksum > 0 || not_nmea > 0)) {
    std::printf("nmea: %zu sentences without a checksum (kept), %zu lines not NMEA (skipped)\n",
                no_checksum, not_nmea);
  }
  const auto pieces = j["pieces"].get<std::size_t>();
  const auto breaks = j["breaks"].get<std::size_t>();
  std::printf(
      "matched %zu of %zu fixes in %zu piece%s (%zu break%s, %zu far from every road, %zu "
      "off the road)\n",
      j["matched"].get<std::size_t>(), t["kept"].get<std::size_t>(), pieces, pieces == 1 ? "" : "s",
      breaks, breaks == 1 ? "" : "s", j["far_from_roads"].get<std::size_t>(),
      j["off_road"].get<std::size_t>());
  std::printf("map load %.3f s (%zu roads), reading and matching %.3f s (%.0f fixes/s)\n",
              j["map_load_s"].get<double>(), j["map_roads"].get<std::size_t>(),
              j["match_s"].get<double>(), j["fixes_per_s"].get<double>());
}

}  // namespace

int runMatch(const Argv& argv) {
  Args args("match",
            {{"map", "MAP.gpkg", "road map made by navigator import; required"},
             {"map-load", "auto|whole|area",
              "area: only the roads around the trace; auto (default): area for maps of 32 MiB "
              "or more"},
             {"gps", "TRACE", "GPS trace: .gpx, NMEA or drive log; required"},
             {"route-out", "ROUTE.csv", "matched route; required"},
             {"out", "POINTS.csv", "one row per fix with its match"},
             {"every", "N", "keep fixes 0, N, 2N, ... (default 1)"},
             {"config", "FILE", "matcher settings: the map.match.* keys of a run config file"},
             {"radius", "M", "candidate search radius, metres (default 50)"},
             {"sigma", "M", "GPS 1-sigma when the trace gives no quality (default 5)"},
             {"no-heading", "", "do not compare the course with the road's bearing"},
             {"quiet", "", "no progress"},
             {"json", "", "print the summary as one JSON object"},
             {"report", "R.html",
              "also write an HTML page of the match for evaluators: fixes, snapped points, route "
              "by confidence, breaks, off-road fixes, distance and confidence over time"},
             {"gt-route", "GT.csv",
              "with --report: the ground-truth route (from_node_id,to_node_id); its missed and "
              "extra stretches are drawn and listed with their lengths"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const MatchOptions opt = readOptions(args);
  std::vector<std::string> outputs{opt.route_path};
  if (opt.points_path) outputs.push_back(*opt.points_path);
  if (opt.report_path) outputs.push_back(*opt.report_path);
  std::vector<std::string> inputs{opt.map_path, opt.gps_path};
  if (opt.gt_route_path) inputs.push_back(*opt.gt_route_path);
  refuseOutputOverInput(inputs, outputs);
  const MatchOutcome out = executeMatch(opt, [&](const gps::GpsTrace& trace) {
    std::vector<LatLon> where;
    if (readsByArea(opt.map_path, opt.map_load)) {
      for (const GpsFix& f : trace.fixes) where.push_back({f.lat_deg, f.lon_deg});
    }
    auto map = loadMapFor(opt.map_path, opt.map_load, where);
    for (const GpsFix& f : trace.fixes) {
      if (checkGpsFix(f) != SampleCheck::kOk) continue;
      requireMapCovers(opt.map_path, *map, {f.lat_deg, f.lon_deg}, "trace");  // run's rule
      break;
    }
    return map;
  });
  if (out.interrupted) return interruptedExitStatus();
  if (out.matched_any) summaryToStandardErrorIfStreamed(outputs);
  if (opt.json) {
    std::cout << out.summary.dump(2) << '\n';
  } else {
    printSummary(out.summary);
  }
  if (!out.matched_any) {
    std::cerr << "navigator match: nothing matched: no output written\n";
    return 1;
  }
  return 0;
}

}  // namespace nav::cli
