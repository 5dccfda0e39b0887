#include "run_options.hpp"

#include "map_area.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "nav/fusion/config_file.hpp"
#include "nav/fusion/config_keys.hpp"

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/key_value_file.hpp"

namespace nav::cli {
namespace {

void parseStart(const std::string& text, RunOptions& o) {
  std::vector<std::string> parts;
  splitCsvLine(text, parts);
  std::vector<double> v;
  for (const auto& p : parts) {
    auto d = parseFiniteDouble(p);
    if (!d) throw UsageError("option --start: '" + text + "' is not LAT,LON[,HEADING]");
    v.push_back(*d);
  }
  if (v.size() < 2 || v.size() > 3 || std::abs(v[0]) > 90.0 || std::abs(v[1]) > 180.0) {
    throw UsageError("option --start: '" + text + "' is not LAT,LON[,HEADING] in degrees");
  }
  o.start_lat = v[0];
  o.start_lon = v[1];
  if (v.size() == 3) o.start_heading_deg = v[2];
}

double gyroSign(const std::string& text, const std::string& where) {
  if (text == "1" || text == "+1") return 1.0;
  if (text == "-1") return -1.0;
  throw UsageError(where + ": gyro sign must be 1 or -1, not '" + text + "'");
}

}  // namespace

void readConfigFile(const std::string& path, RunOptions& o) {
  fusion::ConfigFileSettings settings;
  fusion::readConfigFile(path, o.engine, settings, [](const std::string& message) {
    std::cerr << "navigator run: warning: " << message << '\n';
  });
  if (settings.compass_axes) o.compass_axes = *settings.compass_axes;
  if (settings.date) o.date = settings.date;
  if (settings.declination_deg) o.declination_deg = settings.declination_deg;
}

std::vector<FlagSpec> runFlagSpecs() {
  return {
      {"drive", "DRIVE.csv", "recorded drive log (CSV v1); required"},
      {"out", "TRACK.csv", "track output, one row per gyro sample; required"},
      {"map", "MAP.gpkg", "road map: online matching, road heading and position feedback"},
      {"map-load", "auto|whole|area",
       "area: only the roads around the drive's GPS fixes; auto (default): area for maps of "
       "32 MiB or more"},
      {"route-out", "ROUTE.csv", "matched route (needs --map)"},
      {"geojson", "G.json",
       "estimated track, GPS fixes and (with --map) matched route as RFC 7946 GeoJSON"},
      {"gpx", "G.gpx", "estimated track as GPX 1.1"},
      {"gps", "on|off", "off ignores every GPS fix (default on)"},
      {"gps-outage", "A:B", "ignore GPS fixes with A <= time_s < B", true},
      {"start", "LAT,LON[,HEADING]", "initial position (and heading) before any GPS fix"},
      {"declination-deg", "D",
       "magnetic declination, east positive (default: World Magnetic Model)"},
      {"date", "YYYY-MM-DD",
       "date of the drive (UTC, default today): for the magnetic model, and the day of the "
       "GPX/GeoJSON times when the log's clock is not UTC"},
      {"gyro-sign", "1|-1", "-1 flips a gyro that reads positive turning left"},
      {"compass-axes", "SPEC", "file axes onto forward,left (default x,y; e.g. x,-y)"},
      {"no-gyro-scale", "", "do not estimate the gyro scale error (the paper's six states)"},
      {"no-road-feedback", "", "with --map: match, but feed nothing back to the filters"},
      {"no-road-heading", "", "with --map: feed the road position back, not its heading"},
      {"config", "FILE", "sensor conventions and filter settings, key = value lines"},
      {"state", "FILE", "warm start: read calibration and last position, update it at the end"},
      {"smooth", "",
       "replay: add a backward (Rauch-Tung-Striebel) pass; --out gets the smoothed track"},
      {"causal", "",
       "no look-ahead: the track a live engine gives (no replay with the GPS fixes' revised "
       "verdicts, no rows dead-reckoned back from the first position)"},
      {"score-after", "S", "heading error counts from S seconds (default 120)"},
      {"min-speed-mps", "V", "heading error counts only where the speed is at least V (default 0)"},
      {"consistency-after", "S",
       "consistency (error within 1/2/3 sd) counts from S seconds (default 30)"},
      {"json", "", "print the summary as one JSON object"},
      {"report", "R.html", "also write the HTML report of this run (as navigator report)"},
      {"print-config", "", "print every setting (key = value, after --config and flags) and exit"},
      {"quiet", "", "no progress line"},
  };
}

namespace {

void readPaths(const Args& args, RunOptions& o) {
  const bool print_only = args.has("print-config");
  o.drive_path = print_only ? args.value("drive").value_or("") : args.required("drive");
  o.drive_read_path = o.drive_path;
  o.out_path = print_only ? args.value("out").value_or("") : args.required("out");
  o.map_path = args.value("map");
  if (auto m = args.value("map-load")) o.map_load = parseMapLoad(*m);
  o.geojson_path = args.value("geojson");
  o.report_path = args.value("report");
  o.route_out = args.value("route-out");
  o.state_path = args.value("state");
  o.gpx_path = args.value("gpx");
  if (args.has("route-out") && !o.map_path) throw UsageError("option --route-out needs --map");
}

void readGps(const Args& args, RunOptions& o) {
  if (auto g = args.value("gps")) {
    if (*g != "on" && *g != "off") {
      throw UsageError("option --gps takes on or off, not '" + *g + "'");
    }
    o.gps_off = *g == "off";
  }
  for (const auto& r : args.values("gps-outage")) {
    o.gps_outages.push_back(parseRange("gps-outage", r));
  }
}

void readSensors(const Args& args, RunOptions& o) {
  if (auto s = args.value("start")) parseStart(*s, o);
  if (auto d = args.number("declination-deg")) o.declination_deg = d;
  if (auto d = args.value("date")) o.date = d;
  if (auto g = args.value("gyro-sign")) o.engine.gyro_sign = gyroSign(*g, "option --gyro-sign");
  if (auto a = args.value("compass-axes")) {
    auto ax = fusion::parseCompassAxes(*a);
    if (!ax) throw UsageError("option --compass-axes: '" + *a + "' is not like x,-y");
    o.compass_axes = *ax;
  }
  if (args.has("no-gyro-scale")) o.engine.gyro.estimate_scale = false;
}

void readFeedback(const Args& args, RunOptions& o) {
  fusion::MapAidConfig& m = o.engine.map;
  if (args.has("no-road-feedback") || args.has("no-road-heading")) {
    m.road_heading.enabled = m.curve_heading.enabled = false;
  }
  if (args.has("no-road-feedback")) m.across_road.enabled = m.junction_turn.enabled = false;
}

void readScoring(const Args& args, RunOptions& o) {
  if (auto s = args.number("score-after")) o.score_after_s = *s;
  if (auto s = args.number("min-speed-mps")) o.min_speed_mps = *s;
  if (auto s = args.number("consistency-after")) o.consistency_after_s = *s;
  o.smooth = args.has("smooth");
  o.causal = args.has("causal");
  o.json = args.has("json");
  o.quiet = args.has("quiet");
}

}  // namespace

RunOptions buildRunOptions(const Args& args) {
  RunOptions o;
  o.config_path = args.value("config");
  if (o.config_path) readConfigFile(*o.config_path, o);
  readPaths(args, o);
  readGps(args, o);
  readSensors(args, o);
  readFeedback(args, o);
  readScoring(args, o);
  return o;
}

std::string printConfig(fusion::EngineConfig cfg) {
  std::string out;
  for (const fusion::ConfigKey& k : fusion::configKeys())
    out += std::string(k.key) + " = " + fusion::configValue(cfg, k) + "\n";
  return out;
}

}  // namespace nav::cli
