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
  /// The drive's output folder: the file name without its extensions, made safe
  /// (safeFolderName) and given a suffix (-2, -3 ...) where two drives' names meet.
  std::string stem;
  DriveKind kind = DriveKind::kDriveLog;
};

/// `stem` as one folder name inside OUTDIR: separators and control characters become '_', and
/// a name that is empty or starts with '.' ("." or "..": the parent) gets a '_' before it.
std::string safeFolderName(const std::string& stem);

/// The drive `path` is by its extension; nothing for a file of another kind.
std::optional<BatchDrive> asBatchDrive(const std::string& path);

/// The drives of a folder (its .csv, .csv.gz, .gpx and .nmea files, sorted by name; others are
/// ignored) or of a list file (one path a line, relative to the list's folder, # comments).
/// Throws InputError for a missing or unreadable folder or list, a listed file of another kind
/// (its line), or no drive at all. Entries that cannot be looked at (a symlink loop) are skipped
/// with a warning; two drives with one folder name get suffixes.
std::vector<BatchDrive> listDrives(const std::string& drives_path);

/// Writes OUTDIR/summary.json (the object) and OUTDIR/summary.csv (a row per drive: drive,
/// kind, status, seconds, error, track_rows, distance_m, heading_rms_deg, position_rms_m,
/// fixes, matched, pieces; empty where a figure does not apply). Both atomically.
void writeBatchSummary(const std::string& out_dir, const nlohmann::json& summary);

}  // namespace nav::cli
