// navigator run: replays a recorded drive through the engine (one coupled filter over heading,
// gyro, compass calibration, position and scales; GPS; the map when given) and writes
// TRACK.csv, one row per gyro sample.

#include <cmath>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/output_file.hpp"
#include "nav/core/spooled_input.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "report_model.hpp"
#include "report_page.hpp"
#include "run_options.hpp"
#include "run_replay.hpp"
#include "run_setup.hpp"
#include "run_summary.hpp"
#include "track_export.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator run --drive DRIVE.csv --out TRACK.csv [OPTIONS]\n"
    "\n"
    "Replays a recorded drive (CSV v1, plain or gzip) through the engine: one Kalman filter\n"
    "over the heading (gyro and compass, the paper's states), the position and the scales;\n"
    "GPS fixes correct the position and, through it, the heading, the gyro bias and scale;\n"
    "the GPS course, when the log has one, is a heading too. Without a compass or a course the\n"
    "heading starts from the GPS motion once the car has moved far enough to know it.\n"
    "With --map, the position is matched to the road network online with the car's odometer\n"
    "and gyro, and confident matches feed back: the road's heading into the filter, the road's\n"
    "position across it and, at junction turns, along it (docs/ENGINE.md). With --smooth the\n"
    "replay looks ahead: a backward pass over the forward filter's states gives the smoothed\n"
    "track (same columns). Writes one TRACK.csv row per gyro sample (docs/INTERFACES.md) and\n"
    "prints a summary; with truth columns in the log, also the heading and position errors,\n"
    "how often they were within 1, 2 and 3 reported sd, and the drift over each --gps-outage.\n"
    "Without GPS and without --start, heading still runs and the position columns stay empty.\n"
    "--out - writes the track to standard output (the summary then goes to standard error).\n"
    "\n";

/// Every output but the track, staged in `outputs` (committed with the track, or not at all).
void writeOutputs(const RunOptions& opt, const RunSetup& setup, const ReplayResult& replay,
                  const fusion::Engine& engine, TrackExport& exported, OutputSet& outputs) {
  if (setup.map && (opt.route_out || opt.geojson_path)) {
    const auto pieces = mapmatch::routeThrough(*setup.map, replay.route_points, 10.0, 20000.0);
    if (opt.route_out) {
      mapmatch::writeRouteCsv(outputs.add(*opt.route_out).stream(),
                              mapmatch::routeNodes(*setup.map, pieces));
    }
    for (const auto& line : mapmatch::routeGeometry(*setup.map, pieces)) {
      auto& ll = exported.route().emplace_back();
      ll.reserve(line.size());
      for (const EastNorth& p : line) ll.push_back(setup.map->frame().reverse(p));
    }
  }
  // The drive's day, for the export's times when the log's clock is not UTC.
  const double day_s = opt.date ? gps::parseIsoTime(*opt.date + "T00:00:00Z") : 0.0;
  const double day_utc_s = std::isfinite(day_s) ? day_s : 0.0;
  if (opt.geojson_path) {
    writeGeoJsonTrack(outputs.add(*opt.geojson_path).stream(), exported, day_utc_s);
    if (const std::string f = geoJsonSidePath(*opt.geojson_path, "fixes"); !f.empty()) {
      writeGeoJsonFixes(outputs.add(f).stream(), exported, day_utc_s);
    }
    if (const std::string r = geoJsonSidePath(*opt.geojson_path, "route");
        !r.empty() && setup.map) {
      writeGeoJsonRoute(outputs.add(r).stream(), exported);
    }
  }
  if (opt.gpx_path) writeGpx(outputs.add(*opt.gpx_path).stream(), exported, day_utc_s);
  if (opt.state_path) {
    fusion::writeEngineState(outputs.add(*opt.state_path, FileAccess::kPrivate).stream(),
                             engine.saveState());
  }
}

/// run --report: the page of `navigator report` from the files just written.
void writeRunReport(const RunOptions& opt, const nlohmann::json& summary) {
  ReportOptions r;
  r.drive_path = opt.drive_read_path;
  r.track_path = opt.out_path;
  r.map_path = opt.map_path;
  r.route_path = opt.route_out;
  r.summary = summary;
  r.outages = opt.gps_outages;
  r.scoring = {opt.score_after_s, opt.min_speed_mps, opt.consistency_after_s, opt.gps_outages};
  const ReportModel model = loadReport(r);
  OutputFile page(*opt.report_path);
  writeReportHtml(page.stream(), model, r);
  page.commit();
}

/// No output may be an input (or another output): refused before anything is read.
void refuseClobbering(const RunOptions& opt) {
  std::vector<std::string> inputs{opt.drive_path};
  if (opt.map_path) inputs.push_back(*opt.map_path);
  if (opt.config_path) inputs.push_back(*opt.config_path);
  std::vector<std::string> outputs{opt.out_path};
  for (const auto& o :
       {opt.route_out, opt.geojson_path, opt.gpx_path, opt.state_path, opt.report_path}) {
    if (o) outputs.push_back(*o);
  }
  if (opt.geojson_path) {
    for (const char* part : {"fixes", "route"}) {
      if (auto p = geoJsonSidePath(*opt.geojson_path, part); !p.empty()) outputs.push_back(p);
    }
  }
  refuseOutputOverInput(inputs, outputs);
}

}  // namespace

int runRun(const Argv& argv) {
  Args args("run", runFlagSpecs(), argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  RunOptions opt = buildRunOptions(args);
  if (opt.report_path && opt.out_path == "-") {
    throw UsageError("--report reads the track back: give --out a file, not -");
  }
  if (args.has("print-config")) {
    std::cout << printConfig(opt.engine);
    return 0;
  }
  refuseClobbering(opt);
  // run reads the drive twice (the first fix, then the replay): a pipe is copied first.
  const SpooledInput drive_input(opt.drive_path);
  opt.drive_read_path = drive_input.readPath();
  RunSetup setup;
  prepareRun(opt, setup);
  fusion::Engine engine(opt.engine, setup.map ? &*setup.map : nullptr);
  if (setup.state) engine.restoreState(*setup.state);
  if (opt.start_lat) engine.setStart({*opt.start_lat, *opt.start_lon}, opt.start_heading_deg);

  OutputSet outputs;  // destroyed uncommitted (error, interruption): every target untouched
  TrackSink sink(opt, outputs.add(opt.out_path).stream());
  const ReplayResult replay = replayDrive(opt, engine, sink);
  if (replay.interrupted) return interruptedExitStatus();
  writeOutputs(opt, setup, replay, engine, sink.exported(), outputs);
  outputs.commitAll();
  // Standard output carried an output: the summary goes to standard error.
  summaryToStandardErrorIfStreamed({opt.out_path, opt.route_out.value_or(""),
                                    opt.geojson_path.value_or(""), opt.gpx_path.value_or(""),
                                    opt.state_path.value_or("")});

  const RunReport report{
      opt, setup, replay, sink.scorer(), sink.trackRows(), engine.diagnostics(), engine.estimate()};
  if (opt.json) {
    printRunSummaryJson(report);
  } else {
    printRunSummary(report);
  }
  if (opt.report_path) writeRunReport(opt, runSummaryJson(report));
  return 0;
}

}  // namespace nav::cli
