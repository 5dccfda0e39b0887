// libFuzzer: the OpenStreetMap import of an .osm (XML) file.
#include "fuzz_input.hpp"
#include "nav/maps/osm_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".osm", [](const std::string& path) {
    nav::maps::OsmImportStats stats;
    nav::maps::importOsm(path, {}, stats, {});
  });
}
