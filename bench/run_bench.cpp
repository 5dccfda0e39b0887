// Whole-process `navigator run` of a simulated 50-minute 10 Hz drive without a map.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "nav/sim/drive_simulator.hpp"

namespace {

const std::string& driveFile() {
  static const std::string path = [] {
    const std::string p = "/tmp/navigator_bench_drive_50min.csv";
    nav::sim::SimulatedDriveConfig cfg;
    cfg.duration_s = 3000.0;
    cfg.gyro.bias_dps = 0.3;
    cfg.gyro.bias_sine_amp_dps = 0.1;
    cfg.compass.burst_mean_interval_s = 60.0;
    std::ofstream out(p);
    nav::sim::writeSimulatedDrive(cfg, out);
    return p;
  }();
  return path;
}

void BM_RunWholeProcess50Min10Hz(benchmark::State& state) {
  const std::string cmd = std::string(NAV_NAVIGATOR_EXE) +
                          " run --quiet --declination-deg 0 --drive " + driveFile() +
                          " --out /tmp/navigator_bench_track.csv > /dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("navigator run failed");
  }
  state.counters["realtime_x"] = benchmark::Counter(
      3000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel("3000 s of drive, 30000 rows, GPS 1 Hz, compass and gyro 10 Hz");
}
BENCHMARK(BM_RunWholeProcess50Min10Hz)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
