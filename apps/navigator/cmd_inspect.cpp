// navigator inspect FILE: summary of a drive log, a road map (GeoPackage) or a GPS trace.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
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
    "Usage: navigator inspect FILE [--gap-s S]\n"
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

void printSummary(const std::string& path, const DriveLogReader& reader, const DriveLogSummary& s) {
  std::printf("drive log: %s\n", path.c_str());
  std::printf("rows: %zu\n", s.rows());
  std::printf("duration: %.3f s (time_s %.3f to %.3f)\n", s.durationS(), s.firstTimeS(),
              s.firstTimeS() + s.durationS());
  std::printf("sensors:\n");
  for (std::size_t i = 0; i < kDriveSensorCount; ++i) {
    const auto id = static_cast<DriveSensor>(i);
    const SensorStats& st = s.sensor(id);
    if (st.count == 0) {
      std::printf("  %-9s none\n", driveSensorName(id));
      continue;
    }
    std::printf("  %-9s %8zu samples  %8.2f Hz  %.3f..%.3f s  gaps>%.1fs: %zu", driveSensorName(id),
                st.count, st.meanRateHz(), st.first_s, st.last_s, s.gapThresholdS(), st.gaps);
    if (st.gaps > 0) std::printf(" (longest %.2f s)", st.longest_gap_s);
    std::printf("\n");
    for (const SampleGap& g : st.first_gaps) {
      std::printf("            gap of %.2f s after %.3f s\n", g.length_s, g.start_s);
    }
  }
  const AnomalyCounts& a = s.anomalies();
  std::printf(
      "anomalies: %zu (yaw rate %zu, compass %zu, speed %zu, odometer %zu, reverse %zu, "
      "gps %zu)\n",
      a.total(), a.yaw_rate, a.compass, a.speed, a.odometer, a.reverse, a.gps);
  if (a.time_repeats > 0) std::printf("rows sharing the previous time_s: %zu\n", a.time_repeats);
  if (!reader.unknownColumns().empty()) {
    std::printf("ignored columns:");
    for (const auto& c : reader.unknownColumns()) std::printf(" %s", c.c_str());
    std::printf("\n");
  }
}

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

void printMap(const std::string& path) {
  const maps::MapInfo m = maps::inspectGeoPackage(path);
  std::printf("map: %s\n", path.c_str());
  std::printf("schema version: %d, source: %s, imported %s\n", m.schema_version, m.source.c_str(),
              m.import_time.c_str());
  std::printf(
      "roads: %zu, directed edges: %zu, graph nodes: %zu, turn restrictions: %zu, tunnels: %zu\n",
      m.roads, m.edges, m.nodes, m.restrictions, m.tunnels);
  std::printf("extent: lat %.6f..%.6f, lon %.6f..%.6f\n", m.min_lat, m.max_lat, m.min_lon,
              m.max_lon);
  double total = 0.0;
  std::printf("length by class:\n");
  for (std::size_t i = 0; i < maps::kRoadClassCount; ++i) {
    if (m.roads_by_class[i] == 0) continue;
    total += m.length_by_class_m[i];
    std::printf("  %-15s %7zu roads %10.2f km\n",
                std::string(maps::roadClassName(static_cast<maps::RoadClass>(i))).c_str(),
                m.roads_by_class[i], m.length_by_class_m[i] / 1000.0);
  }
  std::printf("  %-15s %7zu roads %10.2f km\n", "total", m.roads, total / 1000.0);
  std::printf("attribution: %s\n", m.attribution.c_str());
}

std::string timeText(double t) {
  if (!std::isfinite(t)) return "-";
  if (t < 86400.0 * 2) {  // NMEA without any date: seconds after the first midnight
    char buf[48];
    std::snprintf(buf, sizeof(buf), "%.2f s after midnight (no date)", t);
    return buf;
  }
  const std::time_t secs = static_cast<std::time_t>(std::floor(t));
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void printTrace(const std::string& path, const gps::GpsTrace& tr, double gap_s) {
  const auto& f = tr.fixes;
  std::printf("gps trace: %s (%s)\n", path.c_str(), tr.format.c_str());
  std::printf("fixes: %zu (skipped: %zu implausible, %zu bad checksum, %zu without a fix)\n",
              f.size(), tr.counts.skipped_invalid, tr.counts.skipped_checksum,
              tr.counts.skipped_no_fix);
  if (tr.format == "nmea") {
    const gps::NmeaCounts& n = tr.nmea;
    std::printf(
        "nmea: %zu sentences in %zu epochs; %zu without a checksum (kept), %zu lines not NMEA "
        "(skipped), %zu fixes without a date\n",
        n.sentences, n.epochs, n.no_checksum, n.not_nmea, n.undated);
  }
  if (f.empty()) return;
  std::size_t timed = 0, gaps = 0, with_speed = 0, with_course = 0;
  double longest = 0.0, distance_m = 0.0;
  double min_lat = 90, max_lat = -90, min_lon = 180, max_lon = -180;
  std::vector<double> hdops;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (std::isfinite(f[i].time_s)) ++timed;
    if (i > 0 && std::isfinite(f[i].time_s) && std::isfinite(f[i - 1].time_s)) {
      const double dt = f[i].time_s - f[i - 1].time_s;
      if (dt > gap_s) ++gaps;
      longest = std::max(longest, dt);
    }
    if (i > 0) {
      distance_m +=
          geodesicDistanceM({f[i - 1].lat_deg, f[i - 1].lon_deg}, {f[i].lat_deg, f[i].lon_deg});
    }
    min_lat = std::min(min_lat, f[i].lat_deg);
    max_lat = std::max(max_lat, f[i].lat_deg);
    min_lon = std::min(min_lon, f[i].lon_deg);
    max_lon = std::max(max_lon, f[i].lon_deg);
    if (std::isfinite(f[i].speed_mps)) ++with_speed;
    if (std::isfinite(f[i].course_deg)) ++with_course;
    if (std::isfinite(f[i].hdop)) hdops.push_back(f[i].hdop);
  }
  const double span = f.back().time_s - f.front().time_s;
  if (timed >= 2 && span == 0.0) {
    std::printf("time: all %zu fixes share one timestamp, %s: no rate, no gaps\n", f.size(),
                timeText(f.front().time_s).c_str());
  } else if (timed >= 2 && std::isfinite(span)) {
    std::printf("time: %s to %s, %.1f s, mean interval %.2f s\n",
                timeText(f.front().time_s).c_str(), timeText(f.back().time_s).c_str(), span,
                span / static_cast<double>(f.size() - 1));
    std::printf("gaps > %.1f s: %zu (longest %.1f s)\n", gap_s, gaps, longest);
  } else {
    std::printf("time: %zu of %zu fixes have a timestamp\n", timed, f.size());
  }
  std::printf("extent: lat %.6f..%.6f, lon %.6f..%.6f\n", min_lat, max_lat, min_lon, max_lon);
  std::printf("distance along the fixes: %.3f km\n", distance_m / 1000.0);
  std::printf("with speed: %zu, with course: %zu, with HDOP: %zu", with_speed, with_course,
              hdops.size());
  if (!hdops.empty()) {
    std::nth_element(hdops.begin(), hdops.begin() + hdops.size() / 2, hdops.end());
    std::printf(" (median %.1f)", hdops[hdops.size() / 2]);
  }
  std::printf("\n");
}

}  // namespace

int runInspect(const Argv& argv) {
  Args args("inspect", {{"gap-s", "S", "report gaps longer than S seconds (default 1)"}}, argv);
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

  if (!isStdStream(path) && isSqlite(path)) {
    printMap(path);
    return 0;
  }
  LineInput in(path);  // read once: standard input and pipes work
  const gps::TraceFormat format = gps::sniffTraceFormat(in);
  if (format != gps::TraceFormat::kDriveLog) {
    printTrace(path, format == gps::TraceFormat::kGpx ? gps::readGpx(in) : gps::readNmea(in),
               gap_s);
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
  printSummary(path, reader, summary);
  return 0;
}

}  // namespace nav::cli
