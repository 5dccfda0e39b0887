// navigator inspect FILE: summary of a drive log, a road map (GeoPackage) or a GPS trace.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "inspect_report.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_summary.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
#include "nav/core/local_frame.hpp"
#include "nav/gps/trace.hpp"
#include "nav/maps/geopackage.hpp"

#include <filesystem>
#include <fstream>
#include <vector>

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator inspect FILE [--gap-s S] [--json]\n"
    "\n"
    "A map (GeoPackage made by navigator import): road and edge counts, length by road class,\n"
    "extent, schema version and source.\n"
    "\n"
    "Summarises a drive log (CSV v1): duration, each sensor with its sample count and mean\n"
    "rate, gaps longer than --gap-s per sensor, and counts of implausible samples.\n"
    "A GPS trace (GPX 1.0/1.1 or NMEA 0183): fixes kept and skipped, time span and rate,\n"
    "gaps longer than --gap-s, extent, distance along the fixes, which fields the fixes carry.\n"
    "A structurally bad file is refused with exit status 2 and its line number.\n"
    "\n";

/// True for an SQLite file (a map). Reads 16 bytes of a regular file only: a pipe or FIFO is
/// read once, by the trace or drive-log reader.
bool isSqlite(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, 16);
  return in.gcount() == 16 && std::string(head, 15) == "SQLite format 3";
}

}  // namespace

int runInspect(const Argv& argv) {
  Args args("inspect",
            {{"gap-s", "S", "report gaps longer than S seconds (default 1)"},
             {"json", "", "print the figures as one JSON object"}},
            argv, 1);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  if (args.positional().size() != 1) {
    throw UsageError("inspect takes one FILE (see navigator inspect --help)");
  }
  const std::string path = args.positional()[0];
  const double gap_s = args.number("gap-s").value_or(1.0);
  if (gap_s <= 0.0) throw UsageError("option --gap-s must be positive");

  const bool json = args.has("json");
  if (!isStdStream(path) && isSqlite(path)) {
    const maps::MapInfo m = maps::inspectGeoPackage(path);
    json ? printMapJson(path, m) : printMapText(path, m);
    return 0;
  }
  LineInput in(path);  // read once: standard input and pipes work
  const gps::TraceFormat format = gps::sniffTraceFormat(in);
  if (format != gps::TraceFormat::kDriveLog) {
    const gps::GpsTrace tr =
        format == gps::TraceFormat::kGpx ? gps::readGpx(in) : gps::readNmea(in);
    json ? printTraceJson(path, tr, gap_s) : printTraceText(path, tr, gap_s);
    return 0;
  }
  DriveLogReader reader(std::move(in));
  if (!reader.unknownColumns().empty()) {
    std::cerr << "navigator: " << path << ": ignoring unknown columns:";
    for (const auto& c : reader.unknownColumns()) std::cerr << ' ' << c;
    std::cerr << '\n';
  }
  DriveLogSummary summary(gap_s);
  DriveLogRow row;
  while (reader.next(row)) {
    summary.add(row);
    if (interrupted()) return interruptedExitStatus();
  }
  json ? printDriveLogJson(path, reader, summary) : printDriveLogText(path, reader, summary);
  return 0;
}

}  // namespace nav::cli
