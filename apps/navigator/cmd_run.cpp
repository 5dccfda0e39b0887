// navigator run: replays a recorded drive through the engine (one coupled filter over heading,
// gyro, compass calibration, position and scales; GPS; the map when given) and writes
// TRACK.csv, one row per gyro sample.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/mapmatch/route_output.hpp"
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
    "\n";

void writeRoute(const RunOptions& opt, const RunSetup& setup, const ReplayResult& replay,
                TrackExport& exported) {
  if (!setup.map || (!opt.route_out && !opt.geojson_path)) return;
  const auto pieces = mapmatch::routeThrough(*setup.map, replay.route_points, 10.0, 20000.0);
  if (opt.route_out) {
    AtomicOutputFile route(*opt.route_out);
    mapmatch::writeRouteCsv(route.stream(), mapmatch::routeNodes(*setup.map, pieces));
    route.commit();
  }
  for (const auto& line : mapmatch::routeGeometry(*setup.map, pieces)) {
    auto& ll = exported.route.emplace_back();
    ll.reserve(line.size());
    for (const EastNorth& p : line) ll.push_back(setup.map->frame().reverse(p));
  }
}

void writeOutputs(const RunOptions& opt, const RunSetup& setup, const ReplayResult& replay,
                  const fusion::Engine& engine, TrackExport& exported) {
  writeRoute(opt, setup, replay, exported);
  if (opt.geojson_path) writeGeoJson(*opt.geojson_path, exported);
  if (opt.state_path) fusion::writeEngineState(*opt.state_path, engine.saveState());
  if (opt.gpx_path) writeGpx(*opt.gpx_path, exported);
}

}  // namespace

int runRun(const Argv& argv) {
  Args args("run", runFlagSpecs(), argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  RunOptions opt = buildRunOptions(args);
  if (args.has("print-config")) {
    std::cout << printConfig(opt.engine);
    return 0;
  }
  RunSetup setup;
  prepareRun(opt, setup);
  fusion::Engine engine(opt.engine, setup.map ? &*setup.map : nullptr);
  if (setup.state) engine.restoreState(*setup.state);
  if (opt.start_lat) engine.setStart({*opt.start_lat, *opt.start_lon}, opt.start_heading_deg);

  AtomicOutputFile out(opt.out_path);
  TrackSink sink(opt, out.stream());
  const ReplayResult replay = replayDrive(opt, engine, sink);
  if (replay.interrupted) return kExitInterrupted;  // `out` removes its temporary file
  out.commit();
  writeOutputs(opt, setup, replay, engine, sink.exported());

  const RunReport report{
      opt, setup, replay, sink.scorer(), sink.trackRows(), engine.diagnostics(), engine.estimate()};
  if (opt.json) {
    printRunSummaryJson(report);
  } else {
    printRunSummary(report);
  }
  return 0;
}

}  // namespace nav::cli
