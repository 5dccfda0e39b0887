// The C++ API from an installed navigator: the engine drives 60 s east on a straight road of a
// map made here, and prints where the World Magnetic Model was found.
#include <cstdio>

#include "nav/core/magnetic_declination.hpp"
#include "nav/fusion/engine.hpp"

int main() {
  const nav::Declination d = nav::worldMagneticDeclination(48.1, 11.5, 2026.5);
  std::printf("magnetic models: %s\n", nav::defaultMagneticDir().c_str());
  std::printf("declination at 48.1,11.5: %.2f deg\n", d.declination_deg);
  nav::fusion::EngineConfig cfg;
  cfg.declination_deg = d.declination_deg;
  nav::fusion::Engine engine(cfg);
  engine.setStart({48.1, 11.5}, 90.0);
  for (int i = 1; i <= 600; ++i) {
    const double t = 0.1 * i;
    engine.pushGyro({t, 0.0});
    engine.pushSpeed({t, 10.0, false});
  }
  const nav::Estimate e = engine.estimate();
  std::printf("after 60 s: %.6f,%.6f heading %.1f\n", e.lat_deg, e.lon_deg, e.heading_deg);
  return e.lon_deg > 11.5 + 0.007 ? 0 : 1;  // ~600 m east: 0.008 deg of longitude
}
