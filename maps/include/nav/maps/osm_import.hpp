#pragma once
/// @file osm_import.hpp
/// Reads OpenStreetMap (.osm.pbf, .osm, .osm.gz, .osm.bz2) with libosmium and keeps what a car
/// can drive, split at intersections into graph edges with every OSM node id kept.

#include <cstddef>
#include <functional>
#include <string>

#include "nav/maps/road_network_data.hpp"

namespace nav::maps {

struct OsmImportOptions {
  bool include_service = false;  ///< keep highway=service
};

struct OsmImportStats {
  std::size_t nodes_read = 0;
  std::size_t ways_read = 0;
  std::size_t drivable_ways = 0;
  std::size_t roads = 0;  ///< pieces written (graph edges, undirected)
  std::size_t restrictions = 0;
  std::size_t restrictions_skipped = 0;  ///< via a way, or of an unknown kind
  std::size_t missing_nodes = 0;         ///< way nodes without a location in the extract
};

/// Fraction of the input read, for a progress bar.
using ProgressFn = std::function<void(double)>;

/// Imports `path`. Throws nav::InputError (file and problem) for an unreadable, truncated or
/// corrupt file.
RoadNetworkData importOsm(const std::string& path, const OsmImportOptions& opt,
                          OsmImportStats& stats, const ProgressFn& progress = {});

}  // namespace nav::maps
