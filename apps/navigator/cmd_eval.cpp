// navigator eval: route mismatch and accuracy of a matched route against ground truth, and the
// heading, position and outage-drift scores of a track against a drive log's truth columns.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "eval_every.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/route_score.hpp"
#include "nav/core/track_reader.hpp"
#include "nav/core/track_score.hpp"
#include "nav/mapmatch/route_eval.hpp"
#include "nav/maps/geopackage.hpp"
#include "score_print.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator eval --route ROUTE.csv --gt-route GT.csv --map MAP.gpkg [--json]\n"
    "       navigator eval --track TRACK.csv --drive DRIVE.csv [--outage A:B] [--json]\n"
    "       navigator eval --map MAP.gpkg --gps TRACE --gt-route GT.csv --every 1,10,30,60\n"
    "\n"
    "Sampling: matches the trace keeping every N-th fix, from each starting offset 0..N-1, and\n"
    "prints per interval the mean and the worst route accuracy and mismatch; the truth is cut\n"
    "for each run from its segment nearest the first kept fix to its segment nearest the last.\n"
    "Route: scores a matched route (osm_node_id,piece) against a ground-truth route\n"
    "(from_node_id,to_node_id): directed consecutive node pairs compared as sets, weighted by\n"
    "their length on the map. Route mismatch (Newson & Krumm 2009) = (truth not matched +\n"
    "matched not in truth) / truth; route accuracy = common / max(truth, matched).\n"
    "Track: scores a TRACK.csv against the truth columns of the drive log it came from, at\n"
    "every truth instant with the track row in force then (the latest at or before it): heading\n"
    "error after --score-after seconds (where the speed is at least --min-speed-mps), position\n"
    "error, the drift over each --outage, and the consistency of the track's reported\n"
    "uncertainty: the share of instants whose error is within 1, 2 and 3 heading_sd_deg or\n"
    "pos_sd_m (from --consistency-after seconds).\n"
    "Both pairs may be given at once.\n"
    "\n";

ScoringOptions scoringOptions(const Args& args) {
  ScoringOptions o;
  for (const auto& r : args.values("outage")) o.outages.push_back(parseRange("outage", r));
  o.heading_after_s = args.number("score-after").value_or(120.0);
  o.min_speed_mps = args.number("min-speed-mps").value_or(0.0);
  o.consistency_after_s = args.number("consistency-after").value_or(30.0);
  return o;
}

/// Feeds every truth instant of the drive, with the track row in force then, to `scorer`.
/// Returns the number of truth instants scored.
std::size_t scoreTrack(const Args& args, TrackScorer& scorer) {
  TrackCsvReader track(args.required("track"));
  DriveLogReader drive(args.required("drive"));
  TrackRow current, ahead;
  bool have_current = false, have_ahead = track.next(ahead);
  DriveLogRow row;
  std::size_t truth_rows = 0;
  while (drive.next(row)) {
    const double t = row.time_s();
    if (row.has(DriveColumn::kSpeed)) scorer.addSpeed(t, row.value(DriveColumn::kSpeed));
    const bool has_heading = row.has(DriveColumn::kTrueHeading);
    const bool has_position = row.has(DriveColumn::kTrueLat);
    if (!has_heading && !has_position) continue;
    while (have_ahead && ahead.time_s <= t + 1e-9) {
      current = ahead;
      have_current = true;
      have_ahead = track.next(ahead);
    }
    if (!have_current) continue;  // truth before the track starts
    ++truth_rows;
    if (has_heading) {
      scorer.addHeading(t, current.heading_deg, current.heading_sd_deg,
                        row.value(DriveColumn::kTrueHeading));
    }
    if (has_position) {
      scorer.addPosition(t, {current.lat_deg, current.lon_deg}, current.pos_sd_m,
                         {row.value(DriveColumn::kTrueLat), row.value(DriveColumn::kTrueLon)});
    }
  }
  return truth_rows;
}

/// Track scores: the drive's truth instants against the track row in force at each.
nlohmann::json evalTrack(const Args& args, bool json) {
  TrackScorer scorer(scoringOptions(args));
  if (scoreTrack(args, scorer) == 0) {
    throw InputError(args.required("drive"), 0,
                     "no truth columns (true_heading_deg, true_lat_deg/true_lon_deg) at the "
                     "track's times: nothing to score");
  }
  const ErrorStats h = scorer.heading(), p = scorer.position();
  if (!json) {
    printErrorStats("", "heading error", h, "deg");
    printErrorStats("", "position error", p, "m");
    for (const OutageDrift& d : scorer.outages()) printOutageDrift("", d);
    printConsistency("", "heading error", scorer.headingConsistency());
    printConsistency("", "position error", scorer.positionConsistency());
    return nlohmann::json::object();
  }
  return trackScoresJson(scorer);
}

/// Route scores as text, or as JSON members.
nlohmann::json evalRoute(const Args& args, bool json) {
  const auto matched = readRouteCsv(args.required("route"));
  const auto truth = readTruthRouteCsv(args.required("gt-route"));
  const maps::RoadNetworkData map = maps::readGeoPackage(args.required("map"));
  const RouteScore s = mapmatch::scoreRouteOnMap(map, truth, matched);
  if (json) {
    return {{"route_accuracy", s.accuracy()},
            {"route_mismatch", s.mismatch()},
            {"truth_m", s.truth_m},
            {"matched_m", s.matched_m},
            {"common_m", s.common_m},
            {"missing_m", s.missing_m},
            {"extra_m", s.extra_m},
            {"truth_segments", s.truth_segments},
            {"matched_segments", s.matched_segments},
            {"unknown_segments", s.unknown_segments}};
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
  return nlohmann::json::object();
}

}  // namespace

int runEval(const Argv& argv) {
  Args args("eval",
            {{"route", "ROUTE.csv", "matched route"},
             {"gt-route", "GT.csv", "ground-truth route"},
             {"map", "MAP.gpkg", "road map the routes refer to"},
             {"track", "TRACK.csv", "estimated track (navigator run --out)"},
             {"drive", "DRIVE.csv", "the drive log with truth columns the track came from"},
             {"outage", "A:B", "GPS outage to report the drift over", true},
             {"score-after", "S", "heading error counts from S seconds (default 120)"},
             {"min-speed-mps", "V", "heading error counts only where the speed is at least V"},
             {"consistency-after", "S",
              "error within 1/2/3 reported sd counts from S seconds (default 30)"},
             {"gps", "TRACE", "with --every: the GPS trace to match (GPX, NMEA or drive log)"},
             {"every", "N,N,...",
              "with --gps, --gt-route and --map: match every N-th fix from each offset"},
             {"config", "FILE", "with --every: matcher settings (map.match.* keys, as run's)"},
             {"json", "", "print the scores as one JSON object"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  if (args.has("config") && !args.has("every")) {
    throw UsageError("option --config sets the matcher of --every; give --every too");
  }
  if (args.has("every") || args.has("gps")) {
    const bool json_every = args.has("json");
    const nlohmann::json j = evalEvery(args, json_every);
    if (interrupted()) return interruptedExitStatus();
    if (json_every) std::cout << j.dump(2) << '\n';
    return 0;
  }
  const bool route = args.has("route") || args.has("gt-route");
  const bool track = args.has("track") || args.has("drive");
  if (!route && !track) {
    throw UsageError("give --route, --gt-route and --map, or --track and --drive (or both)");
  }
  const bool json = args.has("json");
  nlohmann::json out = nlohmann::json::object();
  if (route) out.update(evalRoute(args, json));
  if (track) out.update(evalTrack(args, json));
  if (json) std::cout << out.dump(2) << '\n';
  return 0;
}

}  // namespace nav::cli
