// The smallest embedding of the engine: open a map, push samples as a live system would, read
// the estimate. Usage: embed_example MAP.gpkg LAT LON (a point on the map to start from).
// A live system pushes its own sensors where this program makes up a car driving straight
// north at 10 m/s (whatever the roads there do: the map's feedback follows its roads); see
// docs/ENGINE.md for the rules of the push API.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "nav/fusion/engine.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: embed_example MAP.gpkg LAT LON\n");
    return 2;
  }
  try {
    // Start-up: load the map once; the engine allocates here, not per sample.
    const nav::maps::MemoryRoadNetwork map(nav::maps::readGeoPackage(argv[1]));
    nav::fusion::Engine engine(nav::fusion::EngineConfig{}, &map);
    const double lat = std::atof(argv[2]), lon = std::atof(argv[3]);
    engine.setStart({lat, lon}, 0.0);  // heading 0 deg; or restoreState() from the last drive

    // The sample loop: gyro at 10 Hz, speed with it, a GPS fix each second (any order works;
    // the gyro's timestamps are the clock).
    for (int i = 1; i <= 600; ++i) {
      const double t = 0.1 * i;
      engine.pushSpeed({t, 10.0, false});
      engine.pushGyro({t, 0.0});
      if (i % 10 == 0) {
        nav::GpsFix fix;
        fix.time_s = t;
        fix.lat_deg = lat + t * 10.0 / 111320.0;  // north at 10 m/s
        fix.lon_deg = lon;
        fix.hdop = 1.0;
        fix.speed_mps = 10.0;
        fix.course_deg = 0.0;
        engine.pushGps(fix);
      }
      if (i % 100 == 0) {
        const nav::Estimate e = engine.estimate();  // a small value: copy it to other threads
        std::printf("t %5.1f s  %.6f %.6f  heading %6.2f deg (sd %.2f)  pos sd %.1f m  way %lld\n",
                    e.time_s, e.lat_deg, e.lon_deg, e.heading_deg, e.heading_sd_deg, e.pos_sd_m,
                    static_cast<long long>(e.way_id));
      }
    }
    const nav::fusion::EngineCounters c = engine.diagnostics().samples;
    std::printf("samples: gyro %zu, speed %zu, gps %zu; skipped %zu\n", c.gyro, c.speed, c.gps,
                c.skipped());
  } catch (const std::exception& e) {  // only start-up throws (the map); pushes never do
    std::fprintf(stderr, "embed_example: %s\n", e.what());
    return 2;
  }
  return 0;
}
