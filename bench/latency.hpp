#pragma once
// Percentiles of per-step latencies, reported as benchmark counters.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace nav::bench {

/// Sorts `ns` and sets median, p99, p99.9 and max counters in microseconds.
inline void reportLatency(benchmark::State& state, std::vector<double>& ns) {
  std::sort(ns.begin(), ns.end());
  auto pct = [&](double p) {
    return ns[static_cast<std::size_t>(p * static_cast<double>(ns.size() - 1))];
  };
  state.counters["median_us"] = pct(0.5) / 1000.0;
  state.counters["p99_us"] = pct(0.99) / 1000.0;
  state.counters["p999_us"] = pct(0.999) / 1000.0;
  state.counters["max_us"] = ns.back() / 1000.0;
}

}  // namespace nav::bench
