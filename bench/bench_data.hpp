#pragma once
// What several benchmarks need: the Monaco map imported by the navigator program, and a GPS
// fix where the simulated car truly is.
#include <cstdlib>
#include <string>

#include "nav/core/samples.hpp"
#include "nav/maps/road_network.hpp"
#include "nav/sim/road_drive.hpp"

namespace nav::bench {

/// Imports tests/data/osm/monaco.osm.pbf to `path` (once per call); aborts if it cannot.
inline std::string importMonaco(const std::string& path) {
  const std::string cmd = std::string(NAV_NAVIGATOR_EXE) + " import --quiet --osm " +
                          NAV_TEST_DATA_DIR + "/osm/monaco.osm.pbf --out " + path + " > /dev/null";
  if (std::system(cmd.c_str()) != 0) std::abort();
  return path;
}

/// A perfect fix at the car's true position, speed and heading.
inline GpsFix truthFix(const maps::RoadNetwork& net, const sim::TruthState& s) {
  GpsFix f;
  f.time_s = s.time_s;
  const LatLon p = net.frame().reverse({s.east_m, s.north_m});
  f.lat_deg = p.lat_deg;
  f.lon_deg = p.lon_deg;
  f.speed_mps = s.speed_mps;
  f.course_deg = s.heading_deg;
  return f;
}

}  // namespace nav::bench
