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
#include "nav/core/angles.hpp"
#include "nav/core/output_file.hpp"
#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "report_model.hpp"
#include "report_page.hpp"
#include "trace_observations.hpp"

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

struct MatchOptions {
  std::string map_path, gps_path, route_path;
  std::optional<std::string> points_path;
  std::size_t every = 1;
  bool use_heading = true;
  bool json = false;  ///< --json: the summary as one JSON object
  std::optional<std::string> report_path;
  mapmatch::MatchConfig cfg;
  gps::FixQualityConfig quality;
};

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
  if (auto r = args.number("radius")) o.cfg.search_radius_m = *r;
  if (auto s = args.number("sigma")) o.quality.default_sigma_m = *s;
  return o;
}

/// POINTS.csv: one row per kept fix with its match.
void writePoints(std::ostream& o, const gps::GpsTrace& trace, const maps::RoadNetwork& net,
                 const mapmatch::MatchResult& res, const std::vector<std::size_t>& fix_index) {
  o << "time_s,lat_deg,lon_deg,matched_lat_deg,matched_lon_deg,way_id,distance_m,confidence,"
       "candidates,piece\n";
  char buf[256];
  for (std::size_t k = 0; k < fix_index.size(); ++k) {
    const GpsFix& f = trace.fixes[fix_index[k]];
    const mapmatch::MatchedEpoch& m = res.epochs[k];
    if (m.matched) {
      const LatLon s = net.frame().reverse(m.snapped);
      std::snprintf(buf, sizeof(buf), "%.3f,%.8f,%.8f,%.8f,%.8f,%lld,%.2f,%.4f,%zu,%d\n", f.time_s,
                    f.lat_deg, f.lon_deg, s.lat_deg, s.lon_deg,
                    static_cast<long long>(net.edge(m.edge).way_id.value()), m.distance_m,
                    m.confidence, m.candidates, m.piece);
    } else {
      std::snprintf(buf, sizeof(buf), "%.3f,%.8f,%.8f,,,,,,0,\n", f.time_s, f.lat_deg, f.lon_deg);
    }
    o << buf;
  }
}

/// The summary's figures as one JSON object (`match --json`).
void printSummaryJson(const MatchOptions& opt, const gps::GpsTrace& trace,
                      const mapmatch::MatchResult& res, std::size_t kept, std::size_t matched,
                      double load_s, double match_s) {
  const gps::NmeaCounts& n = trace.nmea;
  const nlohmann::json j = {{"gps", opt.gps_path},
                            {"map", opt.map_path},
                            {"route_out", opt.route_path},
                            {"trace",
                             {{"format", trace.format},
                              {"fixes", trace.fixes.size()},
                              {"kept", kept},
                              {"skipped_invalid", trace.counts.skipped_invalid},
                              {"skipped_checksum", trace.counts.skipped_checksum},
                              {"skipped_no_fix", trace.counts.skipped_no_fix},
                              {"nmea_no_checksum", n.no_checksum},
                              {"nmea_not_nmea", n.not_nmea}}},
                            {"matched", matched},
                            {"pieces", res.pieces.size()},
                            {"breaks", res.breaks},
                            {"far_from_roads", res.unmatched},
                            {"map_load_s", load_s},
                            {"match_s", match_s},
                            {"fixes_per_s", static_cast<double>(kept) / std::max(match_s, 1e-9)}};
  std::cout << j.dump(2) << '\n';
}

/// The trace and its match for the report page.
MatchedTrace matchedTrace(const MatchOptions& opt, const gps::GpsTrace& trace,
                          const maps::MemoryRoadNetwork& net, const mapmatch::MatchResult& res,
                          const std::vector<std::size_t>& fix_index) {
  MatchedTrace t;
  t.title = opt.gps_path;
  for (std::size_t k = 0; k < res.epochs.size(); ++k) {
    const GpsFix& f = trace.fixes[fix_index[k]];
    const mapmatch::MatchedEpoch& m = res.epochs[k];
    t.fixes.push_back({f.lat_deg, f.lon_deg});
    t.times.push_back({f.time_s, m.matched ? m.confidence : kNaN});
    t.snapped.push_back(m.matched ? net.frame().reverse(m.snapped) : LatLon{kNaN, kNaN});
    if (m.matched) t.way_confidence.emplace_back(net.edge(m.edge).way_id.value(), m.confidence);
  }
  const auto nodes = mapmatch::routeNodes(net, res.pieces);
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (nodes[i].piece == nodes[i - 1].piece) {
      t.route.emplace_back(nodes[i - 1].node.value(), nodes[i].node.value());
    }
  }
  return t;
}

void printSummary(const MatchOptions& opt, const gps::GpsTrace& trace,
                  const mapmatch::MatchResult& res, std::size_t kept, double load_s,
                  double match_s) {
  std::size_t matched = 0;
  for (const auto& e : res.epochs) matched += e.matched ? 1 : 0;
  if (opt.json) {
    printSummaryJson(opt, trace, res, kept, matched, load_s, match_s);
    return;
  }
  std::printf("navigator match: %s on %s -> %s\n", opt.gps_path.c_str(), opt.map_path.c_str(),
              opt.route_path.c_str());
  std::printf(
      "trace: %s, %zu fixes kept of %zu; skipped: %zu invalid, %zu bad checksum, %zu "
      "without a fix\n",
      trace.format.c_str(), kept, trace.fixes.size(), trace.counts.skipped_invalid,
      trace.counts.skipped_checksum, trace.counts.skipped_no_fix);
  if (trace.format == "nmea" && (trace.nmea.no_checksum > 0 || trace.nmea.not_nmea > 0)) {
    std::printf("nmea: %zu sentences without a checksum (kept), %zu lines not NMEA (skipped)\n",
                trace.nmea.no_checksum, trace.nmea.not_nmea);
  }
  std::printf("matched %zu of %zu fixes in %zu pieces (%zu breaks, %zu far from every road)\n",
              matched, kept, res.pieces.size(), res.breaks, res.unmatched);
  std::printf("map load %.3f s, reading and matching %.3f s (%.0f fixes/s)\n", load_s, match_s,
              static_cast<double>(kept) / std::max(match_s, 1e-9));
}

}  // namespace

int runMatch(const Argv& argv) {
  Args args("match",
            {{"map", "MAP.gpkg", "road map made by navigator import; required"},
             {"gps", "TRACE", "GPS trace: .gpx, NMEA or drive log; required"},
             {"route-out", "ROUTE.csv", "matched route; required"},
             {"out", "POINTS.csv", "one row per fix with its match"},
             {"every", "N", "keep fixes 0, N, 2N, ... (default 1)"},
             {"radius", "M", "candidate search radius, metres (default 50)"},
             {"sigma", "M", "GPS 1-sigma when the trace gives no quality (default 5)"},
             {"no-heading", "", "do not compare the course with the road's bearing"},
             {"quiet", "", "no progress"},
             {"json", "", "print the summary as one JSON object"},
             {"report", "R.html", "also write an HTML page of the trace and its matched route"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const MatchOptions opt = readOptions(args);
  std::vector<std::string> outputs{opt.route_path};
  if (opt.points_path) outputs.push_back(*opt.points_path);
  if (opt.report_path) outputs.push_back(*opt.report_path);
  refuseOutputOverInput({opt.map_path, opt.gps_path}, outputs);
  const auto t0 = std::chrono::steady_clock::now();
  const maps::MemoryRoadNetwork net(maps::readGeoPackage(opt.map_path));
  const auto t1 = std::chrono::steady_clock::now();
  const gps::GpsTrace trace = gps::readGpsTrace(opt.gps_path);
  std::vector<std::size_t> fix_index;
  const std::vector<mapmatch::Observation> obs =
      traceObservations(trace, net, {opt.every, 0, opt.use_heading, opt.quality}, fix_index);
  const mapmatch::MatchResult res = mapmatch::matchTrace(net, obs, opt.cfg);
  const auto t2 = std::chrono::steady_clock::now();
  if (interrupted()) return interruptedExitStatus();
  const bool any = std::any_of(res.epochs.begin(), res.epochs.end(),
                               [](const mapmatch::MatchedEpoch& e) { return e.matched; });
  if (any) {
    OutputSet files;
    mapmatch::writeRouteCsv(files.add(opt.route_path).stream(),
                            mapmatch::routeNodes(net, res.pieces));
    if (opt.points_path)
      writePoints(files.add(*opt.points_path).stream(), trace, net, res, fix_index);
    if (opt.report_path) {
      writeReportHtml(files.add(*opt.report_path).stream(),
                      traceReport(matchedTrace(opt, trace, net, res, fix_index), net),
                      ReportOptions{opt.gps_path, opt.gps_path, {}, {}, {}, {}, {}, {}, {}});
    }
    files.commitAll();
    summaryToStandardErrorIfStreamed(outputs);
  }
  printSummary(opt, trace, res, obs.size(), std::chrono::duration<double>(t1 - t0).count(),
               std::chrono::duration<double>(t2 - t1).count());
  if (!any) {
    std::cerr << "navigator match: nothing matched: no output written\n";
    return 1;
  }
  return 0;
}

}  // namespace nav::cli
