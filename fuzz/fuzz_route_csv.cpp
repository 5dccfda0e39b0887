// libFuzzer: the route CSV readers (ROUTE.csv and a ground-truth route).
#include "fuzz_input.hpp"
#include "nav/core/route_score.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nav::fuzz::readInput(data, size, ".csv",
                       [](const std::string& path) { nav::readRouteCsv(path); });
  return nav::fuzz::readInput(data, size, ".csv",
                              [](const std::string& path) { nav::readTruthRouteCsv(path); });
}
