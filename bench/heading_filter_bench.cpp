// Cost of the heading filter's steps and of one engine step (Release build).
#include <benchmark/benchmark.h>

#include <cmath>

#include "nav/fusion/engine.hpp"
#include "nav/fusion/heading_filter.hpp"

namespace {

nav::fusion::HeadingFilter calibratedFilter() {
  nav::fusion::HeadingFilter f;
  f.setCompassCalibration(2.0, -1.0, 30.0, 29.0, 0.2, 0.2);
  f.initializeHeading(40.0, 1.0);
  return f;
}

void BM_PredictPlusCompassUpdate(benchmark::State& state) {
  nav::fusion::HeadingFilter f = calibratedFilter();
  double t = 0.0, h = 0.7;
  for (auto _ : state) {
    t += 0.1;
    h += 0.01;
    f.predict(0.1, 5.7, false);
    benchmark::DoNotOptimize(
        f.updateCompass(t, 30.0 * std::cos(h) + 2.0, 29.0 * std::sin(h) - 1.0));
  }
  state.SetLabel("one predict (eq. 17) + one compass update (eqs. 18-19)");
}
BENCHMARK(BM_PredictPlusCompassUpdate);

void BM_Predict(benchmark::State& state) {
  nav::fusion::HeadingFilter f = calibratedFilter();
  for (auto _ : state) {
    f.predict(0.01, 0.3, false);
    benchmark::DoNotOptimize(f.state());
  }
}
BENCHMARK(BM_Predict);

void BM_EngineGyroStep(benchmark::State& state) {
  nav::fusion::Engine e;
  nav::GpsFix fix;
  fix.lat_deg = 35.0;
  fix.lon_deg = 139.0;
  e.pushGps(fix);
  e.pushCompass({0.0, 30.0, 0.0});
  e.pushSpeed({0.0, 10.0, false});
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    e.pushGyro({t, 1.0});
    benchmark::DoNotOptimize(e.estimate());
  }
  state.SetLabel("gyro push: heading predict + dead reckoning + estimate()");
}
BENCHMARK(BM_EngineGyroStep);

}  // namespace
