// One `navigator run`: setup, replay, outputs, summary (run_job.hpp).
#include "run_job.hpp"

#include <cmath>

#include "nav/core/output_file.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "run_replay.hpp"
#include "track_export.hpp"

namespace nav::cli {
namespace {

/// Every output but the track, staged in `outputs` (committed with the track, or not at all).
void writeOutputs(const RunOptions& opt, const RunSetup& setup, const ReplayResult& replay,
                  const fusion::Engine& engine, TrackExport& exported, OutputSet& outputs) {
  if (setup.map && (opt.route_out || opt.geojson_path)) {
    const auto pieces = mapmatch::routeThrough(*setup.map, replay.route_points.points(), 10.0, 20000.0);
    if (opt.route_out) {
      mapmatch::writeRouteCsv(outputs.add(*opt.route_out).stream(),
                              mapmatch::routeNodes(*setup.map, pieces));
    }
    for (const auto& line : mapmatch::routeGeometry(*setup.map, pieces)) {
      auto& ll = exported.route().emplace_back();
      ll.reserve(line.size());
      for (const EastNorth& p : line) ll.push_back(setup.map->frame().reverse(p));
    }
  }
  // The drive's day, for the export's times when the log's clock is not UTC.
  const double day_s = opt.date ? gps::parseIsoTime(*opt.date + "T00:00:00Z") : 0.0;
  const double day_utc_s = std::isfinite(day_s) ? day_s : 0.0;
  if (opt.geojson_path) {
    writeGeoJsonTrack(outputs.add(*opt.geojson_path).stream(), exported, day_utc_s);
    if (const std::string f = geoJsonSidePath(*opt.geojson_path, "fixes"); !f.empty()) {
      writeGeoJsonFixes(outputs.add(f).stream(), exported, day_utc_s);
    }
    if (const std::string r = geoJsonSidePath(*opt.geojson_path, "route");
        !r.empty() && setup.map) {
      writeGeoJsonRoute(outputs.add(r).stream(), exported);
    }
  }
  if (opt.gpx_path) writeGpx(outputs.add(*opt.gpx_path).stream(), exported, day_utc_s);
  if (opt.state_path) {
    fusion::writeEngineState(outputs.add(*opt.state_path, FileAccess::kPrivate).stream(),
                             engine.saveState());
  }
}

}  // namespace

bool executeRun(RunOptions& opt, RunSetup& setup,
                const std::function<void(const RunReport&)>& summarise) {
  prepareRun(opt, setup);
  fusion::Engine engine(opt.engine, setup.map.get());
  if (setup.state) engine.restoreState(*setup.state);
  if (opt.start_lat) engine.setStart({*opt.start_lat, *opt.start_lon}, opt.start_heading_deg);

  OutputSet outputs;  // destroyed uncommitted (error, interruption): every target untouched
  TrackSink sink(opt, outputs.add(opt.out_path).stream());
  const ReplayResult replay = replayDrive(opt, engine, sink);
  if (replay.interrupted) return false;
  writeOutputs(opt, setup, replay, engine, sink.exported(), outputs);
  outputs.commitAll();
  const RunReport report{
      opt, setup, replay, sink.scorer(), sink.trackRows(), engine.diagnostics(), engine.estimate()};
  if (summarise) summarise(report);
  return true;
}

}  // namespace nav::cli
