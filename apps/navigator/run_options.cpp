#include "run_options.hpp"

#include <fstream>
#include <functional>
#include <map>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"

namespace nav::cli {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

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

/// Numeric settings of the config file: key -> field.
using Setter = std::function<void(fusion::EngineConfig&, double)>;
const std::map<std::string, Setter>& numericKeys() {
  static const std::map<std::string, Setter> keys = {
      {"gyro_noise_dps", [](auto& c, double v) { c.heading.gyro_noise_dps = v; }},
      {"gyro_bias_walk_dps_sqrt_s",
       [](auto& c, double v) { c.heading.gyro_bias_walk_dps_sqrt_s = v; }},
      {"initial_gyro_bias_sd_dps",
       [](auto& c, double v) { c.heading.initial_gyro_bias_sd_dps = v; }},
      {"estimate_gyro_scale", [](auto& c, double v) { c.heading.estimate_gyro_scale = v != 0.0; }},
      {"compass_noise_frac", [](auto& c, double v) { c.heading.compass_noise_frac = v; }},
      {"compass_gate_chi2", [](auto& c, double v) { c.heading.compass_gate_chi2 = v; }},
      {"magnitude_gate_frac", [](auto& c, double v) { c.heading.magnitude_gate_frac = v; }},
      {"gps_course_min_speed_mps",
       [](auto& c, double v) { c.heading.gps_course_min_speed_mps = v; }},
      {"distance_noise_frac", [](auto& c, double v) { c.position.distance_noise_frac = v; }},
      {"initial_odo_scale_sd", [](auto& c, double v) { c.position.initial_odo_scale_sd = v; }},
      {"gps_gate_chi2", [](auto& c, double v) { c.position.gps_gate_chi2 = v; }},
      {"gps_uere_m", [](auto& c, double v) { c.gps_quality.uere_m = v; }},
      {"gps_default_sigma_m", [](auto& c, double v) { c.gps_quality.default_sigma_m = v; }},
      {"stationary_speed_mps", [](auto& c, double v) { c.stationary_speed_mps = v; }},
      {"max_time_jump_s", [](auto& c, double v) { c.max_time_jump_s = v; }},
      {"map_min_confidence", [](auto& c, double v) { c.map.min_confidence = v; }},
      {"road_heading_sd_deg", [](auto& c, double v) { c.map.road_heading_sd_deg = v; }},
      {"road_lateral_sd_m", [](auto& c, double v) { c.map.road_lateral_sd_m = v; }},
      {"lane_offset_m", [](auto& c, double v) { c.map.lane_offset_m = v; }},
      {"road_straight_window_m", [](auto& c, double v) { c.map.straight_window_m = v; }},
      {"road_straight_max_turn_deg", [](auto& c, double v) { c.map.straight_max_turn_deg = v; }},
      {"map_min_speed_mps", [](auto& c, double v) { c.map.min_speed_mps = v; }},
  };
  return keys;
}

void readConfigFile(const std::string& path, RunOptions& o) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the config file");
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw InputError(path, n, "expected 'key = value'");
    const std::string key = trim(line.substr(0, eq));
    const std::string val = trim(line.substr(eq + 1));
    const std::string where = path + ":" + std::to_string(n);
    try {
      if (key == "gyro_sign") {
        o.engine.gyro_sign = gyroSign(val, where);
      } else if (key == "compass_axes") {
        auto ax = parseCompassAxes(val);
        if (!ax) throw InputError(path, n, "compass_axes: '" + val + "' is not like x,-y");
        o.compass_axes = *ax;
      } else if (key == "date") {
        o.date = val;
      } else if (key == "declination_deg") {
        auto d = parseFiniteDouble(val);
        if (!d) throw InputError(path, n, "declination_deg: '" + val + "' is not a number");
        o.declination_deg = d;
      } else if (auto it = numericKeys().find(key); it != numericKeys().end()) {
        auto d = parseFiniteDouble(val);
        if (!d) throw InputError(path, n, key + ": '" + val + "' is not a number");
        it->second(o.engine, *d);
      } else {
        throw InputError(path, n, "unknown setting '" + key + "'");
      }
    } catch (const UsageError& e) {
      throw InputError(path, n, e.what());
    }
  }
}

}  // namespace

std::optional<CompassAxes> parseCompassAxes(const std::string& text) {
  std::vector<std::string> parts;
  splitCsvLine(text, parts);
  if (parts.size() != 2) return std::nullopt;
  CompassAxes a;
  auto one = [](std::string p, int& src, double& sign) {
    p = trim(p);
    sign = 1.0;
    if (!p.empty() && (p[0] == '-' || p[0] == '+')) {
      sign = p[0] == '-' ? -1.0 : 1.0;
      p.erase(0, 1);
    }
    if (p == "x")
      src = 0;
    else if (p == "y")
      src = 1;
    else
      return false;
    return true;
  };
  if (!one(parts[0], a.forward_src, a.forward_sign) || !one(parts[1], a.left_src, a.left_sign) ||
      a.forward_src == a.left_src) {
    return std::nullopt;
  }
  return a;
}

std::vector<FlagSpec> runFlagSpecs() {
  return {
      {"drive", "DRIVE.csv", "recorded drive log (CSV v1); required"},
      {"out", "TRACK.csv", "track output, one row per gyro sample; required"},
      {"map", "MAP.gpkg", "road map: online matching, road heading and position feedback"},
      {"route-out", "ROUTE.csv", "matched route (needs --map)"},
      {"geojson", "G.json",
       "estimated track, GPS fixes and (with --map) matched route as RFC 7946 GeoJSON"},
      {"gpx", "G.gpx", "estimated track as GPX 1.1"},
      {"gps", "on|off", "off ignores every GPS fix (default on)"},
      {"gps-outage", "A:B", "ignore GPS fixes with A <= time_s < B", true},
      {"start", "LAT,LON[,HEADING]", "initial position (and heading) before any GPS fix"},
      {"declination-deg", "D",
       "magnetic declination, east positive (default: World Magnetic Model)"},
      {"date", "YYYY-MM-DD", "date of the drive for the magnetic model (default today)"},
      {"gyro-sign", "1|-1", "-1 flips a gyro that reads positive turning left"},
      {"compass-axes", "SPEC", "file axes onto forward,left (default x,y; e.g. x,-y)"},
      {"no-gyro-scale", "", "do not estimate the gyro scale error (the paper's six states)"},
      {"no-road-feedback", "", "with --map: match, but feed nothing back to the filters"},
      {"no-road-heading", "", "with --map: feed the road position back, not its heading"},
      {"config", "FILE", "sensor conventions and filter settings, key = value lines"},
      {"state", "FILE", "warm start: read calibration and last position, update it at the end"},
      {"score-after", "S", "heading error counts from S seconds (default 120)"},
      {"quiet", "", "no progress line"},
  };
}

RunOptions buildRunOptions(const Args& args) {
  RunOptions o;
  if (auto c = args.value("config")) readConfigFile(*c, o);
  o.drive_path = args.required("drive");
  o.out_path = args.required("out");
  o.map_path = args.value("map");
  o.geojson_path = args.value("geojson");
  o.route_out = args.value("route-out");
  o.state_path = args.value("state");
  o.gpx_path = args.value("gpx");
  if (args.has("route-out") && !o.map_path) {
    throw UsageError("option --route-out needs --map");
  }
  if (auto g = args.value("gps")) {
    if (*g != "on" && *g != "off")
      throw UsageError("option --gps takes on or off, not '" + *g + "'");
    o.gps_off = *g == "off";
  }
  for (const auto& r : args.values("gps-outage"))
    o.gps_outages.push_back(parseRange("gps-outage", r));
  if (auto s = args.value("start")) parseStart(*s, o);
  if (auto d = args.number("declination-deg")) o.declination_deg = d;
  if (auto d = args.value("date")) o.date = d;
  if (auto g = args.value("gyro-sign")) o.engine.gyro_sign = gyroSign(*g, "option --gyro-sign");
  if (auto a = args.value("compass-axes")) {
    auto ax = parseCompassAxes(*a);
    if (!ax) throw UsageError("option --compass-axes: '" + *a + "' is not like x,-y");
    o.compass_axes = *ax;
  }
  if (args.has("no-gyro-scale")) o.engine.heading.estimate_gyro_scale = false;
  if (args.has("no-road-feedback")) {
    o.engine.map.heading_feedback = false;
    o.engine.map.position_feedback = false;
  }
  if (args.has("no-road-heading")) o.engine.map.heading_feedback = false;
  if (auto s = args.number("score-after")) o.score_after_s = *s;
  o.quiet = args.has("quiet");
  return o;
}

}  // namespace nav::cli
