#include "nav/sim/urban_drive.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::sim {

UrbanDrive::UrbanDrive(const UrbanDriveConfig& cfg, std::uint64_t seed) : cfg_(cfg), rng_(seed) {
  s_.heading_deg = wrap360Deg(cfg.initial_heading_deg);
  startLeg();
}

void UrbanDrive::startLeg() {
  phase_ = Phase::kLeg;
  leg_left_m_ = std::uniform_real_distribution<double>(cfg_.min_leg_m, cfg_.max_leg_m)(rng_);
  cruise_mps_ =
      std::uniform_real_distribution<double>(cfg_.min_cruise_mps, cfg_.max_cruise_mps)(rng_);
  const bool stop = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < cfg_.stop_probability;
  end_speed_mps_ = stop ? 0.0 : cfg_.turn_speed_mps;
}

void UrbanDrive::startTurn() {
  phase_ = Phase::kTurn;
  turn_left_deg_ = 90.0;
  // Random left or right, but head back towards the start when far from it.
  turn_sign_ = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < 0.5 ? -1.0 : 1.0;
  const double r = std::hypot(s_.east_m, s_.north_m);
  if (r > cfg_.home_radius_m) {
    const double home_deg = radToDeg(std::atan2(-s_.east_m, -s_.north_m));
    turn_sign_ = wrap180Deg(home_deg - s_.heading_deg) >= 0.0 ? 1.0 : -1.0;
  }
}

const TruthState& UrbanDrive::step(double dt_s) {
  s_.time_s += dt_s;
  double rate_dps = 0.0;
  switch (phase_) {
    case Phase::kLeg: {
      // Fastest speed from which the car can still brake to the end speed at the leg's end.
      const double allowed = std::sqrt(end_speed_mps_ * end_speed_mps_ +
                                       2.0 * cfg_.accel_mps2 * std::max(leg_left_m_, 0.0));
      const double target = std::min(cruise_mps_, allowed);
      const double dv =
          std::clamp(target - s_.speed_mps, -cfg_.accel_mps2 * dt_s * 1.5, cfg_.accel_mps2 * dt_s);
      s_.speed_mps = std::max(0.0, s_.speed_mps + dv);
      if (end_speed_mps_ == 0.0 && leg_left_m_ < 0.5) s_.speed_mps = 0.0;
      leg_left_m_ -= s_.speed_mps * dt_s;
      if (leg_left_m_ <= 0.5) {
        if (end_speed_mps_ == 0.0) {
          s_.speed_mps = 0.0;
          phase_ = Phase::kStopped;
          stop_left_s_ =
              std::uniform_real_distribution<double>(cfg_.min_stop_s, cfg_.max_stop_s)(rng_);
        } else {
          startTurn();
        }
      }
      break;
    }
    case Phase::kTurn: {
      s_.speed_mps = std::min(s_.speed_mps + cfg_.accel_mps2 * dt_s,
                              std::max(s_.speed_mps, cfg_.turn_speed_mps));
      s_.speed_mps = std::max(s_.speed_mps, 1.0);
      rate_dps = turn_sign_ * radToDeg(s_.speed_mps / cfg_.turn_radius_m);
      double turn = std::abs(rate_dps) * dt_s;
      if (turn >= turn_left_deg_) {
        turn = turn_left_deg_;
        rate_dps = turn_sign_ * turn / dt_s;
        startLeg();
      } else {
        turn_left_deg_ -= turn;
      }
      break;
    }
    case Phase::kStopped:
      s_.speed_mps = 0.0;
      stop_left_s_ -= dt_s;
      if (stop_left_s_ <= 0.0) {
        // Most stops are at junctions: the car then turns or goes on straight.
        if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) <
            cfg_.turn_after_stop_probability) {
          startTurn();
        } else {
          startLeg();
        }
      }
      break;
  }
  const double h_mid = degToRad(s_.heading_deg + 0.5 * rate_dps * dt_s);
  s_.east_m += s_.speed_mps * dt_s * std::sin(h_mid);
  s_.north_m += s_.speed_mps * dt_s * std::cos(h_mid);
  s_.distance_m += s_.speed_mps * dt_s;
  s_.heading_deg = wrap360Deg(s_.heading_deg + rate_dps * dt_s);
  s_.yaw_rate_dps = rate_dps;
  return s_;
}

}  // namespace nav::sim
