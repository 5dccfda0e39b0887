// navigator match: map-matches a plain GPS trace (GPX, NMEA or a drive log).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/angles.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator match --map MAP.gpkg --gps TRACE --route-out ROUTE.csv [OPTIONS]\n"
    "\n"
    "Map-matches a GPS trace: GPX 1.0/1.1, NMEA 0183 (GGA + RMC, checksums verified) or a drive\n"
    "log (CSV v1; its speed or odometer then gives the distance the car moved between fixes).\n"
    "A hidden Markov model (Newson & Krumm) decoded with Viterbi; the course, when known, is\n"
    "compared with the road's bearing. Writes ROUTE.csv (osm_node_id,piece) and, with --out,\n"
    "one row per fix. A bad file exits 2 with its line; a bad fix is skipped and counted.\n"
    "\n";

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
             {"quiet", "", "no progress"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const std::string map_path = args.required("map");
  const std::string gps_path = args.required("gps");
  const std::string route_path = args.required("route-out");
  const auto every = static_cast<std::size_t>(args.number("every").value_or(1.0));
  if (every < 1) throw UsageError("option --every must be at least 1");
  mapmatch::MatchConfig cfg;
  if (auto r = args.number("radius")) cfg.search_radius_m = *r;
  gps::FixQualityConfig quality;
  if (auto s = args.number("sigma")) quality.default_sigma_m = *s;

  const auto t0 = std::chrono::steady_clock::now();
  const maps::MemoryRoadNetwork net(maps::readGeoPackage(map_path));
  const auto t1 = std::chrono::steady_clock::now();
  const gps::GpsTrace trace = gps::readGpsTrace(gps_path);
  std::vector<mapmatch::Observation> obs;
  std::vector<std::size_t> fix_index;
  for (std::size_t i = 0; i < trace.fixes.size(); i += every) {
    const GpsFix& f = trace.fixes[i];
    mapmatch::Observation o;
    o.time_s = f.time_s;
    o.position = net.frame().forward({f.lat_deg, f.lon_deg});
    o.sigma_m = gps::horizontalSigmaM(f, quality);
    if (!args.has("no-heading") && std::isfinite(f.course_deg) && f.speed_mps >= 3.0) {
      o.heading_rad = degToRad(f.course_deg);
    }
    // The car's own motion since the previous kept fix: odometer distance and gyro turn.
    if (i > 0) {
      double odo = 0.0, turn = 0.0;
      for (std::size_t k = i + 1 - std::min(i, every); k <= i; ++k) {
        odo += trace.odometer_step_m[k];
        turn += trace.turn_step_deg[k];
      }
      o.distance_since_prev_m = odo;
      o.turn_since_prev_rad = degToRad(turn);
    }
    obs.push_back(o);
    fix_index.push_back(i);
  }
  if (!args.has("no-heading")) mapmatch::deriveCourses(obs, {});
  const mapmatch::MatchResult res = mapmatch::matchTrace(net, obs, cfg);
  const auto t2 = std::chrono::steady_clock::now();
  if (interrupted()) return kExitInterrupted;

  {
    AtomicOutputFile out(route_path);
    mapmatch::writeRouteCsv(out.stream(), mapmatch::routeNodes(net, res.pieces));
    out.commit();
  }
  if (auto points = args.value("out")) {
    AtomicOutputFile out(*points);
    auto& o = out.stream();
    o << "time_s,lat_deg,lon_deg,matched_lat_deg,matched_lon_deg,way_id,distance_m,confidence,"
         "candidates,piece\n";
    char buf[256];
    for (std::size_t k = 0; k < obs.size(); ++k) {
      const GpsFix& f = trace.fixes[fix_index[k]];
      const mapmatch::MatchedEpoch& m = res.epochs[k];
      if (m.matched) {
        const LatLon s = net.frame().reverse(m.snapped);
        std::snprintf(buf, sizeof(buf), "%.3f,%.8f,%.8f,%.8f,%.8f,%lld,%.2f,%.4f,%zu,%d\n",
                      f.time_s, f.lat_deg, f.lon_deg, s.lat_deg, s.lon_deg,
                      static_cast<long long>(net.edge(m.edge).way_id.value()), m.distance_m,
                      m.confidence, m.candidates, m.piece);
      } else {
        std::snprintf(buf, sizeof(buf), "%.3f,%.8f,%.8f,,,,,,0,\n", f.time_s, f.lat_deg, f.lon_deg);
      }
      o << buf;
    }
    out.commit();
  }
  const double load_s = std::chrono::duration<double>(t1 - t0).count();
  const double match_s = std::chrono::duration<double>(t2 - t1).count();
  std::size_t matched = 0;
  for (const auto& e : res.epochs) matched += e.matched ? 1 : 0;
  std::printf("navigator match: %s on %s -> %s\n", gps_path.c_str(), map_path.c_str(),
              route_path.c_str());
  std::printf(
      "trace: %s, %zu fixes kept of %zu; skipped: %zu invalid, %zu bad checksum, %zu "
      "without a fix\n",
      trace.format.c_str(), obs.size(), trace.fixes.size(), trace.counts.skipped_invalid,
      trace.counts.skipped_checksum, trace.counts.skipped_no_fix);
  std::printf("matched %zu of %zu fixes in %zu pieces (%zu breaks, %zu far from every road)\n",
              matched, obs.size(), res.pieces.size(), res.breaks, res.unmatched);
  std::printf("map load %.3f s, reading and matching %.3f s (%.0f fixes/s)\n", load_s, match_s,
              static_cast<double>(obs.size()) / std::max(match_s, 1e-9));
  if (matched == 0) {
    std::cerr << "navigator match: nothing matched\n";
    return 1;
  }
  return 0;
}

}  // namespace nav::cli
