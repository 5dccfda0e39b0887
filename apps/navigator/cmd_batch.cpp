// navigator batch: many drives on one machine. Every drive log (run) or GPS trace (match) of a
// folder or a list, N threads sharing one read-only map, each drive's outputs in a folder of
// its own and one summary of them all.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "args.hpp"
#include "batch_drives.hpp"
#include "commands.hpp"
#include "match_job.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/output_file.hpp"
#include "nav/maps/geopackage.hpp"
#include "run_job.hpp"
#include "run_options.hpp"

namespace nav::cli {
namespace {
namespace fs = std::filesystem;

constexpr const char* kHelp =
    "Usage: navigator batch --map MAP.gpkg --drives DIR|LIST --out OUTDIR [--jobs N] [OPTIONS]\n"
    "\n"
    "Runs every drive of a fleet through the engine on one machine: each drive log (.csv,\n"
    ".csv.gz) as `navigator run --map` does, each GPS trace (.gpx, .nmea) as `navigator\n"
    "match` does, on N threads that share one read-only copy of the map (loaded once).\n"
    "DIR: its files with those extensions (others are ignored); LIST: a text file with one\n"
    "path a line (relative to the list's folder; # comments). Each drive's outputs go to\n"
    "OUTDIR/<file stem>/ (track.csv, route.csv and summary.json for a drive log; route.csv,\n"
    "points.csv and summary.json for a trace), and OUTDIR/summary.csv and summary.json list\n"
    "every drive with its figures or its error. A bad drive is reported and skipped; the\n"
    "others go on. Exit status: 0 every drive succeeded, 1 any failed, 2 bad usage (or a bad\n"
    "map, a missing folder, two drives with one stem).\n"
    "\n";

/// What became of one drive.
struct DriveResult {
  bool done = false;  ///< it ran (else interrupted before it started)
  bool ok = false;
  std::string error;
  double seconds = 0.0;
  nlohmann::json summary;
};

struct BatchOptions {
  std::string map_path, drives_path, out_dir;
  std::optional<std::string> config_path;
  unsigned jobs = 1;
  bool json = false;
  bool quiet = false;
};

BatchOptions readOptions(const Args& args) {
  BatchOptions o;
  o.map_path = args.required("map");
  o.drives_path = args.required("drives");
  o.out_dir = args.required("out");
  o.config_path = args.value("config");
  const double jobs =
      args.number("jobs").value_or(std::max(1u, std::thread::hardware_concurrency()));
  if (jobs < 1.0 || jobs > 1024.0) throw UsageError("option --jobs must be 1 to 1024");
  o.jobs = static_cast<unsigned>(jobs);
  o.json = args.has("json");
  o.quiet = args.has("quiet");
  return o;
}

/// `run` of one drive log into `dir`.
nlohmann::json runOne(const BatchOptions& b, const BatchDrive& d, const std::string& dir,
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
nlohmann::json matchOne(const BatchOptions& b, const BatchDrive& d, const std::string& dir,
                        const maps::MemoryRoadNetwork& map) {
  MatchOptions opt;
  opt.map_path = b.map_path;
  opt.gps_path = d.path;
  opt.route_path = dir + "/route.csv";
  opt.points_path = dir + "/points.csv";
  const MatchOutcome out = executeMatch(opt, map, 0.0);
  if (out.interrupted) throw std::runtime_error("interrupted");
  if (!out.matched_any) throw std::runtime_error("nothing matched: no output written");
  return out.summary;
}

/// One drive, whatever becomes of it: its error is kept, never thrown.
DriveResult runDrive(const BatchOptions& b, const BatchDrive& d,
                     const std::shared_ptr<const maps::MemoryRoadNetwork>& map) {
  DriveResult r;
  r.done = true;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const std::string dir = b.out_dir + "/" + d.stem;
    fs::create_directories(dir);
    r.summary = d.kind == DriveKind::kDriveLog ? runOne(b, d, dir, map) : matchOne(b, d, dir, *map);
    OutputFile s(dir + "/summary.json");
    s.stream() << r.summary.dump(2) << '\n';
    s.commit();
    r.ok = true;
  } catch (const std::exception& e) {  // InputError, UsageError, I/O: this drive fails alone
    r.error = e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// The drives on `jobs` threads, in any order; results by the drives' index.
std::vector<DriveResult> runAll(const BatchOptions& b, const std::vector<BatchDrive>& drives,
                                const std::shared_ptr<const maps::MemoryRoadNetwork>& map) {
  std::vector<DriveResult> results(drives.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::mutex print;
  const auto work = [&] {
    for (std::size_t i; !interrupted() && (i = next.fetch_add(1)) < drives.size();) {
      results[i] = runDrive(b, drives[i], map);
      const std::size_t n = ++finished;
      if (b.quiet) continue;
      const std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "navigator batch: [%zu/%zu] %s: %s (%.2f s)\n", n, drives.size(),
                   drives[i].path.c_str(), results[i].ok ? "ok" : results[i].error.c_str(),
                   results[i].seconds);
    }
  };
  std::vector<std::thread> threads;
  const unsigned n = std::min<unsigned>(b.jobs, static_cast<unsigned>(drives.size()));
  for (unsigned t = 1; t < n; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  return results;
}

nlohmann::json batchJson(const BatchOptions& b, const std::vector<BatchDrive>& drives,
                         const std::vector<DriveResult>& results, double load_s, double wall_s) {
  nlohmann::json list = nlohmann::json::array();
  std::size_t ok = 0, failed = 0;
  for (std::size_t i = 0; i < drives.size(); ++i) {
    const DriveResult& r = results[i];
    ok += r.ok ? 1 : 0;
    failed += r.done && !r.ok ? 1 : 0;
    nlohmann::json d = {{"drive", drives[i].path},
                        {"stem", drives[i].stem},
                        {"kind", driveKindName(drives[i].kind)},
                        {"status", !r.done ? "not run"
                                   : r.ok  ? "ok"
                                           : "failed"},
                        {"seconds", r.seconds}};
    if (!r.error.empty()) d["error"] = r.error;
    if (r.ok) d["summary"] = r.summary;
    list.push_back(std::move(d));
  }
  return {{"map", b.map_path},    {"drives_from", b.drives_path},
          {"out", b.out_dir},     {"jobs", b.jobs},
          {"map_load_s", load_s}, {"wall_s", wall_s},
          {"succeeded", ok},      {"failed", failed},
          {"drives", list}};
}

}  // namespace

int runBatch(const Argv& argv) {
  Args args(
      "batch",
      {{"map", "MAP.gpkg", "road map made by navigator import; required"},
       {"drives", "DIR|LIST", "a folder of drive logs and traces, or a list of paths; required"},
       {"out", "OUTDIR", "one folder per drive and the summary; required"},
       {"jobs", "N", "threads (default: the machine's cores)"},
       {"config", "FILE", "engine settings for every drive log (as run --config)"},
       {"json", "", "print the summary as one JSON object"},
       {"quiet", "", "no progress"}},
      argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const BatchOptions opt = readOptions(args);
  if (opt.config_path) {  // a bad file is bad usage of the batch, before any drive runs
    RunOptions check;
    readConfigFile(*opt.config_path, check);
  }
  const std::vector<BatchDrive> drives = listDrives(opt.drives_path);
  const auto t0 = std::chrono::steady_clock::now();
  const auto map =
      std::make_shared<const maps::MemoryRoadNetwork>(maps::readGeoPackage(opt.map_path));
  const auto t1 = std::chrono::steady_clock::now();
  fs::create_directories(opt.out_dir);
  const std::vector<DriveResult> results = runAll(opt, drives, map);
  const auto t2 = std::chrono::steady_clock::now();
  const nlohmann::json summary =
      batchJson(opt, drives, results, std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count());
  writeBatchSummary(opt.out_dir, summary);
  if (opt.json) {
    std::cout << summary.dump(2) << '\n';
  } else {
    std::printf(
        "navigator batch: %zu drives on %s with %u threads: %zu ok, %zu failed in %.2f s "
        "(map loaded once in %.2f s)\n",
        drives.size(), opt.map_path.c_str(), opt.jobs, summary["succeeded"].get<std::size_t>(),
        summary["failed"].get<std::size_t>(), summary["wall_s"].get<double>(),
        summary["map_load_s"].get<double>());
    std::printf("summary: %s/summary.csv\n", opt.out_dir.c_str());
  }
  if (interrupted()) return interruptedExitStatus();
  return summary["failed"].get<std::size_t>() > 0 ? 1 : 0;
}

}  // namespace nav::cli
