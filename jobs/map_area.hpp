#pragma once
// Which part of a map a command loads: the whole map, or only the area of the drive's or the
// trace's positions (through the GeoPackage's R-tree), so that a country map opens in
// milliseconds and memory follows the drive, not the map.
#include <memory>
#include <string>
#include <vector>

#include "nav/core/local_frame.hpp"
#include "nav/maps/memory_road_network.hpp"

namespace nav::cli {

enum class MapLoad { kAuto, kWhole, kArea };

/// "--map-load auto|whole|area"; UsageError otherwise.
MapLoad parseMapLoad(const std::string& text);

/// Maps at least this big are read by area under kAuto (smaller ones whole: fast anyway).
inline constexpr std::uintmax_t kAreaLoadMinBytes = 32u << 20;
/// Roads within this of the positions' box are loaded (routes between sparse fixes, the car's
/// dead reckoning past the last fix).
inline constexpr double kAreaMarginM = 3000.0;

/// The map at `path` for a drive or trace at `positions`: the whole map, or (kArea; kAuto on
/// a map of kAreaLoadMinBytes or more) the roads within kAreaMarginM of their box. With no
/// position known, the whole map. Throws InputError as the readers do.
std::shared_ptr<const maps::MemoryRoadNetwork> loadMapFor(const std::string& path, MapLoad mode,
                                                          const std::vector<LatLon>& positions);

/// The one rule of `run` and `match` for a drive or trace the map does not cover: one that
/// starts at `start` further than 20 km beyond the map's roads (from its centre) is the wrong
/// map. Throws InputError naming `path` (exit status 2): "... this map does not cover the
/// drive". `what` names the input ("drive", "trace").
void requireMapCovers(const std::string& path, const maps::RoadNetwork& map, const LatLon& start,
                      const char* what);

/// Whether loadMapFor will read `path` by area (so the caller knows to collect positions).
bool readsByArea(const std::string& path, MapLoad mode);

}  // namespace nav::cli
