#include "nav/gps/fix_quality.hpp"

#include <algorithm>
#include <cmath>

namespace nav::gps {

double horizontalSigmaM(const GpsFix& fix, const FixQualityConfig& cfg) {
  double sigma = cfg.default_sigma_m;
  if (std::isfinite(fix.acc_m) && fix.acc_m > 0.0) {
    sigma = fix.acc_m;
  } else if (std::isfinite(fix.hdop) && fix.hdop > 0.0) {
    sigma = fix.hdop * cfg.uere_m;
  }
  return std::max(sigma, cfg.min_sigma_m);
}

}  // namespace nav::gps
