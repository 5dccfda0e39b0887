#include "nav/sim/sensor_models.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::sim {
namespace {
double gauss(std::mt19937_64& rng, double sd) {
  if (sd <= 0.0) return 0.0;
  return std::normal_distribution<double>(0.0, sd)(rng);
}
double uniform(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}
}  // namespace

GyroSimulator::GyroSimulator(const GyroErrorModel& m, std::uint64_t seed) : m_(m), rng_(seed) {}

double GyroSimulator::measure(double t_s, double dt_s, double true_rate_dps) {
  walk_dps_ += gauss(rng_, m_.bias_walk_dps_sqrt_s * std::sqrt(std::max(dt_s, 0.0)));
  bias_now_dps_ = m_.bias_dps + walk_dps_ +
                  m_.bias_sine_amp_dps * std::sin(2.0 * kPi * t_s / m_.bias_sine_period_s);
  return (1.0 + m_.scale_error) * true_rate_dps + bias_now_dps_ + gauss(rng_, m_.noise_dps);
}

CompassSimulator::CompassSimulator(const CompassErrorModel& m, double duration_s,
                                   std::uint64_t seed)
    : m_(m), rng_(seed) {
  if (m_.burst_mean_interval_s > 0.0) {
    std::exponential_distribution<double> gap(1.0 / m_.burst_mean_interval_s);
    double t = m_.burst_first_s.value_or(0.5 * m_.burst_mean_interval_s);
    while (t < duration_s) {
      const double len = uniform(rng_, m_.burst_min_s, m_.burst_max_s);
      const double amp = uniform(rng_, m_.burst_min_ut, m_.burst_max_ut);
      const double dir = uniform(rng_, 0.0, 2.0 * kPi);
      bursts_.push_back({t, len, amp * std::cos(dir), amp * std::sin(dir)});
      // Bursts every ~mean interval, never overlapping.
      t += len + std::max(gap(rng_), 5.0);
    }
  }
}

std::pair<double, double> CompassSimulator::offsetAt(double t_s) const {
  double ox = m_.off_x_ut, oy = m_.off_y_ut;
  for (const MagnetizationStep& s : m_.steps) {
    if (t_s >= s.time_s) {
      ox = s.off_x;
      oy = s.off_y;
    }
  }
  return {ox, oy};
}

bool CompassSimulator::disturbed(double t_s) const {
  for (const Burst& b : bursts_) {
    if (t_s >= b.start_s && t_s < b.start_s + b.length_s) return true;
  }
  return false;
}

CompassSample CompassSimulator::measure(double t_s, double true_heading_deg) {
  const double psi_m = degToRad(true_heading_deg - m_.declination_deg);
  const auto [ox, oy] = offsetAt(t_s);
  double vx = m_.gain_x * m_.horizontal_field_ut * std::cos(psi_m) + ox;
  double vy = m_.gain_y * m_.horizontal_field_ut * std::sin(psi_m) + oy;
  for (const Burst& b : bursts_) {
    const double u = t_s - b.start_s;
    if (u < 0.0 || u >= b.length_s) continue;
    const double ramp = std::max(m_.burst_ramp_s, 1e-3);
    const double w = std::clamp(std::min(u, b.length_s - u) / ramp, 0.0, 1.0);
    vx += w * b.dx_ut;
    vy += w * b.dy_ut;
  }
  return {t_s, vx + gauss(rng_, m_.noise_ut), vy + gauss(rng_, m_.noise_ut)};
}

OdometerSimulator::OdometerSimulator(const OdometerErrorModel& m, std::uint64_t seed)
    : m_(m), rng_(seed) {}

double OdometerSimulator::measureSpeed(double true_speed_mps) {
  if (true_speed_mps <= 0.0) return 0.0;
  return std::max(0.0, true_speed_mps * (1.0 + m_.scale_error) + gauss(rng_, m_.speed_noise_mps));
}

double OdometerSimulator::advance(double true_distance_m) {
  measured_m_ += std::abs(true_distance_m) * (1.0 + m_.scale_error);
  if (m_.pulse_m > 0.0) return std::floor(measured_m_ / m_.pulse_m) * m_.pulse_m;
  return measured_m_;
}

GpsSimulator::GpsSimulator(const GpsErrorModel& m, std::uint64_t seed) : m_(m), rng_(seed) {}

bool GpsSimulator::inOutage(double t_s) const {
  return std::any_of(m_.outages.begin(), m_.outages.end(), [&](const GpsErrorModel::Outage& o) {
    return t_s >= o.start_s && t_s < o.end_s;
  });
}

std::optional<GpsSimulator::FixError> GpsSimulator::step(double t_s) {
  if (t_s + 1e-9 < next_fix_s_) return std::nullopt;
  next_fix_s_ = t_s + 1.0 / m_.rate_hz;
  if (inOutage(t_s)) return std::nullopt;
  FixError e{gauss(rng_, m_.noise_m), gauss(rng_, m_.noise_m), gauss(rng_, m_.speed_noise_mps),
             false};
  if (m_.outlier_probability > 0.0 && uniform(rng_, 0.0, 1.0) < m_.outlier_probability) {
    const double dir = uniform(rng_, 0.0, 2.0 * kPi);
    e.east_m += m_.outlier_m * std::cos(dir);
    e.north_m += m_.outlier_m * std::sin(dir);
    e.outlier = true;
  }
  return e;
}

GpsFix simulatedFix(const LocalFrame& frame, double time_s, const EastNorth& truth,
                    double speed_mps, double heading_deg, const GpsSimulator::FixError& e,
                    double hdop) {
  GpsFix f;
  f.time_s = time_s;
  const LatLon p = frame.reverse({truth.east_m + e.east_m, truth.north_m + e.north_m});
  f.lat_deg = p.lat_deg;
  f.lon_deg = p.lon_deg;
  f.hdop = hdop;
  f.speed_mps = std::max(0.0, speed_mps + e.speed_err_mps);
  if (speed_mps > 1.0) f.course_deg = heading_deg;
  return f;
}

}  // namespace nav::sim
