#pragma once
// The matcher's observations of a GPS trace: every `every`-th fix from `offset`, its sigma, its
// course (above 3 m/s) and the car's odometer and gyro since the previous kept fix. `match` and
// `eval --every` share it.
#include <cstddef>
#include <vector>

#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/maps/road_network.hpp"

namespace nav::cli {

struct ObservationOptions {
  std::size_t every = 1;
  std::size_t offset = 0;
  bool use_heading = true;
  gps::FixQualityConfig quality;
};

/// The observations; `fix_index` gets the trace index of each.
std::vector<mapmatch::Observation> traceObservations(const gps::GpsTrace& trace,
                                                     const maps::RoadNetwork& net,
                                                     const ObservationOptions& opt,
                                                     std::vector<std::size_t>& fix_index);

}  // namespace nav::cli
