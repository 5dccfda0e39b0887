// libFuzzer: the engine state file (run --state). A state it accepts must be finite, and
// writing it back must succeed.
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "fuzz_input.hpp"
#include "nav/fusion/engine_state.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nav::fuzz::readInput(data, size, ".state", [](const std::string& path) {
    std::string why;
    const auto s = nav::fusion::readEngineState(path, why);
    if (!s) return;
    if (!nav::fusion::nonFiniteField(*s).empty()) std::abort();  // a finding
    std::ostringstream out;
    nav::fusion::writeEngineState(out, *s);
  });
}
