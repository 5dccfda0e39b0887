#include "trace_observations.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::cli {

std::vector<mapmatch::Observation> traceObservations(const gps::GpsTrace& trace,
                                                     const maps::RoadNetwork& net,
                                                     const ObservationOptions& opt,
                                                     std::vector<std::size_t>& fix_index) {
  std::vector<mapmatch::Observation> obs;
  const std::size_t every = std::max<std::size_t>(opt.every, 1);
  for (std::size_t i = opt.offset; i < trace.fixes.size(); i += every) {
    const GpsFix& f = trace.fixes[i];
    mapmatch::Observation o;
    o.time_s = f.time_s;
    o.position = net.frame().forward({f.lat_deg, f.lon_deg});
    o.sigma_m = gps::horizontalSigmaM(f, opt.quality);
    o.speed_mps = f.speed_mps;  // a stop's fixes are one observation (StopConfig)
    if (opt.use_heading && std::isfinite(f.course_deg) && f.speed_mps >= 3.0) {
      o.heading_rad = degToRad(f.course_deg);
    }
    if (!obs.empty()) {
      // The odometer and the gyro since the previous kept fix: the steps of the skipped ones too.
      double odo = 0.0, turn = 0.0;
      for (std::size_t k = fix_index.back() + 1; k <= i; ++k) {
        odo += trace.odometer_step_m[k];
        turn += trace.turn_step_deg[k];
      }
      o.distance_since_prev_m = odo;
      o.turn_since_prev_rad = degToRad(turn);
    }
    obs.push_back(o);
    fix_index.push_back(i);
  }
  if (opt.use_heading) mapmatch::deriveCourses(obs, {});
  return obs;
}

}  // namespace nav::cli
