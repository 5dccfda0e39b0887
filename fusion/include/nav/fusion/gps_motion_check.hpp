#pragma once
/// @file gps_motion_check.hpp
/// A receiver's speed and course against its own fixes' motion. NMEA made from a GPX (the
/// usual way to replay one through gpsfake) says 0.00 knots and 0.00 degrees in every RMC
/// while the fixes move at 18 m/s; a receiver's Doppler can be off by a factor. Taken as
/// they are, the car stands still. So a fix's speed is compared with the distance to the oldest
/// fix 2-5 s before over the time between them, within what the fixes' own error allows over that
/// time: a speed below a third or above three times that motion is contradicted; so is a course
/// more than 90 deg from the motion's direction while the car clearly moves. A contradicted
/// speed or course is not used (and the motion's speed stands in for the speed where the
/// fixes are the only speed there is: speed_from_fixes.hpp).
///
/// Real-time rules: a fixed ring of recent fixes, no allocation, no exceptions.

#include <cstddef>
#include <optional>

#include "nav/core/fixed_ring.hpp"
#include "nav/core/samples.hpp"

namespace nav::fusion {

struct GpsMotionCheckConfig {
  double min_baseline_s = 2.0;  ///< the motion is measured over at least this long ...
  double max_baseline_s = 5.0;  ///< ... and at most this long
  double factor = 3.0;          ///< a speed below 1 / this or above this x the motion's
  double sigmas = 3.0;          ///< the fixes' error allowed over the baseline, in sds
  double max_course_gap_deg = 90.0;
};

class GpsMotionCheck {
 public:
  explicit GpsMotionCheck(const GpsMotionCheckConfig& cfg = {}) : cfg_(cfg) {}

  struct Verdict {
    bool speed_contradicted = false;
    bool course_contradicted = false;
    /// The fixes' own speed over the baseline, when there is one.
    std::optional<double> motion_speed_mps;
  };
  /// Judges `f` (its speed and course, when it has them) against the fixes before it; `sd_m`
  /// the fix's error that changes from fix to fix (its white part), and remembers `f`.
  Verdict check(const GpsFix& f, double sd_m);
  void reset() { ring_.clear(); }

 private:
  struct Past {
    double time_s, lat_deg, lon_deg;
  };
  GpsMotionCheckConfig cfg_;
  FixedRing<Past, 64> ring_;
};

}  // namespace nav::fusion
