// navigator simulate: a drive log with ground truth on a real road map.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/magnetic_declination.hpp"
#include "nav/core/output_file.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav/sim/drive_simulator.hpp"
#include "progress.hpp"

namespace nav::cli {
namespace {

struct Interrupted {};  ///< thrown out of the simulation loop by its progress callback

constexpr const char* kHelp =
    "Usage: navigator simulate --map MAP.gpkg --out DRIVE.csv --duration S --seed N\n"
    "                          [--scenario NAME] [--truth-route GT.csv] [--gps-outage A:B]\n"
    "                          [--date YYYY-MM-DD] [--quiet]\n"
    "\n"
    "Drives a random route on the real road network with a realistic speed profile (limits by\n"
    "road class, slowing for turns, stops at some junctions), in its lane (right of a two-way\n"
    "road's centreline), on roads that lie a few metres off the map (a smooth map error), and\n"
    "writes what its sensors saw as a drive log with ground truth: gyro, compass, speed and\n"
    "odometer at 10 Hz, GPS at 1 Hz. Scenarios: urban (the default), paper (bias sine, a magnet\n"
    "at 300 s, disturbance bursts), body-effect, urban-canyon (GPS multipath), highway, ramps\n"
    "(exits and slip roads), gyro-only (no compass). The same seed gives the same drive. Figures\n"
    "from these drives are simulated.\n"
    "\n";

/// The scenario's sensors, as --scenario, --duration, --seed and --gps-outage set them.
sim::SimulatedDriveConfig sensorConfig(const Args& args, const std::string& name) {
  sim::SimulatedDriveConfig cfg;
  try {
    cfg = sim::scenario(name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("option --scenario: ") + e.what());
  }
  cfg.duration_s = args.number("duration").value_or(1800.0);
  constexpr double kMaxDurationS = 30.0 * 86400.0;  // a month of driving: the limit of a log
  if (!(cfg.duration_s > 0.0) || cfg.duration_s > kMaxDurationS) {
    throw UsageError("option --duration must be positive and at most 2592000 s (30 days)");
  }
  cfg.seed = static_cast<std::uint64_t>(args.number("seed").value_or(1.0));
  for (const auto& r : args.values("gps-outage")) {
    const auto [a, b] = parseRange("gps-outage", r);
    cfg.gps.outages.push_back({a, b});
  }
  return cfg;
}

/// The Earth's field at the map's centre on --date (default today), for the compass.
Declination fieldAt(const maps::RoadNetwork& net, const Args& args) {
  const auto date = args.value("date");
  const auto year = decimalYearOfDrive(date);
  if (!year) throw UsageError("option --date: '" + *date + "' is not YYYY-MM-DD");
  const LatLon centre = net.frame().origin();
  return worldMagneticDeclination(centre.lat_deg, centre.lon_deg, *year);
}

/// GT.csv: the driven route as consecutive node pairs.
void writeTruthRoute(std::ostream& out, const maps::RoadNetwork& net, const sim::RoadDrive& drive) {
  mapmatch::RoutePiece piece;
  piece.edges = drive.drivenEdges();
  piece.start_offset_m = drive.startOffsetM();
  piece.end_offset_m = drive.offsetM();
  const auto nodes = mapmatch::routeNodes(net, {piece});
  out << "from_node_id,to_node_id\n";
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (nodes[i].node != nodes[i - 1].node) {
      out << nodes[i - 1].node.value() << ',' << nodes[i].node.value() << '\n';
    }
  }
}

}  // namespace

int runSimulate(const Argv& argv) {
  Args args("simulate",
            {{"map", "MAP.gpkg", "road map made by navigator import; required"},
             {"out", "DRIVE.csv", "drive log to write; required"},
             {"duration", "S", "seconds to drive (default 1800, at most 30 days)"},
             {"seed", "N", "random seed (default 1)"},
             {"scenario", "NAME",
              "urban (default), paper, body-effect, urban-canyon, highway, ramps (exits and slip "
              "roads) or gyro-only"},
             {"truth-route", "GT.csv", "the driven route as from_node_id,to_node_id"},
             {"gps-outage", "A:B", "no GPS fix with A <= time_s < B", true},
             {"date", "YYYY-MM-DD", "date for the compass's declination (default today)"},
             {"quiet", "", "no progress line"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const std::string map_path = args.required("map");
  const std::string out_path = args.required("out");
  const std::optional<std::string> truth_path = args.value("truth-route");
  std::vector<std::string> outputs{out_path};
  if (truth_path) outputs.push_back(*truth_path);
  refuseOutputOverInput({map_path}, outputs);
  const std::string name = args.value("scenario").value_or("urban");
  sim::SimulatedDriveConfig cfg = sensorConfig(args, name);
  const maps::MemoryRoadNetwork net(maps::readGeoPackage(map_path));
  const Declination dec = fieldAt(net, args);
  cfg.compass.declination_deg = dec.declination_deg;
  cfg.compass.horizontal_field_ut = dec.horizontal_nt / 1000.0;
  sim::RoadDriveConfig road;
  road.prefer_highways = name == "highway";
  road.prefer_links = name == "ramps";
  if (road.prefer_highways || road.prefer_links) road.stop_probability = 0.02;
  sim::RoadDrive drive(net, road, cfg.seed);
  sim::SimulatedDriveSummary sum;
  OutputSet files;  // both outputs, or neither
  {
    Progress progress("navigator simulate", args.has("quiet"));
    try {
      sum = sim::writeRoadDrive(drive, net, cfg, files.add(out_path).stream(), [&](double f) {
        if (interrupted()) throw Interrupted{};
        progress.update(f);
      });
    } catch (const Interrupted&) {
      return interruptedExitStatus();  // `files` removes the temporary files
    }
    progress.done();
  }
  if (truth_path) writeTruthRoute(files.add(*truth_path).stream(), net, drive);
  files.commitAll();
  summaryToStandardErrorIfStreamed(outputs);
  std::printf("navigator simulate: %s on %s, scenario %s, seed %llu (simulated data)\n",
              out_path.c_str(), map_path.c_str(), name.c_str(),
              static_cast<unsigned long long>(cfg.seed));
  std::printf("%zu rows, %.0f s, %.1f km driven over %zu edges, %zu GPS fixes (%zu multipath)\n",
              sum.rows, cfg.duration_s, sum.distance_m / 1000.0, drive.drivenEdges().size(),
              sum.gps_fixes, sum.gps_outliers);
  std::printf("compass: field %.1f uT, declination %.2f deg (%s)\n",
              cfg.compass.horizontal_field_ut, cfg.compass.declination_deg, dec.model.c_str());
  return 0;
}

}  // namespace nav::cli
