// One `navigator run`: setup, replay, outputs, summary (run_job.hpp).
#include "run_job.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "nav/core/output_file.hpp"
#include "nav/gps/trace.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "run_replay.hpp"
#include "track_export.hpp"

namespace nav::cli {
namespace {

/// --date, else today's date (UTC), as YYYY-MM-DD.
std::string driveDay(const std::optional<std::string>& date) {
  if (date) return *date;
  const auto today = std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now());
  const std::chrono::year_month_day ymd{today};
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%04d-%02u-%02u", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()));
  return buf;
}

/// ROUTE.csv and the route's lines for the exports.
void writeRoute(const RunOptions& opt, const maps::MemoryRoadNetwork& map,
                const fusion::DriveSession& session, TrackExport& exported, OutputSet& outputs) {
  const auto pieces = session.route(map);
  if (opt.route_out) {
    mapmatch::writeRouteCsv(outputs.add(*opt.route_out).stream(),
                            mapmatch::routeNodes(map, pieces));
  }
  for (const auto& line : mapmatch::routeGeometry(map, pieces)) {
    auto& ll = exported.route().emplace_back();
    ll.reserve(line.size());
    for (const EastNorth& p : line) ll.push_back(map.frame().reverse(p));
  }
}

/// Every output but the track, staged in `outputs` (committed with the track, or not at all).
void writeOutputs(const RunOptions& opt, const RunSetup& setup, const fusion::DriveSession& session,
                  TrackExport& exported, OutputSet& outputs) {
  const fusion::Engine& engine = session.engine();
  if (setup.map && (opt.route_out || opt.geojson_path)) {
    writeRoute(opt, *setup.map, session, exported, outputs);
  }
  // The drive's day, for the export's times when the log's clock is not UTC: --date, else
  // today, the magnetic model's default too (one default: docs/INTERFACES.md).
  const double day_s = gps::parseIsoTime(driveDay(opt.date) + "T00:00:00Z");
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
  if (opt.state_path && setup.state_writable) {
    fusion::writeEngineState(outputs.add(*opt.state_path, FileAccess::kPrivate).stream(),
                             engine.saveState());
  }
}

}  // namespace

namespace {

/// One pass of the replay into its own outputs; `hindsight_log` collects the GPS consensus's
/// verdicts with hindsight, `hindsight` applies an earlier pass's.
struct RunPass {
  RunPass(const RunOptions& opt, const RunSetup& setup,
          const std::vector<fusion::FixVerdictSpan>* hindsight)
      : session(opt.engine, setup.map.get(), driveSessionSettings(opt)),
        engine(session.engine()),
        sink(opt, outputs.add(opt.out_path).stream()) {
    if (setup.state) session.restoreState(*setup.state);
    if (opt.start_lat) session.setStart({*opt.start_lat, *opt.start_lon}, opt.start_heading_deg);
    if (hindsight) {
      engine.setFixHindsight(hindsight);
    } else {
      engine.setFixHindsightLog(&log);
    }
  }
  std::vector<fusion::FixVerdictSpan> log;
  fusion::DriveSession session;
  fusion::Engine& engine;
  OutputSet outputs;  // destroyed uncommitted (error, interruption): every target untouched
  TrackSink sink;
  ReplayResult replay;
};

}  // namespace

bool executeRun(RunOptions& opt, RunSetup& setup,
                const std::function<void(const RunReport&)>& summarise) {
  prepareRun(opt, setup);
  // The forward pass decides which GPS fixes agree as it goes and revises itself as later fixes
  // come; when it revised any (a first fix that was wrong, a jump taken for the truth), the
  // drive is replayed with the verdicts it reached, so that every row has them from the start.
  auto first = std::make_unique<RunPass>(opt, setup, nullptr);
  first->replay = replayDrive(opt, first->session, first->sink);
  if (first->replay.interrupted) return false;
  first->engine.finishDrive();
  std::unique_ptr<RunPass> pass = std::move(first);
  const std::size_t revised = pass->engine.diagnostics().gps_revised_fixes;
  std::unique_ptr<RunPass> second;
  if (revised > 0 && !opt.causal) {
    second = std::make_unique<RunPass>(opt, setup, &pass->log);
    second->replay = replayDrive(opt, second->session, second->sink);
    if (second->replay.interrupted) return false;
    second->replay.revised_fixes = revised;
    std::swap(pass, second);  // the first pass's log stays alive in `second` while it is read
  }
  writeOutputs(opt, setup, pass->session, pass->sink.exported(), pass->outputs);
  pass->outputs.commitAll();
  const RunReport report{opt,
                         setup,
                         pass->replay,
                         pass->sink.scorer(),
                         pass->sink.trackRows(),
                         pass->engine.diagnostics(),
                         pass->engine.estimate()};
  if (summarise) summarise(report);
  return true;
}

}  // namespace nav::cli
