// libFuzzer: the map reader (a GeoPackage, SQLite) on arbitrary bytes.
#include "fuzz_input.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".gpkg", [](const std::string& path) {
    // What run and match do with a map: read it and build the routable network.
    const nav::maps::MemoryRoadNetwork net(nav::maps::readGeoPackage(path));
  });
}
