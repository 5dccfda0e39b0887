// The C ABI (navigator/navigator.h) over nav::fusion::Engine: every entry point catches, so no
// exception crosses into C; errors are kept as text on the handle.
#include "navigator/navigator.h"

#include <cmath>
#include <exception>
#include <memory>
#include <new>
#include <optional>
#include <string>

#include "nav/core/input_error.hpp"
#include "nav/core/magnetic_declination.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/fusion/config_file.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/fusion/engine_state.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav_batch_c.hpp"

#ifndef NAV_VERSION_TEXT
#define NAV_VERSION_TEXT "0.0.0"
#endif

/// The engine behind a handle: the map it matches to, the settings of its config file, and the
/// declination rule of nav_engine_create().
struct nav_engine {
  std::optional<nav::maps::MemoryRoadNetwork> map;
  nav::fusion::EngineConfig config;
  nav::fusion::ConfigFileSettings settings;
  std::optional<nav::fusion::Engine> engine;
  bool declination_set = false;  ///< by the config or nav_set_declination()
  double decimal_year = 0.0;     ///< for the World Magnetic Model at the first fix
  std::string error;
};

namespace {}  // namespace

namespace nav::capi {
thread_local std::string t_create_error;
}  // namespace nav::capi

namespace {
using nav::capi::t_create_error;

/// Runs `f` on a valid handle; turns every exception into a status and the handle's error text.
template <class F>
int guarded(const nav_engine* h, F&& f) {
  if (!h) return NAV_EINVAL;
  auto* m = const_cast<nav_engine*>(h);
  try {
    f(*m);
    return NAV_OK;
  } catch (const nav::InputError& e) {
    m->error = e.what();
    return NAV_EIO;
  } catch (const std::bad_alloc&) {
    m->error = "out of memory";
    return NAV_ENOMEM;
  } catch (const std::exception& e) {
    m->error = std::string("internal error: ") + e.what();
    return NAV_EINTERNAL;
  } catch (...) {
    m->error = "internal error: unknown exception";
    return NAV_EINTERNAL;
  }
}

/// The drive's date as a decimal year: the config's `date`, else today.
double driveYear(const nav_engine& h, const std::string& config_path) {
  if (!h.settings.date) return nav::decimalYearToday();
  const auto y = nav::decimalYearFromIsoDate(*h.settings.date);
  if (!y)
    throw nav::InputError(config_path, 0, "date: '" + *h.settings.date + "' is not YYYY-MM-DD");
  return *y;
}

/// Where the car is first known (a start, a state file, else the first valid fix): the
/// declination of the World Magnetic Model there, unless the config or the user set one.
void declinationAt(nav_engine& h, double lat_deg, double lon_deg) {
  if (h.declination_set) return;
  h.declination_set = true;
  h.engine->setDeclinationDeg(
      nav::worldMagneticDeclination(lat_deg, lon_deg, h.decimal_year).declination_deg);
}

void declinationAtFirstFix(nav_engine& h, const nav::GpsFix& f) {
  if (!h.declination_set && nav::checkGpsFix(f) == nav::SampleCheck::kOk) {
    declinationAt(h, f.lat_deg, f.lon_deg);
  }
}

/// Samples the gyro did not accompany: the engine bridges a gyro gap at their time, as
/// `navigator run` does for a drive-log row without a yaw rate.
void bridge(nav_engine& h, double t) { h.engine->bridgeGyroGap(t); }

nav_engine* create(const char* map_path, const char* config_path) {
  auto h = std::make_unique<nav_engine>();
  if (config_path) {
    nav::fusion::readConfigFile(config_path, h->config, h->settings, [](const std::string&) {});
  }
  h->decimal_year = driveYear(*h, config_path ? config_path : "");
  if (h->settings.declination_deg) {
    h->config.declination_deg = *h->settings.declination_deg;
    h->declination_set = true;
  } else {
    // Fail here, not at the first fix, when the models cannot be read.
    (void)nav::worldMagneticDeclination(0.0, 0.0, h->decimal_year);
  }
  if (map_path) h->map.emplace(nav::maps::readGeoPackage(map_path));
  h->engine.emplace(h->config, h->map ? &*h->map : nullptr);
  return h.release();
}

}  // namespace

extern "C" {

const char* nav_version(void) { return NAV_VERSION_TEXT; }

int nav_abi_version(void) { return NAV_ABI_VERSION; }

void nav_gps_fix_init(nav_gps_fix* fix) {
  if (!fix) return;
  const double nan = std::nan("");
  *fix = nav_gps_fix{0.0, 0.0, 0.0, nan, nan, nan, nan, nan};
}

nav_engine* nav_engine_create(const char* map_gpkg_or_null, const char* config_or_null) {
  t_create_error.clear();
  try {
    return create(map_gpkg_or_null, config_or_null);
  } catch (const std::bad_alloc&) {
    t_create_error = "out of memory";
  } catch (const std::exception& e) {
    t_create_error = e.what();
  } catch (...) {
    t_create_error = "internal error: unknown exception";
  }
  return nullptr;
}

void nav_engine_destroy(nav_engine* h) { delete h; }

int nav_push_gyro(nav_engine* h, double time_s, double yaw_rate_dps) {
  return guarded(h, [&](nav_engine& m) { m.engine->pushGyro({time_s, yaw_rate_dps}); });
}

int nav_push_compass(nav_engine* h, double time_s, double mag_x, double mag_y) {
  return guarded(h, [&](nav_engine& m) {
    bridge(m, time_s);
    const nav::CompassSample c{time_s, mag_x, mag_y};
    m.engine->pushCompass(
        m.settings.compass_axes ? nav::fusion::onCarAxes(c, *m.settings.compass_axes) : c);
  });
}

int nav_push_speed(nav_engine* h, double time_s, double speed_mps, int reverse) {
  return guarded(h, [&](nav_engine& m) {
    bridge(m, time_s);
    m.engine->pushSpeed({time_s, speed_mps, reverse != 0});
  });
}

int nav_push_odometer(nav_engine* h, double time_s, double odometer_m, int reverse) {
  return guarded(h, [&](nav_engine& m) {
    bridge(m, time_s);
    m.engine->pushOdometer({time_s, odometer_m, reverse != 0});
  });
}

int nav_push_gps(nav_engine* h, const nav_gps_fix* fix) {
  if (!fix) return NAV_EINVAL;
  return guarded(h, [&](nav_engine& m) {
    nav::GpsFix f;
    f.time_s = fix->time_s;
    f.lat_deg = fix->lat_deg;
    f.lon_deg = fix->lon_deg;
    f.acc_m = fix->acc_m;
    f.speed_mps = fix->speed_mps;
    f.course_deg = fix->course_deg;
    f.hdop = fix->hdop;
    f.alt_m = fix->alt_m;
    bridge(m, f.time_s);
    declinationAtFirstFix(m, f);
    m.engine->pushGps(f);
  });
}

int nav_get_estimate(const nav_engine* h, nav_estimate* out) {
  if (!out) return NAV_EINVAL;
  return guarded(h, [&](nav_engine& m) {
    const nav::Estimate e = m.engine->estimate();
    *out = nav_estimate{
        e.time_s,        e.lat_deg,    e.lon_deg,   e.heading_deg, e.heading_sd_deg,
        e.pos_sd_m,      e.speed_mps,  e.way_id,    e.match_conf,  static_cast<int>(e.source),
        e.gyro_bias_dps, e.gyro_scale, e.mag_off_x, e.mag_off_y,   e.mag_amp_x,
        e.mag_amp_y,     e.odo_scale};
  });
}

int nav_set_start(nav_engine* h, double lat_deg, double lon_deg, double heading_deg) {
  if (!(std::abs(lat_deg) <= 90.0) || !(std::abs(lon_deg) <= 180.0)) {
    if (h) h->error = "nav_set_start: latitude or longitude out of range";
    return NAV_EINVAL;
  }
  return guarded(h, [&](nav_engine& m) {
    declinationAt(m, lat_deg, lon_deg);
    m.engine->setStart({lat_deg, lon_deg}, std::isfinite(heading_deg)
                                               ? std::optional<double>(heading_deg)
                                               : std::nullopt);
  });
}

int nav_set_declination(nav_engine* h, double declination_deg) {
  if (!std::isfinite(declination_deg) || std::abs(declination_deg) > 180.0) {
    if (h) h->error = "nav_set_declination: not a declination in degrees";
    return NAV_EINVAL;
  }
  return guarded(h, [&](nav_engine& m) {
    m.declination_set = true;
    m.engine->setDeclinationDeg(declination_deg);
  });
}

int nav_save_state(const nav_engine* h, const char* path) {
  if (!path) return NAV_EINVAL;
  return guarded(
      h, [&](nav_engine& m) { nav::fusion::writeEngineState(path, m.engine->saveState()); });
}

int nav_restore_state(nav_engine* h, const char* path) {
  if (!path) return NAV_EINVAL;
  return guarded(h, [&](nav_engine& m) {
    std::string why;
    const auto state = nav::fusion::readEngineState(path, why);
    if (!state) throw nav::InputError(path, 0, why);
    if (state->has_position) declinationAt(m, state->lat_deg, state->lon_deg);
    m.engine->restoreState(*state);
  });
}

const char* nav_last_error(const nav_engine* h) {
  return h ? h->error.c_str() : t_create_error.c_str();
}

}  // extern "C"
