#include "nav/gps/fix_quality.hpp"

#include <algorithm>
#include <cmath>

namespace nav::gps {

FixSigma fixSigma(const GpsFix& fix, const FixQualityConfig& cfg) {
  FixSigma s{cfg.default_sigma_m, SigmaSource::kDefault};
  if (std::isfinite(fix.acc_m) && fix.acc_m > 0.0) {
    s = {fix.acc_m, SigmaSource::kReceiverAccuracy};
  } else if (std::isfinite(fix.hdop) && fix.hdop > 0.0) {
    s = {fix.hdop * cfg.uere_m, SigmaSource::kDop};
  }
  s.sigma_m = std::max(s.sigma_m, cfg.min_sigma_m);
  return s;
}

double horizontalSigmaM(const GpsFix& fix, const FixQualityConfig& cfg) {
  return fixSigma(fix, cfg).sigma_m;
}

}  // namespace nav::gps
