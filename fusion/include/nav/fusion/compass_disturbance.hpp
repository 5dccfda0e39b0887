#pragma once
/// @file compass_disturbance.hpp
/// Detects magnetic disturbances (traffic, buildings, railways: the paper's section 2.1 (4))
/// and changes of body magnetization from jumps of the magnetization each reading implies.
///
/// Over a second the gyro knows the car's rotation well, so the change of the compass output
/// between two readings is predicted by eqs. 15-16 whatever the offsets
/// (models::compassChangeOverTurn). A change of the reading beyond that prediction starts a
/// disturbance; it ends when the reading is back where the prediction from the last clean
/// reading puts it. If it has not come back after `persist_s`, the body magnetization itself
/// changed by the remaining shift. Only differences enter, so this works before the offsets
/// are known, and a correction of heading or calibration by the filter does not look like a
/// jump. O(window) per reading, no allocation.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

#include "nav/core/fixed_ring.hpp"
#include "nav/core/settings.hpp"
#include "nav/fusion/nav_state.hpp"

namespace nav::fusion {

struct CompassDisturbanceConfig {
  double window_s = 1.0;      ///< a reading is compared with the clean one this long before
  double onset_sigmas = 5.0;  ///< a jump this many sigmas starts a disturbance
  double end_sigmas = 3.0;    ///< back within this many sigmas of the reference: it ended
  double persist_s = 20.0;    ///< still displaced after this long: magnetization changed
  /// Time constant of the mean and spread of a displacement: a new magnetization is a steady
  /// shift, overlapping disturbances wander.
  double shift_time_constant_s = 2.0;
  /// A displacement steadier than this many reading sigmas is a new magnetization.
  double steady_sigmas = 3.0;
  /// A disturbance ends by the reference only while the reference still predicts: while the
  /// prediction's sigma (noise and the model's error over the rotation since) is within this
  /// many times a noise-only sigma. Past it (a turn with a poorly known calibration) it is held.
  double end_max_sigma_ratio = 4.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, window_s);
    NAV_SETTING(v, onset_sigmas);
    NAV_SETTING(v, end_sigmas);
    NAV_SETTING(v, persist_s);
    NAV_SETTING(v, shift_time_constant_s);
    NAV_SETTING(v, steady_sigmas);
    NAV_SETTING(v, end_max_sigma_ratio);
  }
};

/// What the detector needs of the filter at a reading.
struct CompassDisturbanceContext {
  const NavVector* state = nullptr;  ///< heading and calibration now
  double declination_rad = 0.0;
  double noise_sd = 0.0;        ///< one reading's noise
  double amp_sd = 0.0;          ///< sd of the semi-axes
  double heading_sd_rad = 0.0;  ///< sd of the heading
};

class CompassDisturbanceDetector {
 public:
  enum class Verdict : std::uint8_t {
    kClean,                ///< no disturbance: the reading may be fused
    kDisturbed,            ///< inside a disturbance: reject the reading
    kMagnetizationChange,  ///< displaced for persist_s: adopt persistentShift()
  };

  explicit CompassDisturbanceDetector(const CompassDisturbanceConfig& cfg = {}) : cfg_(cfg) {}

  /// `reading`: (Vx, Vy); `rotation_rad`: the gyro's integrated, bias-corrected rotation
  /// (any origin, not wrapped).
  Verdict update(double time_s, const Eigen::Vector2d& reading, double rotation_rad,
                 const CompassDisturbanceContext& c);

  /// The magnetization shift seen in the last seconds of a persistent displacement.
  const Eigen::Vector2d& persistentShift() const { return recent_mean_; }
  /// The time of the last clean reading before the current (or last) displacement.
  double referenceTimeS() const { return ref_.time_s; }
  bool disturbed() const { return disturbed_; }
  /// Ends a disturbance from outside: the reading fits the filter's calibrated model again
  /// (guards against a reference reading that was itself slightly disturbed).
  void endDisturbance(double time_s, const Eigen::Vector2d& reading, double rotation_rad);
  void reset();

 private:
  struct Entry {
    double time_s;
    Eigen::Vector2d reading;
    double rotation_rad;
  };
  const Entry* entryBefore(double time_s) const;
  /// The reading's change since `e` less what the rotation since explains; its sigma.
  Eigen::Vector2d residual(const Entry& e, const Eigen::Vector2d& reading, double rotation_rad,
                           const CompassDisturbanceContext& c, double& sigma) const;
  Verdict whileDisturbed(double time_s, double dt_s, const Eigen::Vector2d& reading,
                         double rotation_rad, const CompassDisturbanceContext& c);

  CompassDisturbanceConfig cfg_;
  FixedRing<Entry, 64> ring_;  ///< clean readings, newest first
  bool disturbed_ = false;
  Entry ref_{};
  double last_time_s_ = 0.0;
  Eigen::Vector2d recent_mean_ = Eigen::Vector2d::Zero();
  double recent_var_ = 0.0;
};

}  // namespace nav::fusion
