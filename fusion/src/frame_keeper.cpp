// The engine's plane and its convergence where the car is (frame_keeper.hpp).
#include "nav/fusion/frame_keeper.hpp"

#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

std::optional<double> FrameKeeper::updateGrid(const EastNorth& here, bool force) {
  if (!frame_) return std::nullopt;
  if (!force && grid_known_ &&
      std::hypot(here.east_m - grid_at_.east_m, here.north_m - grid_at_.north_m) <
          cfg_.grid_update_distance_m) {
    return std::nullopt;
  }
  const GridDistortion now = frame_->distortionAt(here);
  // grid heading = true heading - convergence: the same true heading under the new convergence.
  // Before the first look-up the heading was a true one (convergence taken as zero).
  const double turn = grid_.convergence_rad - now.convergence_rad;
  grid_ = now;
  grid_at_ = here;
  grid_known_ = true;
  return turn;
}

std::optional<Eigen::Vector2d> FrameKeeper::recentre(const EastNorth& here) {
  if (map_frame_ || !frame_) return std::nullopt;
  if (std::hypot(here.east_m, here.north_m) < cfg_.recentre_distance_m) return std::nullopt;
  // The new origin is the car: every position moves by minus the car's, and the heading turns
  // by the old plane's convergence here (the new one's is zero at its origin: updateGrid).
  const LatLon origin = frame_->reverse(here);
  frame_.emplace(origin);
  return Eigen::Vector2d(-here.east_m, -here.north_m);
}

double FrameKeeper::compassDeclinationDeg() const {
  return declination_deg_ - radToDeg(grid_.convergence_rad);
}

}  // namespace nav::fusion
