// One `navigator match` on a loaded map (match_job.hpp).
#include "match_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "interrupt.hpp"
#include "match_report_page.hpp"
#include "nav/core/angles.hpp"
#include "nav/core/output_file.hpp"
#include "nav/core/route_score.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "report_model.hpp"
#include "trace_observations.hpp"

namespace nav::cli {
namespace {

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
nlohmann::json summaryJson(const MatchOptions& opt, const gps::GpsTrace& trace,
                           const mapmatch::MatchResult& res, std::size_t map_roads,
                           std::size_t kept, double load_s, double match_s) {
  std::size_t matched = 0;
  for (const auto& e : res.epochs) matched += e.matched ? 1 : 0;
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
                            {"off_road", res.offroad},
                            {"map_load_s", load_s},
                            {"map_roads", map_roads},
                            {"over_budget", res.over_budget},
                            {"window_peak_epochs", res.window_peak_epochs},
                            {"match_s", match_s},
                            {"fixes_per_s", static_cast<double>(kept) / std::max(match_s, 1e-9)}};
  return j;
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
    t.distance_m.push_back(m.matched ? m.distance_m : kNaN);
    t.candidates.push_back(static_cast<double>(m.candidates));
    t.off_road.push_back(!m.matched);
    t.piece.push_back(m.piece);
    if (m.matched) t.way_confidence.emplace_back(net.edge(m.edge).way_id.value(), m.confidence);
  }
  const auto nodes = mapmatch::routeNodes(net, res.pieces);
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (nodes[i].piece == nodes[i - 1].piece) {
      t.route.emplace_back(nodes[i - 1].node.value(), nodes[i].node.value());
    }
  }
  if (opt.gt_route_path) t.truth = readTruthRouteCsv(*opt.gt_route_path);
  return t;
}

}  // namespace

MatchOutcome executeMatch(const MatchOptions& opt, const MapForTrace& map_for) {
  const gps::GpsTrace trace = gps::readGpsTrace(opt.gps_path);
  const auto t0 = std::chrono::steady_clock::now();
  const std::shared_ptr<const maps::MemoryRoadNetwork> map = map_for(trace);
  const maps::MemoryRoadNetwork& net = *map;
  const auto t1 = std::chrono::steady_clock::now();
  const double load_s = std::chrono::duration<double>(t1 - t0).count();
  std::vector<std::size_t> fix_index;
  const std::vector<mapmatch::Observation> obs =
      traceObservations(trace, net, {opt.every, 0, opt.use_heading, opt.quality}, fix_index);
  const mapmatch::MatchResult res = mapmatch::matchTrace(net, obs, opt.cfg);
  const auto t2 = std::chrono::steady_clock::now();
  MatchOutcome out;
  if (interrupted()) {
    out.interrupted = true;
    return out;
  }
  out.matched_any = std::any_of(res.epochs.begin(), res.epochs.end(),
                                [](const mapmatch::MatchedEpoch& e) { return e.matched; });
  if (out.matched_any) {
    OutputSet files;
    mapmatch::writeRouteCsv(files.add(opt.route_path).stream(),
                            mapmatch::routeNodes(net, res.pieces));
    if (opt.points_path)
      writePoints(files.add(*opt.points_path).stream(), trace, net, res, fix_index);
    if (opt.report_path) {
      writeMatchReportHtml(files.add(*opt.report_path).stream(),
                           traceReport(matchedTrace(opt, trace, net, res, fix_index), net),
                           summaryJson(opt, trace, res, net.roadCount(), obs.size(), load_s,
                                       std::chrono::duration<double>(t2 - t1).count()));
    }
    files.commitAll();
  }
  out.summary = summaryJson(opt, trace, res, net.roadCount(), obs.size(), load_s,
                            std::chrono::duration<double>(t2 - t1).count());
  return out;
}

}  // namespace nav::cli
