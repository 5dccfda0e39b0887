#pragma once
/// @file heading_alignment.hpp
/// The heading from the GPS motion, for a car with no compass and no GPS course. While the
/// heading is unknown the gyro still knows how the car turned since it started: the path
/// dead-reckoned in that "start frame" (relative heading phi, odometer distance) is the true
/// path rotated by the unknown initial heading theta0 and shifted by the unknown start p0. The
/// fixes then solve, by linear least squares, for
///   z_i = p0 + R(theta0) (d_i + db g_i),
/// with d_i the start-frame displacement, g_i its derivative with respect to a bias error db
/// (phi_true = phi - db (t - t0)), and unknowns (p0e, p0n, c, s, c db, s db), c = cos theta0,
/// s = sin theta0. The normal equations are accumulated fix by fix (O(1), no storage). The
/// heading counts as known once its sd, from the fixes' sd, the fit's residuals and the path's
/// extent, is below a bound: a car that has driven far enough for it to be known.
///
/// Real-time rules: no allocation, no exceptions, O(1) per call.

#include <Eigen/Core>
#include <optional>

#include "nav/core/local_frame.hpp"
#include "nav/core/settings.hpp"

namespace nav::fusion {

struct AlignmentConfig {
  double min_distance_m = 30.0;  ///< driven since the window started
  int min_fixes = 5;
  double max_heading_sd_deg = 15.0;  ///< known once the heading's sd is below this
  /// The fit takes fixes as independent; they are not (the receiver's correlated error): its
  /// covariance is multiplied by this squared.
  double sd_inflation = 2.0;
  double max_window_s = 180.0;               ///< a window that has not aligned by then starts again
  double min_scale = 0.8, max_scale = 1.25;  ///< |(c, s)| is the odometer scale: else no fit

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, min_distance_m);
    NAV_SETTING(v, min_fixes);
    NAV_SETTING(v, max_heading_sd_deg);
    NAV_SETTING(v, sd_inflation);
    NAV_SETTING(v, max_window_s);
    NAV_SETTING(v, min_scale);
    NAV_SETTING(v, max_scale);
  }
};

/// The solution: the state at the time of the last fix, and its covariance over
/// (theta, bias correction db, east, north).
struct AlignmentSolution {
  double heading_rad = 0.0;            ///< now (at the last motion step)
  double bias_correction_rad_s = 0.0;  ///< db: add to the bias the motion was integrated with
  EastNorth position;                  ///< now
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  double scale = 1.0;                 ///< |(c, s)|: the odometer scale the fit implies
  double residual_sigma_ratio = 1.0;  ///< a-posteriori sd / a-priori sd of the fixes
  double distance_m = 0.0;
  int fixes = 0;
};

class HeadingAlignment {
 public:
  explicit HeadingAlignment(const AlignmentConfig& cfg = {}) : cfg_(cfg) {}

  /// One motion step: the heading change `turn_rad` (bias-corrected with the bias the caller
  /// knows), the true distance `distance_m` (signed), over `dt_s` at time `time_s`.
  void addMotion(double time_s, double turn_rad, double distance_m);
  /// A fix in the local frame with its 1-sigma per axis; `prior_bias_sd_rad_s` is the sd of the
  /// bias the motion was integrated with.
  void addFix(double time_s, const EastNorth& fix, double sigma_m, double prior_bias_sd_rad_s);
  /// The current fit, if the heading is known well enough.
  std::optional<AlignmentSolution> solve() const;
  /// The fit whatever its quality (for the sign check), if there are enough fixes.
  std::optional<AlignmentSolution> fit() const;
  /// Sum of weighted squared residuals of the current fit and its degrees of freedom.
  double residualChi2() const;
  int degreesOfFreedom() const { return 2 * fixes_ - 6; }
  /// Starts a new window.
  void reset();
  /// The window is older than max_window_s.
  bool expired(double time_s) const;
  double distanceM() const { return distance_m_; }
  double turnedRad() const { return turned_abs_rad_; }
  int fixes() const { return fixes_; }

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  /// The parameters, or nullopt when the normal equations are singular.
  std::optional<Vector6> parameters() const;
  Matrix6 normalWithPrior() const;
  /// (theta_now, db, east_now, north_now) from the parameters.
  Eigen::Vector4d stateNow(const Vector6& q) const;

  AlignmentConfig cfg_;
  std::optional<double> t0_s_;
  double time_s_ = 0.0;
  double phi_rad_ = 0.0;                         ///< start-frame heading
  Eigen::Vector2d d_ = Eigen::Vector2d::Zero();  ///< start-frame displacement
  Eigen::Vector2d g_ = Eigen::Vector2d::Zero();  ///< d(displacement) / d(db)
  double distance_m_ = 0.0;
  double turned_abs_rad_ = 0.0;
  Matrix6 normal_ = Matrix6::Zero();
  Vector6 rhs_ = Vector6::Zero();
  double zwz_ = 0.0;  ///< sum of weighted squared fixes (for the residuals)
  double weight_sum_ = 0.0;
  int fixes_ = 0;
  EastNorth origin_;  ///< the first fix: fixes are taken relative to it (conditioning)
  double prior_bias_sd_ = 0.0;
};

}  // namespace nav::fusion
