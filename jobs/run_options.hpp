#pragma once
/// @file run_options.hpp
/// Options of `navigator run`: from the command line and an optional `--config FILE` of
/// `key = value` lines (flags win over the file).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "args.hpp"
#include "map_area.hpp"
#include "nav/fusion/config_file.hpp"
#include "nav/fusion/engine.hpp"

namespace nav::cli {

/// How the compass's file axes map to the vehicle's forward and left axes ("x,y" is identity,
/// "x,-y" flips a right-pointing y axis, "y,x" swaps them).
using fusion::CompassAxes;

struct RunOptions {
  std::string drive_path;
  /// The file the readers open: drive_path, or its spooled copy when it is a pipe (cmd_run).
  std::string drive_read_path;
  std::string out_path;
  std::optional<std::string> map_path;
  MapLoad map_load = MapLoad::kAuto;       ///< --map-load
  std::optional<std::string> report_path;  ///< --report
  std::optional<std::string> config_path;
  std::optional<std::string> route_out;
  std::optional<std::string> state_path;
  std::optional<std::string> geojson_path;
  std::optional<std::string> gpx_path;
  bool gps_off = false;
  std::vector<std::pair<double, double>> gps_outages;
  std::optional<double> start_lat, start_lon, start_heading_deg;
  std::optional<double> declination_deg;
  std::optional<std::string> date;
  CompassAxes compass_axes;
  double score_after_s = 120.0;
  double min_speed_mps = 0.0;
  double consistency_after_s = 30.0;
  bool smooth = false;  ///< backward pass: the smoothed track
  /// No look-ahead: the track as a live engine gives it (no replay with the GPS consensus's
  /// hindsight, no rows dead-reckoned back from the first position).
  bool causal = false;
  bool json = false;  ///< the summary as JSON
  bool quiet = false;
  fusion::EngineConfig engine;
};

/// The flag specs of `navigator run`.
std::vector<FlagSpec> runFlagSpecs();
/// Builds the options: the config file first (if any), then the flags. Throws UsageError for a
/// bad flag value and InputError (file, line) for a bad config file. With --print-config only
/// the config file and the engine's flags are read (no --drive or --out needed).
RunOptions buildRunOptions(const Args& args);
/// Applies a `--config` file to `o`. Throws InputError (file, line, key) for a bad file.
void readConfigFile(const std::string& path, RunOptions& o);
/// Every engine setting as `key = value` lines.
std::string printConfig(fusion::EngineConfig cfg);

}  // namespace nav::cli
