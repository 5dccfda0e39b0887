#pragma once
/// @file position_offset_model.hpp
/// A direct measurement of the car's position (not of a GPS fix: no receiver error), given as
/// the correction it implies: "the position is off by `correction` (measured minus estimated)".
/// Used where the map pins the car down at a junction it turned at. h(x) = (east, north).

#include <Eigen/Core>

#include "nav/fusion/kalman_update.hpp"

namespace nav::fusion::models {

/// h(x) = (east, north).
Eigen::Vector2d positionPrediction(const NavVector& x);
/// dh/dx: identity on (east, north).
NavJacobian<2> positionJacobian();
/// The correction `correction` (metres, measured minus estimated) within `sd_m` per axis.
Measurement<2> positionOffsetMeasurement(const Eigen::Vector2d& correction, double sd_m);

}  // namespace nav::fusion::models
