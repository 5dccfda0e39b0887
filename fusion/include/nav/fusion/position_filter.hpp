#pragma once
/// @file position_filter.hpp
/// Dead reckoning: a small EKF over [east, north, odometer scale] in the drive's local tangent
/// plane. Distance (speedometer or odometer) is integrated along the heading filter's heading;
/// GPS fixes correct the position (with outlier gating) and GPS speed the odometer scale.
///
/// Real-time rules: no allocation, no exceptions, O(1) per call. One thread owns a filter.

#include <Eigen/Core>
#include <cstddef>

#include "nav/core/local_frame.hpp"
#include "nav/fusion/heading_filter.hpp"

namespace nav::fusion {

enum PositionIndex : int { kEast = 0, kNorth = 1, kOdoScale = 2, kPositionStateSize = 3 };
using PositionVector = Eigen::Matrix<double, kPositionStateSize, 1>;
using PositionMatrix = Eigen::Matrix<double, kPositionStateSize, kPositionStateSize>;

struct PositionFilterConfig {
  double distance_noise_frac = 0.01;  ///< along-track error per metre driven, 1-sigma
  /// Unmodelled motion (lane changes, slip, map-less wander), m/sqrt(s) while moving.
  double position_walk_m_sqrt_s = 0.3;
  double initial_odo_scale_sd = 0.03;  ///< odometer scale prior: 1 +- 3 %
  double odo_scale_walk_sqrt_s = 1e-5;
  double gps_gate_chi2 = 13.8;          ///< 2 dof, 99.9 %: a fix outside is a multipath jump
  int gps_reset_after_rejections = 10;  ///< this many in a row: trust GPS again (reset)
  double gps_speed_min_mps = 3.0;       ///< GPS speed calibrates the odometer above this
  double gps_speed_sd_mps = 0.3;
  double gps_speed_gate_chi2 = 10.8;
};

struct PositionCounters {
  std::size_t gps_fused = 0;
  std::size_t gps_rejected_outlier = 0;
  std::size_t gps_resets = 0;
  std::size_t gps_speed_fused = 0;
  std::size_t gps_speed_rejected = 0;
};

class PositionFilter {
 public:
  explicit PositionFilter(const PositionFilterConfig& cfg = {});

  /// Starts at a known point with a 1-sigma radius.
  void initialize(const EastNorth& p, double sd_m);
  bool initialized() const { return initialized_; }
  /// Widens the position by `sd_m` in every direction (the car may have moved unseen).
  void inflate(double sd_m);

  /// Integrates `distance_m` of measured travel (negative in reverse) along the true heading
  /// `heading_rad` whose variance is `heading_var_rad2`; `dt_s` drives the scale's random walk.
  void predict(double distance_m, double heading_rad, double heading_var_rad2, double dt_s);

  /// A GPS fix in the local frame with its 1-sigma horizontal error.
  MeasurementStatus updateGps(const EastNorth& p, double sigma_m);
  /// The car is on a road: its distance from the line through `on_road` with bearing
  /// `road_bearing_rad` is zero, within `sd_m`. Corrects the position across the road only.
  MeasurementStatus updateAcrossRoad(const EastNorth& on_road, double road_bearing_rad,
                                     double sd_m);
  /// The position is off by `correction` (measured minus estimated, e.g. a junction the car
  /// turned at, seen a moment ago) within `sd_m` per axis. Gated like a GPS fix; never resets.
  MeasurementStatus updateOffset(const Eigen::Vector2d& correction, double sd_m);
  /// GPS speed against the speedometer's reading at the same instant: calibrates the scale.
  MeasurementStatus updateGpsSpeed(double gps_speed_mps, double measured_speed_mps);

  /// Sets the odometer scale and its sd (warm start).
  void setOdoScale(double scale, double sd) {
    x_(kOdoScale) = scale;
    P_.row(kOdoScale).setZero();
    P_.col(kOdoScale).setZero();
    P_(kOdoScale, kOdoScale) = sd * sd;
  }
  EastNorth position() const { return {x_(kEast), x_(kNorth)}; }
  /// 1-sigma along the longer axis of the horizontal error ellipse.
  double positionSdM() const;
  double odoScale() const { return x_(kOdoScale); }
  const PositionVector& state() const { return x_; }
  const PositionMatrix& covariance() const { return P_; }
  const PositionCounters& counters() const { return counters_; }

 private:
  /// Gate, then fuse a direct measurement of [east, north] with innovation `y`, noise `sd_m`.
  MeasurementStatus fusePosition(const Eigen::Vector2d& y, double sd_m);

  PositionFilterConfig cfg_;
  PositionVector x_ = PositionVector(0.0, 0.0, 1.0);
  PositionMatrix P_ = PositionMatrix::Zero();
  bool initialized_ = false;
  int consecutive_rejections_ = 0;
  double distance_since_fix_m_ = 0.0;
  PositionCounters counters_;
};

}  // namespace nav::fusion
