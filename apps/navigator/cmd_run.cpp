// navigator run: replays a recorded drive through the engine (heading filter, dead reckoning,
// GPS correction) and writes TRACK.csv, one row per gyro sample.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_samples.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/local_frame.hpp"
#include "nav/core/magnetic_declination.hpp"
#include "nav/core/track_score.hpp"
#include "nav/core/track_writer.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "progress.hpp"
#include "run_options.hpp"
#include "score_print.hpp"
#include "track_export.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator run --drive DRIVE.csv --out TRACK.csv [OPTIONS]\n"
    "\n"
    "Replays a recorded drive (CSV v1, plain or gzip) through the engine: the heading Kalman\n"
    "filter (gyro + compass, GPS course), dead reckoning along that heading, and GPS fixes when\n"
    "present and trusted. With --map, the position is matched to the road network online with\n"
    "the car's odometer and gyro, and confident matches feed back: the road's heading into the\n"
    "filter, the road's position across it and, at junction turns, along it (docs/ENGINE.md).\n"
    "Writes one TRACK.csv row per gyro sample (columns in docs/INTERFACES.md) and prints a\n"
    "summary; with truth columns in the log, it also prints heading and position errors and the\n"
    "dead-reckoning drift over each --gps-outage.\n"
    "Without GPS and without --start, heading still runs and the position columns stay empty.\n"
    "\n";

bool withheld(const RunOptions& o, double t) {
  if (o.gps_off) return true;
  for (const auto& [a, b] : o.gps_outages) {
    if (t >= a && t < b) return true;
  }
  return false;
}

/// The first GPS fix of the log, for the magnetic model's position (reads until one is found).
std::optional<GpsFix> firstFix(const RunOptions& o) {
  if (o.gps_off) return std::nullopt;
  DriveLogReader r(o.drive_path);
  DriveLogRow row;
  while (r.next(row)) {
    auto f = gpsFromRow(row);
    if (f && !withheld(o, f->time_s) && checkGpsFix(*f) == SampleCheck::kOk) return f;
  }
  return std::nullopt;
}

CompassSample mapAxes(const CompassSample& c, const CompassAxes& a) {
  const double src[2] = {c.mag_x, c.mag_y};
  return {c.time_s, a.forward_sign * src[a.forward_src], a.left_sign * src[a.left_src]};
}

}  // namespace

int runRun(const Argv& argv) {
  Args args("run", runFlagSpecs(), argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  RunOptions opt = buildRunOptions(args);
  std::optional<maps::MemoryRoadNetwork> map;
  if (opt.map_path) map.emplace(maps::readGeoPackage(*opt.map_path));

  // Warm start: the state file of the last drive.
  std::optional<fusion::EngineState> state;
  if (opt.state_path) {
    std::string why;
    state = fusion::readEngineState(*opt.state_path, why);
    if (!state) std::cerr << "navigator run: warning: " << why << "; cold start\n";
  }

  // Where the drive starts: --start, else the first GPS fix, else the state file's position.
  std::optional<LatLon> where;
  if (opt.start_lat)
    where = LatLon{*opt.start_lat, *opt.start_lon};
  else if (auto f = (opt.declination_deg && !map) ? std::nullopt : firstFix(opt))
    where = LatLon{f->lat_deg, f->lon_deg};  // read ahead only when something needs it
  else if (state && state->has_position)
    where = LatLon{state->lat_deg, state->lon_deg};
  if (map && where) {
    // The engine works in the map's plane: a drive far outside it is the wrong map.
    const double radius_m = maps::networkRadiusM(*map);
    const double away_m = geodesicDistanceM(*where, map->frame().origin());
    if (away_m > radius_m + 20000.0) {
      char buf[256];
      std::snprintf(buf, sizeof(buf),
                    "the drive starts at %.5f,%.5f, %.0f km from the map's centre; its roads lie "
                    "within %.0f km of it: this map does not cover the drive",
                    where->lat_deg, where->lon_deg, away_m / 1000.0, radius_m / 1000.0);
      throw InputError(*opt.map_path, 0, buf);
    }
  }

  // Declination: flag, else the World Magnetic Model where the drive starts.
  double declination = 0.0;
  std::string declination_note = "from --declination-deg";
  if (opt.declination_deg) {
    declination = *opt.declination_deg;
  } else {
    if (where) {
      double year = decimalYearToday();
      if (opt.date) {
        auto y = decimalYearFromIsoDate(*opt.date);
        if (!y) throw UsageError("option --date: '" + *opt.date + "' is not YYYY-MM-DD");
        year = *y;
      }
      const Declination d = worldMagneticDeclination(where->lat_deg, where->lon_deg, year);
      declination = d.declination_deg;
      char buf[160];
      std::snprintf(buf, sizeof(buf), "%s at %.5f,%.5f, %s%s", d.model.c_str(), where->lat_deg,
                    where->lon_deg, opt.date ? opt.date->c_str() : "today",
                    d.extrapolated ? " (outside the model's years: extrapolated)" : "");
      declination_note = buf;
      if (d.extrapolated) std::cerr << "navigator run: warning: declination " << buf << '\n';
    } else {
      declination_note = "no position known: 0 assumed";
      std::cerr << "navigator run: warning: no GPS fix and no --start: declination 0 assumed "
                   "(give --declination-deg)\n";
    }
  }
  opt.engine.heading.declination_deg = declination;

  DriveLogReader reader(opt.drive_path);
  if (!reader.unknownColumns().empty()) {
    std::cerr << "navigator run: " << opt.drive_path << ": ignoring unknown columns:";
    for (const auto& c : reader.unknownColumns()) std::cerr << ' ' << c;
    std::cerr << '\n';
  }
  fusion::Engine engine(opt.engine, map ? &*map : nullptr);
  std::vector<mapmatch::RoutePoint> route_points;
  std::size_t last_epoch = 0;
  if (state) engine.restoreState(*state);
  const bool warm = state.has_value();
  if (opt.start_lat) {
    engine.setStart({*opt.start_lat, *opt.start_lon}, 10.0, opt.start_heading_deg, 5.0);
  }

  AtomicOutputFile out(opt.out_path);
  TrackCsvWriter writer(out.stream());
  TrackScorer scorer(opt.score_after_s, opt.gps_outages);
  TrackExport exported;
  const bool exporting = opt.geojson_path || opt.gpx_path;
  double last_export_t = -1e300;
  Progress progress("navigator run", opt.quiet);

  DriveLogRow row;
  std::size_t rows = 0, track_rows = 0, gps_withheld = 0;
  bool reverse = false;
  double first_t = 0.0, last_t = 0.0, heading_init_t = -1.0;
  while (reader.next(row)) {
    const double t = row.time_s();
    if (rows++ == 0) first_t = t;
    last_t = t;
    if ((rows & 0xFFFF) == 0) {
      if (interrupted()) return kExitInterrupted;  // `out` removes its temporary file
      if (progress.enabled()) {
        progress.update(static_cast<double>(reader.bytesRead()) /
                        static_cast<double>(std::max<std::uint64_t>(reader.fileSize(), 1)));
      }
    }
    // Predict to this instant with the gyro, then apply this instant's measurements.
    const auto gyro = gyroFromRow(row);
    if (gyro) engine.pushGyro(*gyro);
    if (row.has(DriveColumn::kReverse)) reverse = row.value(DriveColumn::kReverse) != 0.0;
    if (auto o = odometerFromRow(row, reverse)) engine.pushOdometer(*o);
    if (auto s = speedFromRow(row, reverse)) engine.pushSpeed(*s);
    if (auto c = compassFromRow(row)) engine.pushCompass(mapAxes(*c, opt.compass_axes));
    if (auto f = gpsFromRow(row)) {
      if (withheld(opt, t)) {
        ++gps_withheld;
      } else {
        engine.pushGps(*f);
        if (exporting && checkGpsFix(*f) == SampleCheck::kOk)
          exported.fixes.push_back({f->lat_deg, f->lon_deg});
      }
    }
    const Estimate e = engine.estimate();
    if (const fusion::MapAid* aid = engine.mapAid();
        aid && (opt.route_out || opt.geojson_path) && aid->counters().epochs != last_epoch) {
      last_epoch = aid->counters().epochs;
      const mapmatch::OnlineMatch& m = aid->lastLagged();
      if (m.matched) route_points.push_back({m.edge, m.offset_m, false, m.travelled_m});
    }
    if (heading_init_t < 0.0 && engine.headingFilter().initialized()) heading_init_t = t;
    if (gyro) {
      writer.write(e);
      ++track_rows;
      if (exporting && std::isfinite(e.lat_deg) && t - last_export_t >= 1.0) {
        exported.track.push_back({e.lat_deg, e.lon_deg});
        last_export_t = t;
      }
    }
    if (row.has(DriveColumn::kTrueHeading)) {
      scorer.addHeading(t, e.heading_deg, row.value(DriveColumn::kTrueHeading));
    }
    if (row.has(DriveColumn::kTrueLat)) {
      scorer.addPosition(t, {e.lat_deg, e.lon_deg},
                         {row.value(DriveColumn::kTrueLat), row.value(DriveColumn::kTrueLon)});
    }
  }
  progress.done();
  // The smoothed decisions trail by the matcher's lag: the drive's last metres come from the
  // newest (filtered) match.
  if (const fusion::MapAid* aid = engine.mapAid(); aid && aid->lastMatch().matched) {
    const mapmatch::OnlineMatch& m = aid->lastMatch();
    route_points.push_back({m.edge, m.offset_m, false, m.travelled_m});
  }
  out.commit();
  if (map && (opt.route_out || opt.geojson_path)) {
    const auto pieces = mapmatch::routeThrough(*map, route_points, 10.0, 20000.0);
    if (opt.route_out) {
      AtomicOutputFile route(*opt.route_out);
      mapmatch::writeRouteCsv(route.stream(), mapmatch::routeNodes(*map, pieces));
      route.commit();
    }
    for (const auto& line : mapmatch::routeGeometry(*map, pieces)) {
      auto& ll = exported.route.emplace_back();
      ll.reserve(line.size());
      for (const EastNorth& p : line) ll.push_back(map->frame().reverse(p));
    }
  }
  if (opt.geojson_path) writeGeoJson(*opt.geojson_path, exported);
  if (opt.state_path) fusion::writeEngineState(*opt.state_path, engine.saveState());
  if (opt.gpx_path) writeGpx(*opt.gpx_path, exported);

  // Summary.
  const auto& hc = engine.headingFilter().counters();
  const auto& pc = engine.positionFilter().counters();
  const auto& ec = engine.counters();
  const Estimate e = engine.estimate();
  std::printf("navigator run: %s -> %s\n", opt.drive_path.c_str(), opt.out_path.c_str());
  std::printf("track rows: %zu (one per gyro sample), %.1f s, %.1f m driven%s\n", track_rows,
              last_t - first_t, engine.distanceM(), warm ? "; warm start from the state file" : "");
  std::printf("declination: %.2f deg (%s)\n", declination, declination_note.c_str());
  char calibrated[64] = "never (not enough turning)";
  if (hc.calibrated_at_s >= 0.0) {
    std::snprintf(calibrated, sizeof(calibrated), "at %.1f s", hc.calibrated_at_s - first_t);
  }
  std::printf("heading: started at %.2f s; compass calibrated %s\n",
              heading_init_t < 0 ? -1.0 : heading_init_t - first_t, calibrated);
  std::printf(
      "compass readings: %zu: fused %zu, calibration only %zu, held (no turn) %zu, "
      "rejected: gate %zu, magnitude %zu, disturbance %zu; magnetization changes %zu, "
      "recalibrations %zu\n",
      ec.compass, hc.compass_fused, hc.compass_calibration_only, hc.compass_held_unobservable,
      hc.compass_rejected_gate, hc.compass_rejected_magnitude, hc.compass_rejected_disturbance,
      hc.compass_relearned, hc.compass_recalibrations);
  std::printf(
      "gps: %zu fixes used, %zu withheld, %zu outliers rejected, %zu resets; course "
      "fused %zu, rejected %zu\n",
      pc.gps_fused, gps_withheld, pc.gps_rejected_outlier, pc.gps_resets, hc.course_fused,
      hc.course_rejected);
  if (engine.headingFilter().compassCalibrated()) {
    std::printf(
        "calibration: gyro bias %.4f deg/s, gyro scale error %.4f, compass offset (%.3f, %.3f), "
        "semi-axes (%.3f, %.3f), odometer scale %.5f\n",
        e.gyro_bias_dps, e.gyro_scale, e.mag_off_x, e.mag_off_y, e.mag_amp_x, e.mag_amp_y,
        e.odo_scale);
  } else {
    std::printf(
        "calibration: gyro bias %.4f deg/s, gyro scale error %.4f, odometer scale %.5f; compass "
        "not calibrated (its offsets and semi-axes are not observable yet)\n",
        e.gyro_bias_dps, e.gyro_scale, e.odo_scale);
  }
  std::printf(
      "skipped samples: %zu (gyro invalid %zu, out of order %zu; compass %zu; speed %zu; "
      "odometer %zu; gps %zu; stale %zu); time jumps %zu\n",
      ec.skipped(), ec.gyro_invalid, ec.gyro_out_of_order, ec.compass_invalid, ec.speed_invalid,
      ec.odometer_invalid, ec.gps_invalid, ec.stale, ec.time_jumps);
  if (ec.time_jumps > 0) {
    std::cerr << "navigator run: warning: the gyro's clock jumped " << ec.time_jumps
              << " times (gaps over " << opt.engine.max_time_jump_s
              << " s or steps back); the engine widened its uncertainty and went on\n";
  }
  if (const fusion::MapAid* aid = engine.mapAid()) {
    const auto& mc = aid->counters();
    std::printf(
        "map: %zu matcher epochs, %zu matched; road heading fused %zu on straights and %zu on "
        "bends (rejected %zu, overconfident heading widened %zu), across-road position fused "
        "%zu (rejected %zu, "
        "held where the road disagrees with the heading %zu), turns at junctions fused %zu "
        "(rejected %zu, %zu turns seen)\n",
        mc.epochs, mc.matched, mc.heading_fused, mc.curve_heading_fused, mc.heading_rejected,
        mc.heading_resets, mc.position_fused, mc.position_rejected, mc.position_held_heading_gap,
        mc.turn_fused, mc.turn_rejected, mc.turns_detected);
  }
  if (ec.skipped() > 0) {
    std::cerr << "navigator run: warning: " << ec.skipped() << " implausible samples skipped\n";
  }
  const ErrorStats hs = scorer.heading();
  const ErrorStats ps = scorer.position();
  if (hs.count > 0 || ps.count > 0) {
    std::printf("against truth:\n");
    if (hs.count > 0) {
      std::printf("  (heading from %.0f s on)\n", opt.score_after_s);
      printErrorStats("  ", "heading error", hs, "deg");
    }
    if (ps.count > 0) printErrorStats("  ", "position error", ps, "m");
    for (const OutageDrift& d : scorer.outages()) printOutageDrift("  ", d);
  }
  return 0;
}

}  // namespace nav::cli
