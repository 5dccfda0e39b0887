#pragma once
/// @file sign_check.hpp
/// A wrong sign is caught, not driven silently. A yaw rate of the wrong sign (a gyro mounted
/// upside down, a log that counts left turns positive) mirrors every turn. Against the GPS
/// motion it shows at the first turns: the path dead-reckoned with the rate as given and with
/// the rate negated are both fitted to the fixes (heading_alignment.hpp); when the car has
/// turned enough, the one that fits far better says which sign is right. A compass whose
/// y axis points right instead of left turns the other way from the gyro.
///
/// Real-time rules: no allocation, no exceptions, O(1) per call.

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/heading_alignment.hpp"

namespace nav::fusion {

struct SignCheckConfig {
  bool enabled = true;
  double min_turn_deg = 90.0;  ///< the car turned this much (sum of |turn|) in a window
  double min_distance_m = 100.0;
  int min_fixes = 10;
  double min_chi2_ratio = 4.0;  ///< the other sign fits this much better: decided at once
  /// City GPS errors last for minutes, inflating both fits alike: a smaller ratio that holds
  /// for a while decides too.
  double sustained_chi2_ratio = 2.5;
  double sustained_s = 10.0;
  double max_window_s = 120.0;  ///< an undecided window starts again
  /// Compass: the raw compass heading turned the other way by at least this much while the
  /// gyro turned min_turn_deg.
  double compass_min_turn_deg = 45.0;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, enabled);
    NAV_SETTING(v, min_turn_deg);
    NAV_SETTING(v, min_distance_m);
    NAV_SETTING(v, min_fixes);
    NAV_SETTING(v, min_chi2_ratio);
    NAV_SETTING(v, sustained_chi2_ratio);
    NAV_SETTING(v, sustained_s);
    NAV_SETTING(v, max_window_s);
    NAV_SETTING(v, compass_min_turn_deg);
  }
};

enum class SignVerdict : std::uint8_t { kUnknown, kConfirmed, kFlipped };

class SignCheck {
 public:
  explicit SignCheck(const SignCheckConfig& cfg = {});

  /// One gyro step: bias-corrected heading change as the filter integrates it, true distance.
  void addMotion(double time_s, double turn_rad, double distance_m);
  /// A GPS fix (local frame) with its sigma; `bias_sd_rad_s` the sd of the filter's bias.
  void addFix(double time_s, const EastNorth& fix, double sigma_m, double bias_sd_rad_s);
  /// A compass reading (any unit, axes as configured).
  void addCompass(const Eigen::Vector2d& reading);

  SignVerdict gyro() const { return gyro_; }
  /// The compass's axes against the car's true turning: known once the gyro's sign is.
  SignVerdict compass() const;
  /// The raw compass turned the other way from the yaw rate as given (one of them is flipped;
  /// which one, the GPS motion tells: gyro()).
  bool compassOppositeGyro() const { return compass_vs_gyro_ == SignVerdict::kFlipped; }
  std::optional<double> gyroDecidedAtS() const { return gyro_at_s_; }
  std::optional<double> compassDecidedAtS() const { return compass_at_s_; }
  /// Distance driven when the gyro's verdict came, metres.
  double gyroDecidedAfterM() const { return gyro_after_m_; }
  /// Forgets the windows (a time jump); verdicts are kept.
  void reset();

 private:
  void decideGyro(double time_s);
  void decideCompass(double time_s);

  SignCheckConfig cfg_;
  HeadingAlignment as_given_, negated_;
  SignVerdict gyro_ = SignVerdict::kUnknown;
  SignVerdict compass_vs_gyro_ = SignVerdict::kUnknown;  ///< flipped: opposite ways
  std::optional<double> gyro_at_s_, compass_at_s_;
  double driven_m_ = 0.0;
  double gyro_after_m_ = 0.0;
  /// The window since it began: gyro turn and raw compass heading change; reset() assigns {}.
  struct Window {
    double gyro_turn_rad = 0.0;
    double compass_turn_rad = 0.0;
    std::optional<double> last_compass_heading_rad;
    std::optional<double> start_s;
    /// Since when each sign has fitted sustained_chi2_ratio better, without a break.
    std::optional<double> given_better_since_s, negated_better_since_s;
  } window_;
  double last_time_s_ = 0.0;
};

}  // namespace nav::fusion
