// libFuzzer: the TRACK.csv reader (navigator eval --track).
#include "fuzz_input.hpp"
#include "nav/core/track_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".csv", [](const std::string& path) {
    nav::TrackCsvReader reader(path);
    nav::TrackRow row;
    while (reader.next(row)) {
    }
  });
}
