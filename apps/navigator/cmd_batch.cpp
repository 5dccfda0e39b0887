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
#include "batch_job.hpp"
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

/// The drives on `jobs` threads, in any order; results by the drives' index.
std::vector<DriveResult> runAll(const BatchOptions& b, const std::vector<BatchDrive>& drives,
                                const std::shared_ptr<const maps::MemoryRoadNetwork>& map) {
  const BatchSettings settings{b.map_path, b.config_path, b.out_dir};
  std::vector<DriveResult> results(drives.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::mutex print;
  const auto work = [&] {
    for (std::size_t i; !interrupted() && (i = next.fetch_add(1)) < drives.size();) {
      results[i] = runBatchDrive(settings, drives[i], map);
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

/// No output of the batch (any drive's, the summary) is an input (a drive, the map, the config,
/// the list): refused before any drive runs.
void refuseOutputsOverInputs(const BatchOptions& b, const std::vector<BatchDrive>& drives) {
  std::vector<std::string> inputs{b.map_path, b.drives_path}, outputs;
  if (b.config_path) inputs.push_back(*b.config_path);
  for (const BatchDrive& d : drives) {
    inputs.push_back(d.path);
    for (const char* f : {"track.csv", "route.csv", "points.csv", "summary.json"}) {
      outputs.push_back(b.out_dir + "/" + d.stem + "/" + f);
    }
  }
  outputs.push_back(b.out_dir + "/summary.json");
  outputs.push_back(b.out_dir + "/summary.csv");
  refuseOutputOverInput(inputs, outputs);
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
  refuseOutputsOverInputs(opt, drives);
  const auto t0 = std::chrono::steady_clock::now();
  const auto map =
      std::make_shared<const maps::MemoryRoadNetwork>(maps::readGeoPackage(opt.map_path));
  const auto t1 = std::chrono::steady_clock::now();
  fs::create_directories(opt.out_dir);
  const std::vector<DriveResult> results = runAll(opt, drives, map);
  const auto t2 = std::chrono::steady_clock::now();
  nlohmann::json entries = nlohmann::json::array();
  for (std::size_t i = 0; i < drives.size(); ++i)
    entries.push_back(driveEntry(drives[i], results[i]));
  const nlohmann::json summary =
      batchSummary({opt.map_path, opt.config_path, opt.out_dir}, opt.drives_path, opt.jobs,
                   std::chrono::duration<double>(t1 - t0).count(),
                   std::chrono::duration<double>(t2 - t1).count(), entries);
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
