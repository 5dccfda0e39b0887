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
#include "nav/fusion/drive_session.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/fusion/engine_state.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "nav_batch_c.hpp"

#ifndef NAV_VERSION_TEXT
#define NAV_VERSION_TEXT "0.0.0"
#endif

/// The engine behind a handle: the map it matches to, and the drive session that drives the
/// engine (as `navigator run` and `live` do), made with the settings of the config file.
struct nav_engine {
  std::optional<nav::maps::MemoryRoadNetwork> map;
  std::optional<nav::fusion::DriveSession> session;
  std::string error;
};

namespace nav::capi {
thread_local std::string t_create_error;
}  // namespace nav::capi

namespace {
using nav::capi::t_create_error;

/// Runs `f` on a valid handle; turns every exception into a status and the handle's error text
/// (cleared by a call that succeeds).
template <class F>
int guarded(const nav_engine* h, F&& f) {
  if (!h) return NAV_EINVAL;
  auto* m = const_cast<nav_engine*>(h);
  try {
    f(*m);
    m->error.clear();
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

/// A sample's argument out of its range: NAV_EINVAL, and the handle's error names it.
int invalid(const nav_engine* h, const std::string& why) {
  if (!h) return NAV_EINVAL;
  const_cast<nav_engine*>(h)->error = why;
  return NAV_EINVAL;
}

/// The session's settings from the config file: compass axes, declination, the drive's date.
nav::fusion::DriveSessionSettings sessionSettings(const nav::fusion::ConfigFileSettings& cfg,
                                                  const std::string& config_path) {
  nav::fusion::DriveSessionSettings s;
  s.compass_axes = cfg.compass_axes;
  s.declination_deg = cfg.declination_deg;
  const auto year = nav::decimalYearOfDrive(cfg.date);
  if (!year) throw nav::InputError(config_path, 0, "date: '" + *cfg.date + "' is not YYYY-MM-DD");
  s.decimal_year = *year;
  return s;
}

nav_engine* create(const char* map_path, const char* config_path) {
  auto h = std::make_unique<nav_engine>();
  nav::fusion::EngineConfig config;
  nav::fusion::ConfigFileSettings settings;
  if (config_path) {
    nav::fusion::readConfigFile(config_path, config, settings, [](const std::string&) {});
  }
  if (map_path) h->map.emplace(nav::maps::readGeoPackage(map_path));
  h->session.emplace(config, h->map ? &*h->map : nullptr,
                     sessionSettings(settings, config_path ? config_path : ""));
  return h.release();
}

/// A C fix as the engine's. Zero where zero cannot be a value (an HDOP, an accuracy: a fix
/// initialised with `= {0}`) reads as not given.
nav::GpsFix fromC(const nav_gps_fix& c) {
  nav::GpsFix f;
  f.time_s = c.time_s;
  f.lat_deg = c.lat_deg;
  f.lon_deg = c.lon_deg;
  f.acc_m = c.acc_m == 0.0 ? nav::kNaN : c.acc_m;
  f.speed_mps = c.speed_mps;
  f.course_deg = c.course_deg;
  f.hdop = c.hdop == 0.0 ? nav::kNaN : c.hdop;
  f.alt_m = c.alt_m;
  return f;
}

/// One instant of one sample through the session.
template <class Set>
int pushInstant(nav_engine* h, double time_s, Set&& set) {
  return guarded(h, [&](nav_engine& m) {
    nav::fusion::DriveInstant in;
    in.time_s = time_s;
    set(in);
    m.session->push(in);
  });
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
  return pushInstant(h, time_s, [&](nav::fusion::DriveInstant& in) {
    in.gyro = nav::GyroSample{time_s, yaw_rate_dps};
  });
}

int nav_push_compass(nav_engine* h, double time_s, double mag_x, double mag_y) {
  return pushInstant(h, time_s, [&](nav::fusion::DriveInstant& in) {
    in.compass = nav::CompassSample{time_s, mag_x, mag_y};
  });
}

int nav_push_speed(nav_engine* h, double time_s, double speed_mps, int reverse) {
  return pushInstant(h, time_s, [&](nav::fusion::DriveInstant& in) {
    in.speed = nav::SpeedSample{time_s, speed_mps, reverse != 0};
    in.reverse = reverse != 0;
  });
}

int nav_push_odometer(nav_engine* h, double time_s, double odometer_m, int reverse) {
  return pushInstant(h, time_s, [&](nav::fusion::DriveInstant& in) {
    in.odometer = nav::OdometerSample{time_s, odometer_m, reverse != 0};
    in.reverse = reverse != 0;
  });
}

int nav_push_gps(nav_engine* h, const nav_gps_fix* fix) {
  if (!fix) return invalid(h, "nav_push_gps: fix is NULL");
  const nav::GpsFix f = fromC(*fix);
  if (const char* why = nav::gpsFixProblem(f)) {
    return invalid(h, std::string("nav_push_gps: ") + why + " (fix not used)");
  }
  return pushInstant(h, f.time_s, [&](nav::fusion::DriveInstant& in) { in.fix = f; });
}

int nav_get_estimate(const nav_engine* h, nav_estimate* out) {
  if (!out) return NAV_EINVAL;
  return guarded(h, [&](nav_engine& m) {
    const nav::Estimate e = m.session->engine().estimate();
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
    m.session->setStart({lat_deg, lon_deg}, std::isfinite(heading_deg)
                                                ? std::optional<double>(heading_deg)
                                                : std::nullopt);
  });
}

int nav_set_declination(nav_engine* h, double declination_deg) {
  if (!std::isfinite(declination_deg) || std::abs(declination_deg) > 180.0) {
    if (h) h->error = "nav_set_declination: not a declination in degrees";
    return NAV_EINVAL;
  }
  return guarded(h, [&](nav_engine& m) { m.session->setDeclinationDeg(declination_deg); });
}

int nav_save_state(const nav_engine* h, const char* path) {
  if (!path) return NAV_EINVAL;
  return guarded(h, [&](nav_engine& m) {
    nav::fusion::writeEngineState(path, m.session->engine().saveState());
  });
}

int nav_restore_state(nav_engine* h, const char* path) {
  if (!path) return NAV_EINVAL;
  return guarded(h, [&](nav_engine& m) {
    std::string why;
    const auto state = nav::fusion::readEngineState(path, why);
    if (!state) throw nav::InputError(path, 0, why);
    m.session->restoreState(*state);
  });
}

const char* nav_last_error(const nav_engine* h) {
  return h ? h->error.c_str() : t_create_error.c_str();
}

}  // extern "C"
