// libFuzzer: the GPS trace reader as `navigator match` and `inspect` call it (the format
// sniffed from the content: GPX, NMEA or a drive log).
#include "fuzz_input.hpp"
#include "nav/gps/trace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".trace",
                              [](const std::string& path) { nav::gps::readGpsTrace(path); });
}
