/**
 * @file navigator.h
 * The navigator engine's C ABI (C99): for infotainment stacks written in C, Rust, Go, Java/JNI
 * or Python (ctypes). Link with `-lnavigator` (pkg-config navigator, or the CMake target
 * navigator::navigator).
 *
 * An engine is an opaque handle. Push the car's samples as they come, in time order per sensor
 * (the gyro's timestamps are the engine's clock), and read the estimate whenever it is wanted.
 * Rules:
 * - No C++ exception crosses this interface; every function returns a status (or NULL) and
 *   nav_last_error() says what went wrong.
 * - After nav_engine_create(), pushing a sample allocates no memory and takes bounded time.
 * - A sample with impossible values (NaN time, a speed below 0, a fix at 0,0, ...) is counted and
 *   skipped by the engine, as `navigator run` does; the push still returns NAV_OK. Only misuse
 *   (a NULL handle or pointer) returns NAV_EINVAL.
 * - A handle is not thread-safe: use one per thread, or lock around it.
 * - Units are in every field name; headings clockwise from true north, degrees.
 */
#ifndef NAVIGATOR_NAVIGATOR_H
#define NAVIGATOR_NAVIGATOR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The version of this interface; bumped when a struct or a signature changes. */
#define NAV_ABI_VERSION 1

/** Status codes. */
typedef enum nav_status {
  NAV_OK = 0,       /**< done */
  NAV_EINVAL = 1,   /**< a NULL handle or pointer, or an argument out of its range */
  NAV_EIO = 2,      /**< a file could not be read or written, or is not in its format */
  NAV_ENOMEM = 3,   /**< out of memory */
  NAV_EINTERNAL = 4 /**< a bug: please report it with nav_last_error()'s text */
} nav_status;

/** The engine: opaque. */
typedef struct nav_engine nav_engine;

/**
 * A GPS fix. Optional fields are NaN when the receiver did not give them; initialise a fix with
 * nav_gps_fix_init() and set what you have.
 */
typedef struct nav_gps_fix {
  double time_s;  /**< the sensors' clock, seconds */
  double lat_deg; /**< WGS 84 */
  double lon_deg;
  double acc_m;      /**< 1-sigma horizontal accuracy, metres (NaN: unknown) */
  double speed_mps;  /**< speed over ground (NaN: none) */
  double course_deg; /**< course over ground, clockwise from true north (NaN: none) */
  double hdop;       /**< horizontal dilution of precision (NaN: none) */
  double alt_m;      /**< altitude (NaN: none) */
} nav_gps_fix;

/** What last corrected the position (nav_estimate.source). */
typedef enum nav_source {
  NAV_SOURCE_NONE = 0,
  NAV_SOURCE_DEAD_RECKONING = 1,
  NAV_SOURCE_GPS = 2,
  NAV_SOURCE_MAP = 3
} nav_source;

/** The engine's estimate. Position fields are NaN until a position is known. */
typedef struct nav_estimate {
  double time_s;
  double lat_deg;
  double lon_deg;
  double heading_deg;    /**< [0, 360), NaN until a heading is known */
  double heading_sd_deg; /**< 1-sigma */
  double pos_sd_m;       /**< 1-sigma, the longer axis of the error ellipse */
  double speed_mps;
  long long way_id;     /**< OSM way of the matched road; 0 when unmatched (or no map) */
  double match_conf;    /**< the match's confidence in [0, 1]; NaN when unmatched */
  int source;           /**< a nav_source */
  double gyro_bias_dps; /**< the filter's calibration (the paper's states) */
  double gyro_scale;    /**< e of eq. 4: measured = (1 + e) true rate + bias */
  double mag_off_x;     /**< body magnetization, compass units */
  double mag_off_y;
  double mag_amp_x; /**< compass ellipse semi-axes */
  double mag_amp_y;
  double odo_scale; /**< true distance / measured distance */
} nav_estimate;

/** The library's version, "MAJOR.MINOR.PATCH". */
const char* nav_version(void);
/** NAV_ABI_VERSION of the library loaded (check it against the header's). */
int nav_abi_version(void);

/** Sets every optional field of `fix` to NaN and the others to 0. */
void nav_gps_fix_init(nav_gps_fix* fix);

/**
 * Creates an engine. `map_gpkg_or_null`: a road map made by `navigator import` (GeoPackage), or
 * NULL for no map. `config_or_null`: a `--config` file (docs/INTERFACES.md), or NULL for the
 * defaults. The magnetic declination is the config's `declination_deg`, else the World Magnetic
 * Model's (for the config's `date`, else today) where the car is first known: nav_set_start(),
 * the position of nav_restore_state(), else the first valid GPS fix; it applies from then on.
 * (`navigator run` reads ahead to the first fix, so compass samples before it use the same
 * declination; here they use 0 unless a start, a state or the config comes first.)
 * nav_set_declination() overrides it. The models are checked here: without them (and without
 * `declination_deg`) creation fails. Returns NULL on failure: nav_last_error(NULL) then says
 * why (in this thread).
 */
nav_engine* nav_engine_create(const char* map_gpkg_or_null, const char* config_or_null);
/** Frees the engine (NULL is allowed). */
void nav_engine_destroy(nav_engine* h);

/** Rate gyro about the vertical axis, raw, deg/s, positive turning right. */
int nav_push_gyro(nav_engine* h, double time_s, double yaw_rate_dps);
/** The two horizontal compass outputs, raw, any unit (the config's compass_axes apply). */
int nav_push_compass(nav_engine* h, double time_s, double mag_x, double mag_y);
/** Speedometer, m/s (>= 0); `reverse` non-zero when the car backs. */
int nav_push_speed(nav_engine* h, double time_s, double speed_mps, int reverse);
/** Cumulative odometer, metres; `reverse` non-zero when the car backs. */
int nav_push_odometer(nav_engine* h, double time_s, double odometer_m, int reverse);
/** A GPS fix (copied). */
int nav_push_gps(nav_engine* h, const nav_gps_fix* fix);

/** The current estimate into `out`. */
int nav_get_estimate(const nav_engine* h, nav_estimate* out);

/** Start position (and heading in degrees, NaN if unknown) before any GPS fix. */
int nav_set_start(nav_engine* h, double lat_deg, double lon_deg, double heading_deg);
/** Magnetic declination from now on, degrees east (true = magnetic + declination). */
int nav_set_declination(nav_engine* h, double declination_deg);

/**
 * Writes the calibration, position and heading for the next drive to `path` (the state file of
 * `navigator run --state`; written whole or not at all, mode 0600). NAV_EIO on failure.
 */
int nav_save_state(const nav_engine* h, const char* path);
/** Warm start from a state file. NAV_EIO (and the engine unchanged) if it cannot be used. */
int nav_restore_state(nav_engine* h, const char* path);

/**
 * The last error on `h` (or, for h == NULL, the last failed call of this thread that has no
 * engine handle: nav_engine_create(), nav_map_open(), nav_batch_*()): a message naming the file
 * and the problem; "" when there was none.
 */
const char* nav_last_error(const nav_engine* h);

/* ---- Fleets: one map, many drives (what `navigator batch` does) -------------------------- */

/** A road map loaded once and shared read-only: any number of threads may use it at once. */
typedef struct nav_map nav_map;

/** Loads a map made by `navigator import`. NULL on failure (nav_last_error(NULL) says why). */
nav_map* nav_map_open(const char* map_gpkg);
/** Frees the map (NULL is allowed); no nav_batch_drive() may be running on it. */
void nav_map_close(nav_map* map);
/** Seconds nav_map_open() took to load the map. */
double nav_map_load_seconds(const nav_map* map);

/**
 * The drives of a folder or of a list file, as `navigator batch --drives` takes them: a JSON
 * array of {"path", "stem", "kind"} ("drive_log" or "trace") in `*list_json`, to be freed with
 * nav_free(). NAV_EIO (and nav_last_error(NULL)) for a missing folder or list, a listed file of
 * another kind, two drives with one stem, or none at all.
 */
int nav_batch_list(const char* drives_path, char** list_json);

/**
 * Runs one drive as `navigator batch` does: a drive log (.csv, .csv.gz) replayed as `navigator
 * run --map`, a GPS trace (.gpx, .nmea) matched as `navigator match`, the outputs written to
 * `out_dir`/<stem>/ (`config_or_null`: engine settings for a drive log). Returns NAV_OK with the
 * drive's summary entry in `*entry_json` (JSON: drive, stem, kind, status "ok" or "failed",
 * seconds, error, summary; free it with nav_free()) whether the drive succeeded or not: a bad
 * drive is an entry, not an error. NAV_EINVAL for a NULL argument, NAV_EIO for a file of
 * another kind. Calls on different threads may share `map`.
 */
int nav_batch_drive(const nav_map* map, const char* drive_path, const char* out_dir,
                    const char* config_or_null, char** entry_json);

/**
 * Writes `out_dir`/summary.json and summary.csv as `navigator batch` does, from the drives'
 * entries (a JSON array of nav_batch_drive()'s entries, in the drives' order) and the batch's
 * figures (the map's path and load time, the list or folder of drives, the workers, the wall
 * time); the summary object in `*summary_json` (free with nav_free()). No map is loaded.
 */
int nav_batch_finish(const char* map_path, const char* drives_from, const char* out_dir,
                     int jobs, double map_load_s, double wall_s, const char* entries_json,
                     char** summary_json);

/** Frees a string the library returned (NULL is allowed). */
void nav_free(char* text);

#ifdef __cplusplus
}
#endif

#endif /* NAVIGATOR_NAVIGATOR_H */
