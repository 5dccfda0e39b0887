#pragma once
// The simulated drives of the paper's sections 4-5, run through the engine with the gyro, the
// speed (for standstills) and the compass only: the heading filter of the paper, no GPS.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/sim/sensor_models.hpp"
#include "nav/sim/urban_drive.hpp"

namespace nav::test {

struct PaperScenario {
  double duration_s = 3000.0;
  double dt_s = 0.1;  // 10 Hz
  std::uint64_t seed = 1;
  sim::GyroErrorModel gyro;        // noise 0.05 deg/s per sample
  sim::CompassErrorModel compass;  // H = 30 uT, noise 0.3 uT
  sim::UrbanDriveConfig drive;     // straights, 90-degree turns, stops, 8-16 m/s
  fusion::EngineConfig filter;
  PaperScenario() {
    compass.declination_deg = -7.4;  // Tokyo
    filter.declination_deg = -7.4;
    filter.compass.noise_frac = 0.3 / 30.0;  // the sensor of the scenario
    // The paper's six states and its steady bias (a bias-rate state extends eq. 6).
    filter.gyro.estimate_scale = false;
    filter.gyro.bias_walk_dps_sqrt_s = 2e-4;
  }
};

struct ScenarioTrace {
  std::vector<double> t_s, err_deg, gyro_only_err_deg, compass_only_err_deg;
  std::vector<double> off_x, off_y, amp_x, amp_y, bias_dps, true_bias_dps, sd_deg;
  fusion::CompassCounters counters;
  std::optional<double> calibrated_at_s;

  std::size_t indexAt(double t) const {
    return static_cast<std::size_t>(std::lower_bound(t_s.begin(), t_s.end(), t - 1e-9) -
                                    t_s.begin());
  }
  static double rms(const std::vector<double>& v, std::size_t from) {
    double s = 0.0;
    for (std::size_t i = from; i < v.size(); ++i) s += v[i] * v[i];
    return std::sqrt(s / static_cast<double>(v.size() - from));
  }
  static double maxAbs(const std::vector<double>& v, std::size_t from, std::size_t to) {
    double m = 0.0;
    for (std::size_t i = from; i < std::min(to, v.size()); ++i) m = std::max(m, std::abs(v[i]));
    return m;
  }
  double rmsAfter(double t0) const { return rms(err_deg, indexAt(t0)); }
  double maxAfter(double t0) const { return maxAbs(err_deg, indexAt(t0), err_deg.size()); }
  /// The share of samples from `t0` whose error is within k times the reported sd.
  double withinSdAfter(double t0, double k) const {
    std::size_t in = 0, n = 0;
    for (std::size_t i = indexAt(t0); i < err_deg.size(); ++i, ++n) {
      if (std::abs(err_deg[i]) <= k * sd_deg[i]) ++in;
    }
    return n ? static_cast<double>(in) / static_cast<double>(n) : 0.0;
  }
};

inline ScenarioTrace runPaperScenario(const PaperScenario& sc) {
  sim::UrbanDrive drive(sc.drive, sc.seed);
  sim::GyroSimulator gyro(sc.gyro, sc.seed + 1);
  sim::CompassSimulator compass(sc.compass, sc.duration_s, sc.seed + 2);
  fusion::Engine f(sc.filter);
  ScenarioTrace tr;
  const auto n = static_cast<std::size_t>(sc.duration_s / sc.dt_s);
  double gyro_only = drive.state().heading_deg;
  for (std::size_t i = 0; i < n; ++i) {
    const sim::TruthState& s = drive.step(sc.dt_s);
    const double w = gyro.measure(s.time_s, sc.dt_s, s.yaw_rate_dps);
    gyro_only += w * sc.dt_s;
    f.pushGyro({s.time_s, w});
    f.pushSpeed({s.time_s, s.speed_mps, false});
    const CompassSample c = compass.measure(s.time_s, s.heading_deg);
    f.pushCompass(c);
    const Estimate e = f.estimate();
    if (!std::isfinite(e.heading_deg)) continue;
    tr.t_s.push_back(s.time_s);
    tr.err_deg.push_back(wrap180Deg(e.heading_deg - s.heading_deg));
    tr.gyro_only_err_deg.push_back(wrap180Deg(gyro_only - s.heading_deg));
    const double compass_only = radToDeg(std::atan2(c.mag_y, c.mag_x)) + sc.compass.declination_deg;
    tr.compass_only_err_deg.push_back(wrap180Deg(compass_only - s.heading_deg));
    tr.off_x.push_back(e.mag_off_x);
    tr.off_y.push_back(e.mag_off_y);
    tr.amp_x.push_back(e.mag_amp_x);
    tr.amp_y.push_back(e.mag_amp_y);
    tr.bias_dps.push_back(e.gyro_bias_dps);
    tr.true_bias_dps.push_back(gyro.biasDps());
    tr.sd_deg.push_back(e.heading_sd_deg);
  }
  const fusion::Diagnostics d = f.diagnostics();
  tr.counters = d.compass;
  tr.calibrated_at_s = d.compass_calibrated_at_s;
  return tr;
}

}  // namespace nav::test
