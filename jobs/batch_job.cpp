// One drive of a batch and the batch's summary (batch_job.hpp).
#include "batch_job.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "match_job.hpp"
#include "nav/core/output_file.hpp"
#include "run_job.hpp"
#include "run_options.hpp"

namespace nav::cli {
namespace {

/// `run` of one drive log into `dir`.
nlohmann::json runOne(const BatchSettings& b, const BatchDrive& d, const std::string& dir,
                      const std::shared_ptr<const maps::MemoryRoadNetwork>& map) {
  RunOptions opt;
  if (b.config_path) readConfigFile(*b.config_path, opt);
  opt.drive_path = opt.drive_read_path = d.path;
  opt.out_path = dir + "/track.csv";
  opt.route_out = dir + "/route.csv";
  opt.map_path = b.map_path;
  opt.quiet = true;
  RunSetup setup;
  setup.map = map;
  nlohmann::json summary;
  if (!executeRun(opt, setup, [&](const RunReport& r) { summary = runSummaryJson(r); })) {
    throw std::runtime_error("interrupted");
  }
  return summary;
}

/// `match` of one trace into `dir`.
nlohmann::json matchOne(const BatchSettings& b, const BatchDrive& d, const std::string& dir,
                        const std::shared_ptr<const maps::MemoryRoadNetwork>& map) {
  MatchOptions opt;
  opt.map_path = b.map_path;
  opt.gps_path = d.path;
  opt.route_path = dir + "/route.csv";
  opt.points_path = dir + "/points.csv";
  const MatchOutcome out = executeMatch(opt, [&](const gps::GpsTrace&) { return map; });
  if (out.interrupted) throw std::runtime_error("interrupted");
  if (!out.matched_any) throw std::runtime_error("nothing matched: no output written");
  return out.summary;
}

}  // namespace

DriveResult runBatchDrive(const BatchSettings& settings, const BatchDrive& drive,
                          const std::shared_ptr<const maps::MemoryRoadNetwork>& map) {
  DriveResult r;
  r.done = true;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const std::string dir = settings.out_dir + "/" + drive.stem;
    std::filesystem::create_directories(dir);
    r.summary = drive.kind == DriveKind::kDriveLog ? runOne(settings, drive, dir, map)
                                                   : matchOne(settings, drive, dir, map);
    OutputFile s(dir + "/summary.json");
    s.stream() << r.summary.dump(2) << '\n';
    s.commit();
    r.ok = true;
  } catch (const std::exception& e) {  // InputError, UsageError, I/O: this drive fails alone
    r.error = e.what();
    r.summary = nullptr;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

nlohmann::json driveEntry(const BatchDrive& drive, const DriveResult& r) {
  nlohmann::json d = {{"drive", drive.path},
                      {"stem", drive.stem},
                      {"kind", driveKindName(drive.kind)},
                      {"status", !r.done ? "not run"
                                 : r.ok  ? "ok"
                                         : "failed"},
                      {"seconds", r.seconds}};
  if (!r.error.empty()) d["error"] = r.error;
  if (r.ok) d["summary"] = r.summary;
  return d;
}

nlohmann::json batchSummary(const BatchSettings& settings, const std::string& drives_from,
                            unsigned jobs, double map_load_s, double wall_s,
                            const nlohmann::json& entries) {
  std::size_t ok = 0, failed = 0;
  for (const nlohmann::json& e : entries) {
    ok += e["status"] == "ok" ? 1 : 0;
    failed += e["status"] == "failed" ? 1 : 0;
  }
  return {{"map", settings.map_path}, {"drives_from", drives_from},
          {"out", settings.out_dir},  {"jobs", jobs},
          {"map_load_s", map_load_s}, {"wall_s", wall_s},
          {"succeeded", ok},          {"failed", failed},
          {"drives", entries}};
}

}  // namespace nav::cli
