#include "inspect_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "nav/core/local_frame.hpp"

namespace nav::cli {
namespace {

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

}  // namespace

TraceStats traceStats(const gps::GpsTrace& tr, double gap_s) {
  TraceStats s;
  const auto& f = tr.fixes;
  std::vector<double> hdops;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (std::isfinite(f[i].time_s)) ++s.timed;
    if (i > 0 && std::isfinite(f[i].time_s) && std::isfinite(f[i - 1].time_s)) {
      const double dt = f[i].time_s - f[i - 1].time_s;
      if (dt > gap_s) ++s.gaps;
      s.longest_gap_s = std::max(s.longest_gap_s, dt);
    }
    if (i > 0) {
      s.distance_m +=
          geodesicDistanceM({f[i - 1].lat_deg, f[i - 1].lon_deg}, {f[i].lat_deg, f[i].lon_deg});
    }
    s.min_lat = std::min(s.min_lat, f[i].lat_deg);
    s.max_lat = std::max(s.max_lat, f[i].lat_deg);
    s.min_lon = std::min(s.min_lon, f[i].lon_deg);
    s.max_lon = std::max(s.max_lon, f[i].lon_deg);
    if (std::isfinite(f[i].speed_mps)) ++s.with_speed;
    if (std::isfinite(f[i].course_deg)) ++s.with_course;
    if (std::isfinite(f[i].hdop)) hdops.push_back(f[i].hdop);
  }
  if (!f.empty()) s.span_s = f.back().time_s - f.front().time_s;
  s.with_hdop = hdops.size();
  if (!hdops.empty()) {
    std::nth_element(hdops.begin(), hdops.begin() + hdops.size() / 2, hdops.end());
    s.median_hdop = hdops[hdops.size() / 2];
  }
  return s;
}

void printTraceText(const std::string& path, const gps::GpsTrace& tr, double gap_s) {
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
  const TraceStats s = traceStats(tr, gap_s);
  if (s.timed >= 2 && s.span_s == 0.0) {
    std::printf("time: all %zu fixes share one timestamp, %s: no rate, no gaps\n", f.size(),
                timeText(f.front().time_s).c_str());
  } else if (s.timed >= 2 && std::isfinite(s.span_s)) {
    std::printf("time: %s to %s, %.1f s, mean interval %.2f s\n",
                timeText(f.front().time_s).c_str(), timeText(f.back().time_s).c_str(), s.span_s,
                s.span_s / static_cast<double>(f.size() - 1));
    std::printf("gaps > %.1f s: %zu (longest %.1f s)\n", gap_s, s.gaps, s.longest_gap_s);
  } else {
    std::printf("time: %zu of %zu fixes have a timestamp\n", s.timed, f.size());
  }
  std::printf("extent: lat %.6f..%.6f, lon %.6f..%.6f\n", s.min_lat, s.max_lat, s.min_lon,
              s.max_lon);
  std::printf("distance along the fixes: %.3f km\n", s.distance_m / 1000.0);
  std::printf("with speed: %zu, with course: %zu, with HDOP: %zu", s.with_speed, s.with_course,
              s.with_hdop);
  if (s.with_hdop > 0) std::printf(" (median %.1f)", s.median_hdop);
  std::printf("\n");
}

void printTraceJson(const std::string& path, const gps::GpsTrace& tr, double gap_s) {
  const TraceStats s = traceStats(tr, gap_s);
  const gps::NmeaCounts& n = tr.nmea;
  nlohmann::json j = {{"kind", "gps trace"},
                      {"path", path},
                      {"format", tr.format},
                      {"fixes", tr.fixes.size()},
                      {"skipped_invalid", tr.counts.skipped_invalid},
                      {"skipped_checksum", tr.counts.skipped_checksum},
                      {"skipped_no_fix", tr.counts.skipped_no_fix},
                      {"timed", s.timed},
                      {"gap_threshold_s", gap_s},
                      {"gaps", s.gaps},
                      {"longest_gap_s", s.longest_gap_s},
                      {"distance_m", s.distance_m},
                      {"with_speed", s.with_speed},
                      {"with_course", s.with_course},
                      {"with_hdop", s.with_hdop}};
  if (!tr.fixes.empty()) {
    j["first_time_s"] = tr.fixes.front().time_s;
    j["last_time_s"] = tr.fixes.back().time_s;
    j["span_s"] = s.span_s;
    j["extent"] = {s.min_lat, s.min_lon, s.max_lat, s.max_lon};
  }
  if (s.with_hdop > 0) j["median_hdop"] = s.median_hdop;
  if (tr.format == "nmea") {
    j["nmea"] = {{"sentences", n.sentences},     {"epochs", n.epochs},
                 {"no_checksum", n.no_checksum}, {"bad_checksum", n.bad_checksum},
                 {"not_nmea", n.not_nmea},       {"undated", n.undated}};
  }
  std::cout << j.dump(2) << '\n';
}

void printMapText(const std::string& path, const maps::MapInfo& m) {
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

void printMapJson(const std::string& path, const maps::MapInfo& m) {
  nlohmann::json by_class = nlohmann::json::object();
  for (std::size_t i = 0; i < maps::kRoadClassCount; ++i) {
    if (m.roads_by_class[i] == 0) continue;
    by_class[std::string(maps::roadClassName(static_cast<maps::RoadClass>(i)))] = {
        {"roads", m.roads_by_class[i]}, {"length_m", m.length_by_class_m[i]}};
  }
  const nlohmann::json j = {{"kind", "map"},
                            {"path", path},
                            {"schema_version", m.schema_version},
                            {"source", m.source},
                            {"import_time", m.import_time},
                            {"roads", m.roads},
                            {"edges", m.edges},
                            {"nodes", m.nodes},
                            {"turn_restrictions", m.restrictions},
                            {"tunnels", m.tunnels},
                            {"extent", {m.min_lat, m.min_lon, m.max_lat, m.max_lon}},
                            {"by_class", by_class},
                            {"attribution", m.attribution}};
  std::cout << j.dump(2) << '\n';
}

void printDriveLogText(const std::string& path, const DriveLogReader& reader,
                       const DriveLogSummary& s) {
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

void printDriveLogJson(const std::string& path, const DriveLogReader& reader,
                       const DriveLogSummary& s) {
  nlohmann::json sensors = nlohmann::json::object();
  for (std::size_t i = 0; i < kDriveSensorCount; ++i) {
    const auto id = static_cast<DriveSensor>(i);
    const SensorStats& st = s.sensor(id);
    nlohmann::json gaps = nlohmann::json::array();
    for (const SampleGap& g : st.first_gaps)
      gaps.push_back({{"after_s", g.start_s}, {"length_s", g.length_s}});
    sensors[driveSensorName(id)] = {
        {"samples", st.count},   {"rate_hz", st.count > 1 ? st.meanRateHz() : 0.0},
        {"first_s", st.first_s}, {"last_s", st.last_s},
        {"gaps", st.gaps},       {"longest_gap_s", st.longest_gap_s},
        {"first_gaps", gaps}};
  }
  const AnomalyCounts& a = s.anomalies();
  const nlohmann::json j = {{"kind", "drive log"},
                            {"path", path},
                            {"rows", s.rows()},
                            {"duration_s", s.durationS()},
                            {"first_time_s", s.firstTimeS()},
                            {"gap_threshold_s", s.gapThresholdS()},
                            {"sensors", sensors},
                            {"anomalies",
                             {{"total", a.total()},
                              {"yaw_rate", a.yaw_rate},
                              {"compass", a.compass},
                              {"speed", a.speed},
                              {"odometer", a.odometer},
                              {"reverse", a.reverse},
                              {"gps", a.gps},
                              {"time_repeats", a.time_repeats}}},
                            {"ignored_columns", reader.unknownColumns()}};
  std::cout << j.dump(2) << '\n';
}

}  // namespace nav::cli
