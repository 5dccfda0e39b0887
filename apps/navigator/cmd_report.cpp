// navigator report: one self-contained HTML page of a run (report_model, report_page).
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/output_file.hpp"
#include "report_model.hpp"
#include "report_page.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator report --drive DRIVE.csv --track TRACK.csv --out REPORT.html [OPTIONS]\n"
    "\n"
    "Writes one HTML page that needs nothing else (inline SVG, CSS and a few lines of script; no\n"
    "network): the map with the roads around the drive, the true track (when the log has\n"
    "truth), the estimated track coloured by what corrected it (GPS, map, dead reckoning), the\n"
    "GPS fixes (withheld ones ringed), the matched route coloured by the match's confidence and\n"
    "the GPS outages shaded (pan by dragging, zoom with the wheel or the buttons); the heading\n"
    "error with its 3-sd band and the position error with its sd against time; the compass\n"
    "readings with the estimated ellipse at the start and the end; the calibration against\n"
    "time; the scores (as eval computes them) and, with --summary, the run's counters.\n"
    "\n";

}  // namespace

int runReport(const Argv& argv) {
  Args args("report",
            {{"drive", "DRIVE.csv", "the drive log the track came from; required"},
             {"track", "TRACK.csv", "the track (navigator run --out); required"},
             {"out", "REPORT.html", "the page to write; required"},
             {"map", "MAP.gpkg", "draw the roads around the drive"},
             {"route", "ROUTE.csv", "the matched route (navigator run --route-out)"},
             {"gt-route", "GT.csv", "the ground-truth route"},
             {"summary", "RUN.json", "the run's summary (navigator run --json)"},
             {"outage", "A:B", "a GPS outage to shade (and score the drift over)", true},
             {"score-after", "S", "heading error counts from S seconds (default 120)"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  ReportOptions opt;
  opt.drive_path = args.required("drive");
  opt.track_path = args.required("track");
  const std::string out = args.required("out");
  opt.map_path = args.value("map");
  opt.route_path = args.value("route");
  opt.gt_route_path = args.value("gt-route");
  opt.summary_path = args.value("summary");
  if ((opt.route_path || opt.gt_route_path) && !opt.map_path) {
    throw UsageError("--route and --gt-route need --map (the routes are node ids)");
  }
  for (const auto& r : args.values("outage")) opt.outages.push_back(parseRange("outage", r));
  opt.scoring.outages = opt.outages;
  if (auto s = args.number("score-after")) opt.scoring.heading_after_s = *s;
  std::vector<std::string> inputs{opt.drive_path, opt.track_path};
  for (const auto& i : {opt.map_path, opt.route_path, opt.gt_route_path, opt.summary_path}) {
    if (i) inputs.push_back(*i);
  }
  refuseOutputOverInput(inputs, {out});
  const ReportModel model = loadReport(opt);
  OutputFile page(out);
  writeReportHtml(page.stream(), model, opt);
  page.commit();
  if (out != "-") std::cerr << "navigator report: " << out << '\n';
  return 0;
}

}  // namespace nav::cli
