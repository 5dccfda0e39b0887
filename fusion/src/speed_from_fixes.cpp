#include "nav/fusion/speed_from_fixes.hpp"

#include <cmath>

#include "nav/core/local_frame.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/gps/fix_quality.hpp"

namespace nav::fusion {

std::optional<double> SpeedFromFixes::at(const GpsFix& f) {
  if (checkGpsFix(f) != SampleCheck::kOk) return std::nullopt;
  const GpsMotionCheck::Verdict motion = check_.check(f, gps::horizontalSigmaM(f, {}));
  std::optional<double> v;
  if (motion.speed_contradicted) {
    ++contradicted_;
    v = motion.motion_speed_mps;
  } else if (std::isfinite(f.speed_mps) && f.speed_mps >= 0.0) {
    v = f.speed_mps;
  } else if (last_) {
    const double dt = f.time_s - last_->time_s;
    if (dt > 0.0 && dt <= kMaxGapS) {
      v = geodesicDistanceM({last_->lat_deg, last_->lon_deg}, {f.lat_deg, f.lon_deg}) / dt;
    }
  }
  last_ = f;
  return v;
}

}  // namespace nav::fusion
