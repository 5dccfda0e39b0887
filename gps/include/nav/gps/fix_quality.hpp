#pragma once
/// @file fix_quality.hpp
/// From what a receiver reports about a fix to the uncertainty the filters use.

#include "nav/core/samples.hpp"
#include "nav/core/settings.hpp"

namespace nav::gps {

/// How fix quality maps to a horizontal standard deviation.
struct FixQualityConfig {
  /// User equivalent range error: sigma = hdop * uere_m when only HDOP is given. Default 4 m.
  double uere_m = 4.0;
  /// Sigma when the fix carries neither gps_acc_m nor gps_hdop. Default 5 m.
  double default_sigma_m = 5.0;
  /// Floor on any sigma (receivers report optimistic accuracies). Default 1.5 m.
  double min_sigma_m = 1.5;
  /// Speed noise for gps_speed_mps, 1-sigma. Default 0.3 m/s.
  double speed_sigma_mps = 0.3;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, uere_m);
    NAV_SETTING(v, default_sigma_m);
    NAV_SETTING(v, min_sigma_m);
    NAV_SETTING(v, speed_sigma_mps);
  }
};

/// Where a fix's sigma came from.
enum class SigmaSource : unsigned char {
  kReceiverAccuracy,  ///< the receiver's own accuracy estimate (gps_acc_m)
  kDop,               ///< hdop * uere_m (a total error budget)
  kDefault,           ///< nothing reported: default_sigma_m
};

struct FixSigma {
  double sigma_m = 0.0;
  SigmaSource source = SigmaSource::kDefault;
};

/// 1-sigma horizontal error of a fix, metres, and its source: gps_acc_m when present, else
/// hdop * uere_m, else the default; never below min_sigma_m.
FixSigma fixSigma(const GpsFix& fix, const FixQualityConfig& cfg);
/// fixSigma(fix, cfg).sigma_m.
double horizontalSigmaM(const GpsFix& fix, const FixQualityConfig& cfg);

}  // namespace nav::gps
