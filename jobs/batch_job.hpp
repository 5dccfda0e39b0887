#pragma once
// One drive of a batch, whatever becomes of it (run for a drive log, match for a trace, into
// OUTDIR/<stem>/), and the batch's summary object. `navigator batch`, the C ABI's
// nav_batch_drive() and the Python fleet front end all go through these, so that their outputs
// and summaries are the same.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "batch_drives.hpp"
#include "nav/maps/memory_road_network.hpp"

namespace nav::cli {

/// What every drive of a batch shares.
struct BatchSettings {
  std::string map_path;                    ///< for the summaries (the map itself is passed)
  std::optional<std::string> config_path;  ///< engine settings for the drive logs
  std::string out_dir;
};

/// What became of one drive.
struct DriveResult {
  bool done = false;  ///< it ran (else interrupted before it started)
  bool ok = false;
  std::string error;  ///< the message `run` or `match` would print
  double seconds = 0.0;
  nlohmann::json summary;  ///< the `run --json` or `match --json` object
};

/// Runs one drive into `settings.out_dir`/<stem>/ with the shared read-only `map`. Never
/// throws: a bad drive's error is kept in the result and nothing of it is left half-written.
DriveResult runBatchDrive(const BatchSettings& settings, const BatchDrive& drive,
                          const std::shared_ptr<const maps::MemoryRoadNetwork>& map);

/// The summary's entry for one drive: drive, stem, kind, status, seconds, error, summary.
nlohmann::json driveEntry(const BatchDrive& drive, const DriveResult& result);

/// The whole summary from the drives' entries (in the drives' order): map, drives_from, out,
/// jobs, map_load_s, wall_s, succeeded, failed, drives.
nlohmann::json batchSummary(const BatchSettings& settings, const std::string& drives_from,
                            unsigned jobs, double map_load_s, double wall_s,
                            const nlohmann::json& entries);

}  // namespace nav::cli
