// The C ABI's fleet part (navigator/navigator.h): a shared map and `navigator batch`'s drive,
// listing and summary (apps/navigator/batch_job.hpp), for the Python fleet front end and any
// other scheduler. Every entry point catches: no exception crosses into C.
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <string>

#include "batch_drives.hpp"
#include "batch_job.hpp"
#include "nav/core/input_error.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav_batch_c.hpp"
#include "navigator/navigator.h"

struct nav_map {
  std::string path;
  std::shared_ptr<const nav::maps::MemoryRoadNetwork> net;
  double load_s = 0.0;
};

namespace {
using nav::capi::t_create_error;

/// A copy of `s` the caller frees with nav_free().
char* duplicate(const std::string& s) {
  char* out = static_cast<char*>(std::malloc(s.size() + 1));
  if (!out) throw std::bad_alloc();
  std::memcpy(out, s.c_str(), s.size() + 1);
  return out;
}

/// Runs `f`; turns every exception into a status and this thread's error text.
template <class F>
int guarded(F&& f) {
  t_create_error.clear();
  try {
    f();
    return NAV_OK;
  } catch (const nav::InputError& e) {
    t_create_error = e.what();
    return NAV_EIO;
  } catch (const std::bad_alloc&) {
    t_create_error = "out of memory";
    return NAV_ENOMEM;
  } catch (const nlohmann::json::exception& e) {
    t_create_error = std::string("not the JSON expected: ") + e.what();
    return NAV_EINVAL;
  } catch (const std::exception& e) {
    t_create_error = std::string("internal error: ") + e.what();
    return NAV_EINTERNAL;
  } catch (...) {
    t_create_error = "internal error: unknown exception";
    return NAV_EINTERNAL;
  }
}

/// The one drive at `path`, as a batch lists it.
nav::cli::BatchDrive driveAt(const std::string& path) {
  const auto drive = nav::cli::asBatchDrive(path);
  if (!drive) {
    throw nav::InputError(path, 0,
                          "neither a drive log (.csv, .csv.gz) nor a GPS trace (.gpx, .nmea)");
  }
  return *drive;
}

}  // namespace

extern "C" {

nav_map* nav_map_open(const char* map_gpkg) {
  nav_map* out = nullptr;
  if (!map_gpkg) {
    t_create_error = "nav_map_open: no path";
    return nullptr;
  }
  guarded([&] {
    auto m = std::make_unique<nav_map>();
    m->path = map_gpkg;
    const auto t0 = std::chrono::steady_clock::now();
    m->net =
        std::make_shared<const nav::maps::MemoryRoadNetwork>(nav::maps::readGeoPackage(map_gpkg));
    m->load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out = m.release();
  });
  return out;
}

void nav_map_close(nav_map* map) { delete map; }

double nav_map_load_seconds(const nav_map* map) { return map ? map->load_s : 0.0; }

int nav_batch_list(const char* drives_path, char** list_json) {
  if (!drives_path || !list_json) return NAV_EINVAL;
  *list_json = nullptr;
  return guarded([&] {
    nlohmann::json list = nlohmann::json::array();
    for (const nav::cli::BatchDrive& d : nav::cli::listDrives(drives_path)) {
      list.push_back({{"path", d.path}, {"stem", d.stem}, {"kind", driveKindName(d.kind)}});
    }
    *list_json = duplicate(list.dump());
  });
}

int nav_batch_drive(const nav_map* map, const char* drive_path, const char* out_dir,
                    const char* config_or_null, char** entry_json) {
  if (!map || !drive_path || !out_dir || !entry_json) return NAV_EINVAL;
  *entry_json = nullptr;
  return guarded([&] {
    const nav::cli::BatchDrive drive = driveAt(drive_path);
    nav::cli::BatchSettings settings{map->path, std::nullopt, out_dir};
    if (config_or_null) settings.config_path = config_or_null;
    const nav::cli::DriveResult r = nav::cli::runBatchDrive(settings, drive, map->net);
    *entry_json = duplicate(nav::cli::driveEntry(drive, r).dump());
  });
}

int nav_batch_finish(const char* map_path, const char* drives_from, const char* out_dir, int jobs,
                     double map_load_s, double wall_s, const char* entries_json,
                     char** summary_json) {
  if (!map_path || !drives_from || !out_dir || !entries_json || !summary_json || jobs < 1) {
    return NAV_EINVAL;
  }
  *summary_json = nullptr;
  return guarded([&] {
    const nlohmann::json entries = nlohmann::json::parse(entries_json);
    if (!entries.is_array()) throw nlohmann::json::type_error::create(302, "not an array", nullptr);
    const nlohmann::json summary =
        nav::cli::batchSummary({map_path, std::nullopt, out_dir}, drives_from,
                               static_cast<unsigned>(jobs), map_load_s, wall_s, entries);
    nav::cli::writeBatchSummary(out_dir, summary);
    *summary_json = duplicate(summary.dump());
  });
}

void nav_free(char* text) { std::free(text); }

}  // extern "C"
