// libFuzzer: the --config reader with every key's range check.
#include "fuzz_input.hpp"
#include "run_options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".conf", [](const std::string& path) {
    nav::cli::RunOptions o;
    nav::cli::readConfigFile(path, o);
  });
}
