// Cost of the coupled filter's steps and of one engine step without a map (Release build).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "latency.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/fusion/models/compass_model.hpp"
#include "nav/fusion/state_starts.hpp"
#include "nav/sim/sensor_models.hpp"
#include "nav/sim/urban_drive.hpp"

namespace {
using namespace nav;

/// A filter with every state live: heading, compass calibration, position.
fusion::NavFilter liveFilter() {
  fusion::NavFilter f;
  f.startHeading(0.7, 1e-4);
  f.start(fusion::compassCalibrationStart(Eigen::Vector4d(2.0, -1.0, 30.0, 29.0),
                                          Eigen::Matrix4d::Identity() * 0.04));
  f.startPosition(0.0, 0.0, 3.0);
  return f;
}

void BM_FilterPredict(benchmark::State& state) {
  fusion::NavFilter f = liveFilter();
  fusion::MotionStep step;
  step.dt_s = 0.01;
  step.yaw_rate_rad_s = 0.005;
  step.distance_m = 0.1;
  for (auto _ : state) {
    f.predict(step);
    benchmark::DoNotOptimize(f.state());
  }
  state.SetLabel("14 states: eq. 17, dead reckoning, GPS error decay; sparse F P F^T");
}
BENCHMARK(BM_FilterPredict);

void BM_FilterPredictPlusCompassUpdate(benchmark::State& state) {
  fusion::NavFilter f = liveFilter();
  fusion::MotionStep step;
  step.dt_s = 0.1;
  step.yaw_rate_rad_s = 0.1;
  step.distance_m = 1.0;
  double h = 0.7;
  for (auto _ : state) {
    h += 0.01;
    f.predict(step);
    const Eigen::Vector2d z(30.0 * std::cos(h) + 2.0, 29.0 * std::sin(h) - 1.0);
    benchmark::DoNotOptimize(
        f.apply(fusion::models::compassMeasurement(f.state(), z, 0.0, 0.6), 13.8));
  }
  state.SetLabel("one predict (eq. 17) + one compass update (eqs. 18-19), Joseph form");
}
BENCHMARK(BM_FilterPredictPlusCompassUpdate);

/// One engine step as a car makes it: gyro, speed and compass at 10 Hz, GPS at 1 Hz.
void BM_EngineStepNoMap(benchmark::State& state) {
  std::vector<double> ns;
  const LocalFrame frame({35.6812, 139.7671});
  for (auto _ : state) {
    fusion::Engine engine;
    sim::UrbanDrive drive({}, 7);
    sim::GyroSimulator gyro({}, 8);
    sim::CompassSimulator compass({}, 3000.0, 9);
    sim::GpsSimulator gps({}, 10);
    ns.clear();
    ns.reserve(30000);
    for (int i = 0; i < 30000; ++i) {  // 50 minutes at 10 Hz
      const sim::TruthState& s = drive.step(0.1);
      const double rate = gyro.measure(s.time_s, 0.1, s.yaw_rate_dps);
      const CompassSample c = compass.measure(s.time_s, s.heading_deg);
      const auto fix_error = gps.step(s.time_s);
      const auto t0 = std::chrono::steady_clock::now();
      engine.pushGyro({s.time_s, rate});
      engine.pushSpeed({s.time_s, s.speed_mps, false});
      engine.pushCompass(c);
      if (fix_error) {
        engine.pushGps(sim::simulatedFix(frame, s.time_s, {s.east_m, s.north_m}, s.speed_mps,
                                         s.heading_deg, *fix_error));
      }
      benchmark::DoNotOptimize(engine.estimate());
      ns.push_back(
          std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  bench::reportLatency(state, ns);
  state.SetLabel("gyro + speed + compass push (+ GPS at 1 Hz) and estimate(), no map");
}
BENCHMARK(BM_EngineStepNoMap)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
