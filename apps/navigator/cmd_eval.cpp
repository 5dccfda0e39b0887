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
#include "nav/core/samples.hpp"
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

/// What scoreTrack saw: truth instants scored, and those outside the track's times.
struct TruthOverlap {
  std::size_t scored = 0, outside = 0;
  double truth_first_s = kNaN, truth_last_s = kNaN, track_first_s = kNaN, track_last_s = kNaN;
};

/// A truth instant this long after the track's last row is past the track (not in force).
constexpr double kTrackEndToleranceS = 1.0;

/// Feeds every truth instant of the drive, with the track row in force at it, to `scorer`;
/// truth before the track's first row or after its last is outside it (not scored).
TruthOverlap scoreTrack(const Args& args, TrackScorer& scorer) {
  TrackCsvReader track(args.required("track"));
  DriveLogReader drive(args.required("drive"));
  TrackRow current, ahead;
  bool have_current = false, have_ahead = track.next(ahead);
  TruthOverlap o;
  if (have_ahead) o.track_first_s = ahead.time_s;
  DriveLogRow row;
  while (drive.next(row)) {
    const double t = row.time_s();
    if (row.has(DriveColumn::kSpeed)) scorer.addSpeed(t, row.value(DriveColumn::kSpeed));
    const bool has_heading = row.has(DriveColumn::kTrueHeading);
    const bool has_position = row.has(DriveColumn::kTrueLat);
    if (!has_heading && !has_position) continue;
    if (!std::isfinite(o.truth_first_s)) o.truth_first_s = t;
    o.truth_last_s = t;
    while (have_ahead && ahead.time_s <= t + 1e-9) {
      current = ahead;
      have_current = true;
      o.track_last_s = current.time_s;
      have_ahead = track.next(ahead);
    }
    if (!have_current || (!have_ahead && t > current.time_s + kTrackEndToleranceS)) {
      ++o.outside;  // before the track starts, or after it ended
      continue;
    }
    ++o.scored;
    if (has_heading) {
      scorer.addHeading(t, current.heading_deg, current.heading_sd_deg,
                        row.value(DriveColumn::kTrueHeading));
    }
    if (has_position) {
      scorer.addPosition(t, {current.lat_deg, current.lon_deg}, current.pos_sd_m,
                         {row.value(DriveColumn::kTrueLat), row.value(DriveColumn::kTrueLon)});
    }
  }
  while (have_ahead) {  // the track's last time, for the message
    o.track_last_s = ahead.time_s;
    have_ahead = track.next(ahead);
  }
  return o;
}

/// A truth that is not the track's drive is an error; a partial overlap a warning.
void checkOverlap(const Args& args, const TruthOverlap& o, const TrackScorer& scorer) {
  char buf[320];
  if (o.scored == 0 && o.outside > 0) {
    std::snprintf(buf, sizeof(buf),
                  "the truth (times %.1f-%.1f s) does not overlap the track %s (times %.1f-%.1f "
                  "s): is this the drive the track was made from?",
                  o.truth_first_s, o.truth_last_s, args.required("track").c_str(), o.track_first_s,
                  o.track_last_s);
    throw InputError(args.required("drive"), 0, buf);
  }
  const ErrorStats p = scorer.position();
  if (p.count > 0 && p.median > 50000.0) {
    std::snprintf(buf, sizeof(buf),
                  "the track %s and the truth are %.0f km apart (median): is this the drive the "
                  "track was made from?",
                  args.required("track").c_str(), p.median / 1000.0);
    throw InputError(args.required("drive"), 0, buf);
  }
  const double total = static_cast<double>(o.scored + o.outside);
  if (o.outside > 0 && static_cast<double>(o.scored) < 0.5 * total) {
    std::fprintf(stderr,
                 "navigator eval: warning: %zu of %zu truth instants scored (%.0f %%): the others "
                 "lie outside the track's times (%.1f-%.1f s)\n",
                 o.scored, o.scored + o.outside, 100.0 * static_cast<double>(o.scored) / total,
                 o.track_first_s, o.track_last_s);
  }
}

/// Track scores: the drive's truth instants against the track row in force at each.
nlohmann::json evalTrack(const Args& args, bool json) {
  TrackScorer scorer(scoringOptions(args));
  const TruthOverlap overlap = scoreTrack(args, scorer);
  if (overlap.scored + overlap.outside == 0) {
    throw InputError(args.required("drive"), 0,
                     "no truth columns (true_heading_deg, true_lat_deg/true_lon_deg) at the "
                     "track's times: nothing to score");
  }
  checkOverlap(args, overlap, scorer);
  const ErrorStats h = scorer.heading(), p = scorer.position();
  if (!json) {
    printErrorStats("", "heading error", h, "deg", scorer.headingNotScored());
    printErrorStats("", "position error", p, "m", scorer.positionNotScored());
    for (const OutageDrift& d : scorer.outages()) printOutageDrift("", d);
    printConsistency("", "heading error", scorer.headingConsistency());
    printConsistency("", "position error", scorer.positionConsistency());
    return nlohmann::json::object();
  }
  nlohmann::json j = trackScoresJson(scorer);
  j["truth_instants_scored"] = overlap.scored;
  j["truth_instants_outside_track"] = overlap.outside;
  return j;
}

/// Route scores as text, or as JSON members.
nlohmann::json evalRoute(const Args& args, bool json) {
  const auto matched = readRouteCsv(args.required("route"));
  const auto truth = readTruthRouteCsv(args.required("gt-route"));
  const maps::RoadNetworkData map = maps::readGeoPackage(args.required("map"));
  const RouteScore s = mapmatch::scoreRouteOnMap(map, truth, matched);
  // A truth mostly off this map (another map's node ids) would score "perfect" over nothing.
  const std::size_t total = s.truth_segments + s.unknown_segments;
  char buf[320];
  if (s.truth_m <= 0.0 || 2 * s.unknown_segments > total) {
    std::snprintf(buf, sizeof(buf),
                  "%zu of the %zu segments of the ground-truth route are not on the map %s "
                  "(%.1f m of it is): is it a route of another map?",
                  s.unknown_segments, total, args.required("map").c_str(), s.truth_m);
    throw InputError(args.required("gt-route"), 0, buf);
  }
  if (s.unknown_segments > 0) {
    std::fprintf(stderr,
                 "navigator eval: warning: %zu of the %zu segments of the ground-truth route are "
                 "not on the map: the route is scored on the other %.0f %%\n",
                 s.unknown_segments, total,
                 100.0 * static_cast<double>(s.truth_segments) / static_cast<double>(total));
  }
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
