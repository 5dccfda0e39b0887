#pragma once
/// @file frame_keeper.hpp
/// The plane the engine's positions live in (LocalFrame): the map's when there is one, else
/// one set at the first position and re-centred on the car every
/// FrameConfig::recentre_distance_m; and the plane's meridian convergence and scale where the
/// car is (GridDistortion), looked up again as it moves. The filter's heading is the grid
/// heading; true directions (the GPS course, the declination, the estimate) meet it through the
/// convergence kept here. It says how the heading must turn and the position shift; the engine
/// applies that to the filter and the aids.
///
/// Real-time rules: a look-up costs one GeographicLib call; no allocation after the frame is
/// set; no exceptions.

#include <Eigen/Core>
#include <optional>

#include "nav/core/local_frame.hpp"
#include "nav/fusion/engine_config.hpp"

namespace nav::fusion {

class FrameKeeper {
 public:
  /// `map_frame`: the map's plane, kept for the whole drive (never re-centred).
  FrameKeeper(const FrameConfig& cfg, double declination_deg,
              const std::optional<LocalFrame>& map_frame)
      : cfg_(cfg),
        frame_(map_frame),
        map_frame_(map_frame.has_value()),
        declination_deg_(declination_deg) {}

  /// Sets the frame at `p` if there is none yet (once per drive, and at re-centring).
  void ensure(const LatLon& p) {
    if (!frame_) frame_.emplace(p);
  }
  const std::optional<LocalFrame>& frame() const { return frame_; }

  /// The convergence and scale at `here` (the car, in the frame), looked up again once it has
  /// moved FrameConfig::grid_update_distance_m since the last look-up (or when `force`).
  /// Returns the turn to give the heading (rad) so that it stays the same true heading under
  /// the new convergence; nothing when there was no look-up. Needs a frame.
  std::optional<double> updateGrid(const EastNorth& here, bool force);
  /// Without a map, once the car is FrameConfig::recentre_distance_m from the origin: a new
  /// frame on the car. Returns the shift every position takes (minus the car's position);
  /// the grid must then be looked up again (updateGrid with force).
  std::optional<Eigen::Vector2d> recentre(const EastNorth& here);

  const GridDistortion& grid() const { return grid_; }
  /// A true direction (the GPS course, a start heading) as a grid heading here, radians.
  double gridFromTrueRad(double true_rad) const { return true_rad - grid_.convergence_rad; }
  /// Declination as the user gave it (true = magnetic + this), degrees east.
  void setDeclinationDeg(double d) { declination_deg_ = d; }
  double declinationDeg() const { return declination_deg_; }
  /// What the compass is told: the declination less the convergence here, so that the compass
  /// gives grid headings.
  double compassDeclinationDeg() const;

 private:
  FrameConfig cfg_;
  std::optional<LocalFrame> frame_;
  bool map_frame_ = false;
  GridDistortion grid_;  ///< of frame_ at grid_at_ (identity until a position is known)
  EastNorth grid_at_;    ///< where grid_ was looked up
  bool grid_known_ = false;
  double declination_deg_ = 0.0;
};

}  // namespace nav::fusion
