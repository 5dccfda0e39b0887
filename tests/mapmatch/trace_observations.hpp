#pragma once
// A GPS trace's fixes as matcher observations, as `navigator match` makes them for a GPX trace
// (every `every`-th fix; courses from the neighbouring fixes), for the matcher tests.
#include <vector>

#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/matcher.hpp"

namespace nav::test {

inline std::vector<mapmatch::Observation> observationsOf(const gps::GpsTrace& trace,
                                                         const maps::RoadNetwork& net,
                                                         std::size_t every = 1) {
  std::vector<mapmatch::Observation> obs;
  for (std::size_t i = 0; i < trace.fixes.size(); i += every) {
    const GpsFix& f = trace.fixes[i];
    mapmatch::Observation o;
    o.time_s = f.time_s;
    o.position = net.frame().forward({f.lat_deg, f.lon_deg});
    o.sigma_m = gps::horizontalSigmaM(f, {});
    o.speed_mps = f.speed_mps;
    obs.push_back(o);
  }
  mapmatch::deriveCourses(obs, {});
  return obs;
}

}  // namespace nav::test
