"""The navigator engine from Python, through its C ABI (libnavigator.so) with ctypes.

Pure Python, no compiled extension. The library is looked for, in order: $NAVIGATOR_LIBRARY,
the install prefix this package sits in (<prefix>/share/navigator/python/navigator ->
<prefix>/lib*/libnavigator.so), then the system's loader path.

    import navigator
    with navigator.Engine(map_path="map.gpkg") as eng:
        eng.push_gyro(0.1, 0.5)
        eng.push_gps(navigator.GpsFix(time_s=1.0, lat_deg=43.73, lon_deg=7.42))
        print(eng.estimate().heading_deg)

`replay_drive_log(path)` runs a recorded drive log (docs/INTERFACES.md) through an engine and
yields the estimate after every gyro row, as `navigator run` writes its TRACK rows.

Fleets: `Map(path)` loads a road map once; `Map.run(drive_log, out_dir)` and `Map.match(trace,
out_dir)` do what `navigator batch` does for one drive (outputs in out_dir/<stem>/, the drive's
summary entry returned as a dict); `list_drives()` and `finish_batch()` list a batch's drives
and write its summary the same way. `python3 -m navigator.fleet` runs them on a Dask cluster.
"""
import csv
import ctypes
import json
import glob
import gzip
import math
import os

__all__ = ["Engine", "GpsFix", "Estimate", "NavigatorError", "replay_drive_log", "library_path",
           "Map", "list_drives", "finish_batch"]

NAN = float("nan")
ABI_VERSION = 1


class NavigatorError(RuntimeError):
    """A failed call: the message is the library's nav_last_error() text."""


class GpsFix(ctypes.Structure):
    """nav_gps_fix: optional fields NaN when absent."""

    _fields_ = [(name, ctypes.c_double) for name in
                ("time_s", "lat_deg", "lon_deg", "acc_m", "speed_mps", "course_deg", "hdop",
                 "alt_m")]

    def __init__(self, time_s=0.0, lat_deg=0.0, lon_deg=0.0, acc_m=NAN, speed_mps=NAN,
                 course_deg=NAN, hdop=NAN, alt_m=NAN):
        super().__init__(time_s, lat_deg, lon_deg, acc_m, speed_mps, course_deg, hdop, alt_m)


class Estimate(ctypes.Structure):
    """nav_estimate: the engine's estimate (position NaN until known; way_id 0 unmatched)."""

    _fields_ = [("time_s", ctypes.c_double), ("lat_deg", ctypes.c_double),
                ("lon_deg", ctypes.c_double), ("heading_deg", ctypes.c_double),
                ("heading_sd_deg", ctypes.c_double), ("pos_sd_m", ctypes.c_double),
                ("speed_mps", ctypes.c_double), ("way_id", ctypes.c_longlong),
                ("match_conf", ctypes.c_double), ("source", ctypes.c_int),
                ("gyro_bias_dps", ctypes.c_double), ("gyro_scale", ctypes.c_double),
                ("mag_off_x", ctypes.c_double), ("mag_off_y", ctypes.c_double),
                ("mag_amp_x", ctypes.c_double), ("mag_amp_y", ctypes.c_double),
                ("odo_scale", ctypes.c_double)]


def library_path():
    """Where libnavigator.so is taken from (see the module's doc)."""
    env = os.environ.get("NAVIGATOR_LIBRARY")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    prefix = os.path.normpath(os.path.join(here, "..", "..", "..", ".."))
    for pattern in ("lib/libnavigator.so", "lib/*/libnavigator.so", "lib64/libnavigator.so"):
        found = sorted(glob.glob(os.path.join(prefix, pattern)))
        if found:
            return found[0]
    return "libnavigator.so"


_lib = None


def _library():
    global _lib
    if _lib is not None:
        return _lib
    lib = ctypes.CDLL(library_path())
    d, i, p = ctypes.c_double, ctypes.c_int, ctypes.c_void_p
    lib.nav_abi_version.restype = i
    lib.nav_version.restype = ctypes.c_char_p
    lib.nav_engine_create.restype = p
    lib.nav_engine_create.argtypes = [ctypes.c_char_p, ctypes.c_char_p]
    lib.nav_engine_destroy.argtypes = [p]
    lib.nav_last_error.restype = ctypes.c_char_p
    lib.nav_last_error.argtypes = [p]
    for name, args in (("nav_push_gyro", [p, d, d]), ("nav_push_compass", [p, d, d, d]),
                       ("nav_push_speed", [p, d, d, i]), ("nav_push_odometer", [p, d, d, i]),
                       ("nav_push_gps", [p, ctypes.POINTER(GpsFix)]),
                       ("nav_get_estimate", [p, ctypes.POINTER(Estimate)]),
                       ("nav_set_start", [p, d, d, d]), ("nav_set_declination", [p, d]),
                       ("nav_save_state", [p, ctypes.c_char_p]),
                       ("nav_restore_state", [p, ctypes.c_char_p])):
        f = getattr(lib, name)
        f.restype, f.argtypes = i, args
    cp = ctypes.POINTER(ctypes.c_void_p)  # char** (read as a pointer, freed with nav_free)
    lib.nav_map_open.restype = p
    lib.nav_map_open.argtypes = [ctypes.c_char_p]
    lib.nav_map_close.argtypes = [p]
    lib.nav_map_load_seconds.restype = d
    lib.nav_map_load_seconds.argtypes = [p]
    lib.nav_free.argtypes = [ctypes.c_void_p]
    for name, args in (("nav_batch_list", [ctypes.c_char_p, cp]),
                       ("nav_batch_drive", [p, ctypes.c_char_p, ctypes.c_char_p,
                                            ctypes.c_char_p, cp]),
                       ("nav_batch_finish", [ctypes.c_char_p, ctypes.c_char_p,
                                             ctypes.c_char_p, i, d, d, ctypes.c_char_p, cp])):
        f = getattr(lib, name)
        f.restype, f.argtypes = i, args
    if lib.nav_abi_version() != ABI_VERSION:
        raise NavigatorError("libnavigator ABI %d, this binding needs %d"
                             % (lib.nav_abi_version(), ABI_VERSION))
    _lib = lib
    return lib


def version():
    """The library's version text."""
    return _library().nav_version().decode()


def _path(p):
    return None if p is None else os.fsencode(p)


class _Handle:
    """A library handle freed by close(), by leaving a `with` block or by the collector."""

    _h = None

    def _open(self, handle, destroy):
        if not handle:
            raise NavigatorError(self._lib.nav_last_error(None).decode())
        self._h, self._destroy = handle, destroy

    def close(self):
        if self._h:
            self._destroy(self._h)
            self._h = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()


class Engine(_Handle):
    """One engine (not thread-safe). Use it as a context manager, or call close()."""

    def __init__(self, map_path=None, config_path=None):
        self._lib = _library()
        self._open(self._lib.nav_engine_create(_path(map_path), _path(config_path)),
                   self._lib.nav_engine_destroy)
        self._est = Estimate()

    def _check(self, status):
        if status != 0:
            raise NavigatorError(self._lib.nav_last_error(self._h).decode() or
                                 "status %d" % status)

    def push_gyro(self, time_s, yaw_rate_dps):
        self._check(self._lib.nav_push_gyro(self._h, time_s, yaw_rate_dps))

    def push_compass(self, time_s, mag_x, mag_y):
        self._check(self._lib.nav_push_compass(self._h, time_s, mag_x, mag_y))

    def push_speed(self, time_s, speed_mps, reverse=False):
        self._check(self._lib.nav_push_speed(self._h, time_s, speed_mps, int(bool(reverse))))

    def push_odometer(self, time_s, odometer_m, reverse=False):
        self._check(self._lib.nav_push_odometer(self._h, time_s, odometer_m, int(bool(reverse))))

    def push_gps(self, fix):
        self._check(self._lib.nav_push_gps(self._h, ctypes.byref(fix)))

    def set_start(self, lat_deg, lon_deg, heading_deg=NAN):
        self._check(self._lib.nav_set_start(self._h, lat_deg, lon_deg, heading_deg))

    def set_declination(self, declination_deg):
        self._check(self._lib.nav_set_declination(self._h, declination_deg))

    def save_state(self, path):
        self._check(self._lib.nav_save_state(self._h, _path(path)))

    def restore_state(self, path):
        self._check(self._lib.nav_restore_state(self._h, _path(path)))

    def estimate(self):
        """A fresh Estimate (a copy: later pushes do not change it)."""
        e = Estimate()
        self._check(self._lib.nav_get_estimate(self._h, ctypes.byref(e)))
        return e


def _json_call(lib, fn, *args):
    """Calls a nav_batch_* function whose last argument receives a JSON text; returns it parsed."""
    out = ctypes.c_void_p()
    status = fn(*args, ctypes.byref(out))
    if status != 0:
        raise NavigatorError(lib.nav_last_error(None).decode() or "status %d" % status)
    try:
        return json.loads(ctypes.string_at(out.value).decode())
    finally:
        lib.nav_free(out)


class Map(_Handle):
    """A road map loaded once (nav_map), shared read-only by any number of threads."""

    def __init__(self, path):
        self._lib = _library()
        self.path = os.fspath(path)
        self._open(self._lib.nav_map_open(_path(path)), self._lib.nav_map_close)
        self.load_s = self._lib.nav_map_load_seconds(self._h)

    def process(self, drive_path, out_dir, config_path=None):
        """One drive as `navigator batch` runs it (by its extension): the summary entry, a dict
        with drive, stem, kind, status ("ok" or "failed"), seconds, error and summary."""
        return _json_call(self._lib, self._lib.nav_batch_drive, self._h, _path(drive_path),
                          _path(out_dir), _path(config_path))

    def run(self, drive_log_path, out_dir, config_path=None):
        """`navigator run --map` of a drive log into out_dir/<stem>/ (see process())."""
        if not _kind_is(drive_log_path, "drive_log"):
            raise NavigatorError("%s: not a drive log (.csv, .csv.gz)" % drive_log_path)
        return self.process(drive_log_path, out_dir, config_path)

    def match(self, trace_path, out_dir):
        """`navigator match` of a GPS trace into out_dir/<stem>/ (see process())."""
        if not _kind_is(trace_path, "trace"):
            raise NavigatorError("%s: not a GPS trace (.gpx, .nmea)" % trace_path)
        return self.process(trace_path, out_dir)


def _kind_is(path, kind):
    name = os.path.basename(os.fspath(path))
    suffixes = (".csv", ".csv.gz") if kind == "drive_log" else (".gpx", ".nmea")
    return any(name.endswith(s) and len(name) > len(s) for s in suffixes)


def list_drives(drives_path):
    """The drives of a folder or a list file as `navigator batch --drives` takes them: a list of
    dicts with path, stem and kind."""
    lib = _library()
    return _json_call(lib, lib.nav_batch_list, _path(drives_path))


def finish_batch(map_path, drives_from, out_dir, jobs, map_load_s, wall_s, entries):
    """Writes out_dir/summary.json and summary.csv from the drives' entries (in the drives'
    order), as `navigator batch` does; returns the summary object. Loads no map."""
    lib = _library()
    return _json_call(lib, lib.nav_batch_finish, _path(map_path), _path(drives_from),
                      _path(out_dir), int(jobs), float(map_load_s), float(wall_s),
                      json.dumps(entries).encode())


def _cell(row, col, name):
    i = col.get(name)
    if i is None or i >= len(row) or row[i].strip() == "":
        return None
    return float(row[i])


def replay_drive_log(path, map_path=None, config_path=None):
    """Runs a drive log (plain or gzip) through a new engine; yields (row time, Estimate) after
    every row with a yaw rate (every row with a fix when the log has no yaw_rate_dps column),
    in the order `navigator run` pushes a row's samples."""
    opener = gzip.open if open(path, "rb").read(2) == b"\x1f\x8b" else open
    with opener(path, "rt", newline="") as f, Engine(map_path, config_path) as eng:
        lines = (line for line in f if line.strip() and not line.startswith("#"))
        reader = csv.reader(lines)
        col = {name.strip(): k for k, name in enumerate(next(reader))}
        gyro_log = "yaw_rate_dps" in col
        reverse = False
        for row in reader:
            t = _cell(row, col, "time_s")
            w = _cell(row, col, "yaw_rate_dps")
            if w is not None:
                eng.push_gyro(t, w)
            r = _cell(row, col, "reverse")
            if r is not None:
                reverse = r != 0.0
            odo = _cell(row, col, "odometer_m")
            if odo is not None:
                eng.push_odometer(t, odo, reverse)
            v = _cell(row, col, "speed_mps")
            if v is not None:
                eng.push_speed(t, v, reverse)
            mx, my = _cell(row, col, "mag_x"), _cell(row, col, "mag_y")
            if mx is not None and my is not None:
                eng.push_compass(t, mx, my)
            lat, lon = _cell(row, col, "gps_lat_deg"), _cell(row, col, "gps_lon_deg")
            if lat is not None and lon is not None:
                fix = GpsFix(t, lat, lon)
                for field, name in (("hdop", "gps_hdop"), ("acc_m", "gps_acc_m"),
                                    ("speed_mps", "gps_speed_mps"),
                                    ("course_deg", "gps_course_deg"), ("alt_m", "gps_alt_m")):
                    value = _cell(row, col, name)
                    if value is not None:
                        setattr(fix, field, value)
                try:
                    eng.push_gps(fix)
                except NavigatorError:
                    pass  # an implausible fix: refused (and named), as `navigator run` skips it
            if (w is not None) if gyro_log else (lat is not None and lon is not None):
                yield t, eng.estimate()


def _isnan(x):
    return isinstance(x, float) and math.isnan(x)
