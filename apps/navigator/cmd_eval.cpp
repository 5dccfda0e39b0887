// navigator eval: route mismatch and accuracy of a matched route against ground truth, and the
// heading, position and outage-drift scores of a track against a drive log's truth columns.
#include <GeographicLib/Geodesic.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/route_score.hpp"
#include "nav/core/track_reader.hpp"
#include "nav/core/track_score.hpp"
#include "nav/maps/geopackage.hpp"
#include "score_print.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator eval --route ROUTE.csv --gt-route GT.csv --map MAP.gpkg [--json]\n"
    "       navigator eval --track TRACK.csv --drive DRIVE.csv [--outage A:B] [--json]\n"
    "\n"
    "Route: scores a matched route (osm_node_id,piece) against a ground-truth route\n"
    "(from_node_id,to_node_id): directed consecutive node pairs compared as sets, weighted by\n"
    "their length on the map. Route mismatch (Newson & Krumm 2009) = (truth not matched +\n"
    "matched not in truth) / truth; route accuracy = common / max(truth, matched).\n"
    "Track: scores a TRACK.csv against the truth columns of the drive log it came from, at\n"
    "every truth instant with the track row in force then (the latest at or before it): heading\n"
    "error after --score-after seconds, position error, and the drift over each --outage.\n"
    "Both pairs may be given at once.\n"
    "\n";

std::string statsJson(const ErrorStats& s) {
  char buf[192];
  std::snprintf(buf, sizeof(buf),
                "{\"rms\": %.6f, \"median\": %.6f, \"p95\": %.6f, \"max\": %.6f, \"count\": %zu}",
                s.rms, s.median, s.p95, s.max, s.count);
  return buf;
}

/// Track scores: the drive's truth instants against the track row in force at each.
std::string evalTrack(const Args& args, bool json) {
  std::vector<std::pair<double, double>> outages;
  for (const auto& r : args.values("outage")) outages.push_back(parseRange("outage", r));
  TrackScorer scorer(args.number("score-after").value_or(120.0), outages);
  TrackCsvReader track(args.required("track"));
  DriveLogReader drive(args.required("drive"));
  TrackRow current, ahead;
  bool have_current = false, have_ahead = track.next(ahead);
  DriveLogRow row;
  std::size_t truth_rows = 0;
  while (drive.next(row)) {
    const bool has_heading = row.has(DriveColumn::kTrueHeading);
    const bool has_position = row.has(DriveColumn::kTrueLat);
    if (!has_heading && !has_position) continue;
    const double t = row.time_s();
    while (have_ahead && ahead.time_s <= t + 1e-9) {
      current = ahead;
      have_current = true;
      have_ahead = track.next(ahead);
    }
    if (!have_current) continue;  // truth before the track starts
    ++truth_rows;
    if (has_heading)
      scorer.addHeading(t, current.heading_deg, row.value(DriveColumn::kTrueHeading));
    if (has_position) {
      scorer.addPosition(t, {current.lat_deg, current.lon_deg},
                         {row.value(DriveColumn::kTrueLat), row.value(DriveColumn::kTrueLon)});
    }
  }
  const ErrorStats h = scorer.heading(), p = scorer.position();
  if (truth_rows == 0) {
    throw InputError(args.required("drive"), 0,
                     "no truth columns (true_heading_deg, true_lat_deg/true_lon_deg) at the "
                     "track's times: nothing to score");
  }
  if (!json) {
    printErrorStats("", "heading error", h, "deg");
    printErrorStats("", "position error", p, "m");
    for (const OutageDrift& d : scorer.outages()) printOutageDrift("", d);
    return {};
  }
  std::string out = "\"heading_error_deg\": " + statsJson(h) +
                    ", \"position_error_m\": " + statsJson(p) + ", \"outages\": [";
  for (std::size_t i = 0; i < scorer.outages().size(); ++i) {
    const OutageDrift& d = scorer.outages()[i];
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "%s{\"start_s\": %.3f, \"end_s\": %.3f, \"distance_m\": %.2f, "
                  "\"end_error_m\": %.3f, \"drift_fraction\": %.6f, \"worst_error_m\": %.3f}",
                  i ? ", " : "", d.start_s, d.end_s, d.distance_m, d.end_error_m, d.driftFraction(),
                  d.worst_error_m);
    out += buf;
  }
  return out + "]";
}

/// Route scores as text, or as JSON members.
std::string evalRoute(const Args& args, bool json) {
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
  if (json) {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "\"route_accuracy\": %.6f, \"route_mismatch\": %.6f, \"truth_m\": %.2f, "
                  "\"matched_m\": %.2f, \"common_m\": %.2f, \"missing_m\": %.2f, \"extra_m\": "
                  "%.2f, \"truth_segments\": %zu, \"matched_segments\": %zu, "
                  "\"unknown_segments\": %zu",
                  s.accuracy(), s.mismatch(), s.truth_m, s.matched_m, s.common_m, s.missing_m,
                  s.extra_m, s.truth_segments, s.matched_segments, s.unknown_segments);
    return buf;
  }
  std::printf("route accuracy: %.4f\nroute mismatch: %.4f\n", s.accuracy(), s.mismatch());
  std::printf(
      "truth %.1f m (%zu segments), matched %.1f m (%zu segments), common %.1f m, "
      "missing %.1f m, extra %.1f m\n",
      s.truth_m, s.truth_segments, s.matched_m, s.matched_segments, s.common_m, s.missing_m,
      s.extra_m);
  if (s.unknown_segments > 0) {
    std::printf("segments not on the map (not weighed): %zu\n", s.unknown_segments);
  }
  return {};
}

}  // namespace

int runEval(const Argv& argv) {
  Args args("eval",
            {{"route", "ROUTE.csv", "matched route"},
             {"gt-route", "GT.csv", "ground-truth route"},
             {"map", "MAP.gpkg", "road map the routes refer to"},
             {"track", "TRACK.csv", "estimated track (navigator run --out)"},
             {"drive", "DRIVE.csv", "the drive log with truth columns the track came from"},
             {"outage", "A:B", "GPS outage to report the drift over (may repeat)", true},
             {"score-after", "S", "heading error counts from S seconds (default 120)"},
             {"json", "", "print the scores as one JSON object"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const bool route = args.has("route") || args.has("gt-route");
  const bool track = args.has("track") || args.has("drive");
  if (!route && !track) {
    throw UsageError("give --route, --gt-route and --map, or --track and --drive (or both)");
  }
  const bool json = args.has("json");
  std::string members;
  if (route) members += evalRoute(args, json);
  if (track) {
    const std::string t = evalTrack(args, json);
    if (json) members += (members.empty() ? "" : ", ") + t;
  }
  if (json) std::printf("{%s}\n", members.c_str());
  return 0;
}

}  // namespace nav::cli
