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
#include "run_job.hpp"
#include "run_options.hpp"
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
    "track (same columns). The GPS fixes are judged against the dead reckoning and each other\n"
    "as they come, and judged again as later fixes come; when a verdict changed (a first fix\n"
    "that was wrong, a jump taken for the truth), the drive is replayed with the revised\n"
    "verdicts, and rows before the first position are dead-reckoned back from it (--causal:\n"
    "neither, the track a live engine gives). Writes one TRACK.csv row per gyro sample\n"
    "(docs/INTERFACES.md) and\n"
    "prints a summary; with truth columns in the log, also the heading and position errors,\n"
    "how often they were within 1, 2 and 3 reported sd, and the drift over each --gps-outage.\n"
    "Without GPS and without --start, heading still runs and the position columns stay empty.\n"
    "--out - writes the track to standard output (the summary then goes to standard error).\n"
    "\n";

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
  const bool done = executeRun(opt, setup, [&](const RunReport& report) {
    // Standard output carried an output: the summary goes to standard error.
    summaryToStandardErrorIfStreamed({opt.out_path, opt.route_out.value_or(""),
                                      opt.geojson_path.value_or(""), opt.gpx_path.value_or(""),
                                      opt.state_path.value_or("")});
    if (opt.json) {
      printRunSummaryJson(report);
    } else {
      printRunSummary(report);
    }
    if (opt.report_path) writeRunReport(opt, runSummaryJson(report));
  });
  return done ? 0 : interruptedExitStatus();
}

}  // namespace nav::cli
