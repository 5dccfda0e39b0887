// navigator batch's inputs and summary (batch_drives.hpp).
#include "batch_drives.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
#include "nav/core/output_file.hpp"

namespace nav::cli {
namespace {
namespace fs = std::filesystem;

struct Extension {
  const char* suffix;
  DriveKind kind;
};
constexpr Extension kExtensions[] = {{".csv.gz", DriveKind::kDriveLog},
                                     {".csv", DriveKind::kDriveLog},
                                     {".gpx", DriveKind::kTrace},
                                     {".nmea", DriveKind::kTrace}};

/// The drive `path` is, by its extension; nothing for another file.
std::optional<BatchDrive> asDrive(const fs::path& path) {
  const std::string name = path.filename().string();
  for (const Extension& e : kExtensions) {
    const std::string suffix = e.suffix;
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return BatchDrive{path.string(), name.substr(0, name.size() - suffix.size()), e.kind};
    }
  }
  return std::nullopt;
}

std::vector<BatchDrive> fromFolder(const fs::path& dir) {
  std::vector<BatchDrive> drives;
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  if (ec) throw InputError(dir.string(), 0, "cannot read the folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw InputError(dir.string(), 0, "cannot read the folder: " + ec.message());
    std::error_code type_ec;
    const bool regular = it->is_regular_file(type_ec);
    if (type_ec) {  // a symlink loop, an entry that went away: skipped, said
      std::cerr << "navigator batch: warning: " << it->path().string() << ": " << type_ec.message()
                << ": skipped\n";
      continue;
    }
    if (!regular) continue;
    if (auto d = asDrive(it->path())) drives.push_back(*d);
  }
  std::sort(drives.begin(), drives.end(),
            [](const BatchDrive& a, const BatchDrive& b) { return a.path < b.path; });
  return drives;
}

std::vector<BatchDrive> fromList(const std::string& list) {
  std::vector<BatchDrive> drives;
  LineInput in(list);
  const fs::path base = fs::path(list).parent_path();
  std::string line;
  while (in.getline(line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string text = line.substr(first, line.find_last_not_of(" \t\r") + 1 - first);
    const fs::path p = fs::path(text).is_absolute() ? fs::path(text) : base / text;
    auto d = asDrive(p);
    if (!d) {
      throw InputError(list, in.lineNumber(),
                       "'" + text +
                           "' is neither a drive log (.csv, .csv.gz) nor a GPS trace "
                           "(.gpx, .nmea)");
    }
    drives.push_back(*d);
  }
  return drives;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return o + "\"";
}

/// The figure at `pointer` in `j` as CSV text, empty when absent.
std::string figure(const nlohmann::json& j, const char* pointer) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.contains(p) || !j.at(p).is_number()) return "";
  char buf[64];
  const nlohmann::json& v = j.at(p);
  if (v.is_number_integer() || v.is_number_unsigned()) {
    std::snprintf(buf, sizeof(buf), "%lld", v.get<long long>());
  } else {
    std::snprintf(buf, sizeof(buf), "%.4f", v.get<double>());
  }
  return buf;
}

}  // namespace

std::optional<BatchDrive> asBatchDrive(const std::string& path) { return asDrive(path); }

std::string safeFolderName(const std::string& stem) {
  std::string out;
  for (const char c : stem) {
    const auto u = static_cast<unsigned char>(c);
    out += (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) ? '_' : c;
  }
  // No ".", "..", hidden or empty name: each stays a folder inside OUTDIR.
  if (out.empty() || out[0] == '.') out = "_" + out;
  return out;
}

const char* driveKindName(DriveKind k) { return k == DriveKind::kDriveLog ? "drive_log" : "trace"; }

std::vector<BatchDrive> listDrives(const std::string& drives_path) {
  std::error_code ec;
  if (!fs::exists(drives_path, ec)) throw InputError(drives_path, 0, "no such folder or list");
  std::vector<BatchDrive> drives =
      fs::is_directory(drives_path, ec) ? fromFolder(drives_path) : fromList(drives_path);
  if (drives.empty()) {
    throw InputError(drives_path, 0,
                     "no drive log (.csv, .csv.gz) or GPS trace (.gpx, .nmea) to run");
  }
  // Each drive's folder: a safe name, a suffix where two would meet.
  std::set<std::string> taken;
  for (BatchDrive& d : drives) {
    const std::string base = safeFolderName(d.stem);
    std::string name = base;
    for (int k = 2; !taken.insert(name).second; ++k) name = base + "-" + std::to_string(k);
    d.stem = name;
  }
  return drives;
}

void writeBatchSummary(const std::string& out_dir, const nlohmann::json& summary) {
  OutputSet files;
  files.add(out_dir + "/summary.json").stream() << summary.dump(2) << '\n';
  std::ostream& csv = files.add(out_dir + "/summary.csv").stream();
  csv << "drive,kind,status,seconds,error,track_rows,distance_m,heading_rms_deg,position_rms_m,"
         "fixes,matched,pieces\n";
  for (const nlohmann::json& d : summary["drives"]) {
    const nlohmann::json s = d.value("summary", nlohmann::json::object());
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%.3f", d["seconds"].get<double>());
    csv << csvField(d["drive"].get<std::string>()) << ',' << d["kind"].get<std::string>() << ','
        << d["status"].get<std::string>() << ',' << seconds << ',' << csvField(d.value("error", ""))
        << ',' << figure(s, "/track_rows") << ',' << figure(s, "/distance_m") << ','
        << figure(s, "/truth/heading_error_deg/rms") << ','
        << figure(s, "/truth/position_error_m/rms") << ',' << figure(s, "/trace/kept") << ','
        << figure(s, "/matched") << ',' << figure(s, "/pieces") << '\n';
  }
  files.commitAll();
}

}  // namespace nav::cli
