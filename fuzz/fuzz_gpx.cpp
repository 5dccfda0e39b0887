// libFuzzer: the GPX 1.0/1.1 reader.
#include "fuzz_input.hpp"
#include "nav/gps/trace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".gpx",
                              [](const std::string& path) { nav::gps::readGpx(path); });
}
