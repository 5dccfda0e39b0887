// libFuzzer: the drive-log reader (CSV v1, plain).
#include "fuzz_input.hpp"
#include "nav/core/drive_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".csv", [](const std::string& path) {
    nav::DriveLogReader reader(path);
    nav::DriveLogRow row;
    while (reader.next(row)) {
    }
  });
}
