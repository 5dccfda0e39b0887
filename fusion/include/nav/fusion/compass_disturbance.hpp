#pragma once
/// @file compass_disturbance.hpp
/// Detects magnetic disturbances (traffic, buildings, railways: the paper's section 2.1 (4))
/// and changes of body magnetization from jumps of the magnetization each reading implies.
///
/// Over a second the gyro knows the car's rotation well, so the change of the compass output
/// between two readings is predicted by eqs. 15-16 whatever the offsets: dV = (rx Hi (cos psi -
/// cos psi'), ry Hi (sin psi - sin psi')). A change of V beyond that prediction starts a
/// disturbance; it ends when V is back where the prediction from the last clean reading puts
/// it. If it has not come back after `persist_s`, the body magnetization itself changed by the
/// remaining shift. Only differences enter, so this works before the offsets are known, and a
/// correction of heading or calibration by the filter does not look like a jump.
/// O(window) per reading, no allocation.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

namespace nav::fusion {

struct CompassDisturbanceConfig {
  double window_s = 1.0;      ///< io is compared with io this long ago
  double onset_sigmas = 5.0;  ///< a jump this many sigmas starts a disturbance
  double end_sigmas = 3.0;    ///< back within this many sigmas of the reference: it ended
  double persist_s = 20.0;    ///< still displaced after this long: magnetization changed
};

class CompassDisturbanceDetector {
 public:
  enum class Verdict : std::uint8_t {
    kClean,                ///< no disturbance: fuse the reading
    kDisturbed,            ///< inside a disturbance: reject the reading
    kMagnetizationChange,  ///< displaced for persist_s: adopt persistentOffset()
  };

  explicit CompassDisturbanceDetector(const CompassDisturbanceConfig& cfg = {}) : cfg_(cfg) {}

  /// What the detector needs of the filter at a reading.
  struct Model {
    double psi_rad;  ///< magnetic heading now
    double cos_psi, sin_psi;
    double amp_x, amp_y;  ///< rx Hi, ry Hi
    double noise_sd;      ///< one reading's noise
    double amp_sd;        ///< sd of the semi-axes
    double heading_sd_rad;
  };

  /// `reading`: (Vx, Vy); `gyro_angle_rad`: the gyro's integrated, bias-corrected rotation
  /// (any origin, not wrapped).
  Verdict update(double time_s, const Eigen::Vector2d& reading, double gyro_angle_rad,
                 const Model& m);

  /// The magnetization shift seen in the last seconds of a persistent displacement.
  const Eigen::Vector2d& persistentShift() const { return recent_mean_; }
  bool disturbed() const { return disturbed_; }
  /// Ends a disturbance from outside: the reading fits the filter's calibrated model again
  /// (guards against a reference reading that was itself slightly disturbed).
  void endDisturbance(double time_s, const Eigen::Vector2d& reading, double gyro_angle_rad);
  void reset();

 private:
  struct Entry {
    double time_s;
    Eigen::Vector2d reading;
    double gyro_angle_rad;
  };
  static constexpr std::size_t kRing = 64;
  const Entry* entryBefore(double time_s) const;
  void push(const Entry& e);

  CompassDisturbanceConfig cfg_;
  std::array<Entry, kRing> ring_{};
  std::size_t head_ = 0;  ///< next slot to write
  std::size_t size_ = 0;
  bool disturbed_ = false;
  Entry ref_{};
  Eigen::Vector2d recent_mean_ = Eigen::Vector2d::Zero();
  double recent_var_ = 0.0;
};

}  // namespace nav::fusion
