#include "run_setup.hpp"

#include <cstdio>
#include <iostream>

#include "map_area.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_samples.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/magnetic_declination.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/maps/geopackage.hpp"
#include "run_replay.hpp"

namespace nav::cli {
namespace {

/// The first GPS fix of the log, for the magnetic model's position (reads until one is found).
std::optional<GpsFix> firstFix(const RunOptions& o) {
  if (o.gps_off) return std::nullopt;
  DriveLogReader r(LineInput(o.drive_read_path, o.drive_path));
  DriveLogRow row;
  while (r.next(row)) {
    auto f = gpsFromRow(row);
    if (f && !gpsWithheld(o, f->time_s) && checkGpsFix(*f) == SampleCheck::kOk) return f;
  }
  return std::nullopt;
}

/// Every position the drive is known at (--start, the state's, the GPS fixes): the area of
/// the map to load.
std::vector<LatLon> drivePositions(const RunOptions& o, const RunSetup& s) {
  std::vector<LatLon> out;
  if (o.start_lat) out.push_back({*o.start_lat, *o.start_lon});
  if (s.state && s.state->has_position) out.push_back({s.state->lat_deg, s.state->lon_deg});
  if (o.gps_off) return out;
  DriveLogReader r(LineInput(o.drive_read_path, o.drive_path));
  DriveLogRow row;
  while (r.next(row)) {
    auto f = gpsFromRow(row);
    if (f && checkGpsFix(*f) == SampleCheck::kOk) out.push_back({f->lat_deg, f->lon_deg});
  }
  return out;
}

/// Where the drive starts: --start, else the first GPS fix, else the state file's position.
std::optional<LatLon> startPoint(const RunOptions& opt, const RunSetup& s) {
  if (opt.start_lat) return LatLon{*opt.start_lat, *opt.start_lon};
  // Read ahead only when something needs it.
  if (auto f = (opt.declination_deg && !s.map) ? std::nullopt : firstFix(opt)) {
    return LatLon{f->lat_deg, f->lon_deg};
  }
  if (s.state && s.state->has_position) return LatLon{s.state->lat_deg, s.state->lon_deg};
  return std::nullopt;
}

/// The engine works in the map's plane: a drive far outside it is the wrong map.
void checkMapCovers(const RunOptions& opt, const RunSetup& s) {
  if (s.map && s.where) requireMapCovers(*opt.map_path, *s.map, *s.where, "drive");
}

/// Declination: the flag, else the World Magnetic Model where the drive starts.
void findDeclination(const RunOptions& opt, RunSetup& s) {
  if (opt.declination_deg) {
    s.declination_deg = *opt.declination_deg;
    s.declination_note = "from --declination-deg";
    return;
  }
  if (!s.where) {
    s.declination_note = "no position known: 0 assumed";
    std::cerr << "navigator run: warning: no GPS fix and no --start: declination 0 assumed "
                 "(give --declination-deg)\n";
    return;
  }
  const auto year = decimalYearOfDrive(opt.date);
  if (!year) throw UsageError("option --date: '" + *opt.date + "' is not YYYY-MM-DD");
  const Declination d = worldMagneticDeclination(s.where->lat_deg, s.where->lon_deg, *year);
  s.declination_deg = d.declination_deg;
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%s at %.5f,%.5f, %s%s", d.model.c_str(), s.where->lat_deg,
                s.where->lon_deg, opt.date ? opt.date->c_str() : "today",
                d.extrapolated ? " (outside the model's years: extrapolated)" : "");
  s.declination_note = buf;
  if (d.extrapolated) std::cerr << "navigator run: warning: declination " << buf << '\n';
}

}  // namespace

void prepareRun(RunOptions& opt, RunSetup& s) {
  if (opt.state_path) {
    std::string why;
    s.state = fusion::readEngineState(*opt.state_path, why);
    s.state_writable = fusion::mayReplaceStateFile(*opt.state_path);
    if (!s.state) {
      std::cerr << "navigator run: warning: " << why << "; cold start"
                << (s.state_writable ? "" : " (the file is kept: no state is saved to it)") << '\n';
    }
  }
  if (opt.map_path && !s.map) {
    s.map = loadMapFor(
        *opt.map_path, opt.map_load,
        readsByArea(*opt.map_path, opt.map_load) ? drivePositions(opt, s) : std::vector<LatLon>{});
  }
  s.where = startPoint(opt, s);
  checkMapCovers(opt, s);
  findDeclination(opt, s);
  opt.engine.declination_deg = s.declination_deg;
}

}  // namespace nav::cli
