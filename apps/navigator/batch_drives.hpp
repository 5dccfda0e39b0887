#pragma once
// navigator batch's inputs and summary: which files are drives (by extension), the folder each
// one's outputs go to, and OUTDIR/summary.csv and summary.json.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace nav::cli {

enum class DriveKind { kDriveLog, kTrace };

/// "drive_log" (replayed by run) or "trace" (matched by match).
const char* driveKindName(DriveKind k);

struct BatchDrive {
  std::string path;
  std::string stem;  ///< the file name without its extensions: the drive's output folder
  DriveKind kind = DriveKind::kDriveLog;
};

/// The drive `path` is by its extension; nothing for a file of another kind.
std::optional<BatchDrive> asBatchDrive(const std::string& path);

/// The drives of a folder (its .csv, .csv.gz, .gpx and .nmea files, sorted by name; others are
/// ignored) or of a list file (one path a line, relative to the list's folder, # comments).
/// Throws InputError for a missing folder or list, a listed file of another kind (its line),
/// two drives with one stem, or no drive at all.
std::vector<BatchDrive> listDrives(const std::string& drives_path);

/// Writes OUTDIR/summary.json (the object) and OUTDIR/summary.csv (a row per drive: drive,
/// kind, status, seconds, error, track_rows, distance_m, heading_rms_deg, position_rms_m,
/// fixes, matched, pieces; empty where a figure does not apply). Both atomically.
void writeBatchSummary(const std::string& out_dir, const nlohmann::json& summary);

}  // namespace nav::cli
