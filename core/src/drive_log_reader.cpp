#include <array>
#include <cstring>

#include "nav/core/csv_line.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/input_error.hpp"

namespace nav {
namespace {

constexpr std::array<std::string_view, kDriveColumnCount> kNames = {
    "time_s",       "yaw_rate_dps",    "mag_x",          "mag_y",       "speed_mps",
    "odometer_m",   "reverse",         "gps_lat_deg",    "gps_lon_deg", "gps_hdop",
    "gps_acc_m",    "gps_speed_mps",   "gps_course_deg", "gps_alt_m",   "true_lat_deg",
    "true_lon_deg", "true_heading_deg"};

struct Pair {
  DriveColumn a, b;
};
constexpr std::array<Pair, 3> kPairs = {Pair{DriveColumn::kMagX, DriveColumn::kMagY},
                                        Pair{DriveColumn::kGpsLat, DriveColumn::kGpsLon},
                                        Pair{DriveColumn::kTrueLat, DriveColumn::kTrueLon}};

/// What a first line that is no drive log header looks like, said so the user knows what to
/// run instead; empty when it looks like a CSV header.
std::string notADriveLog(std::string_view line) {
  const std::string_view t = line.substr(0, 64);
  if (t.find("<?xml") != std::string_view::npos || t.find("<gpx") != std::string_view::npos) {
    return "this is a GPX (XML) trace, not a drive log: `navigator match --gps FILE` matches it, "
           "`navigator inspect FILE` summarises it";
  }
  if (!t.empty() && t.front() == '$') {
    return "this is an NMEA log, not a drive log: `navigator match --gps FILE` matches it, "
           "`navigator live --nmea FILE` runs the engine on it";
  }
  return {};
}

/// Why a header with one cell naming time_s has no time_s column: a spreadsheet's export in a
/// locale with a decimal comma separates with ';' (or tabs). Empty otherwise.
std::string separatorHint(const std::string& header, std::size_t cells) {
  if (cells != 1 || header.find("time_s") == std::string::npos) return {};
  for (const char sep : {';', '\t'}) {
    if (header.find(sep) == std::string::npos) continue;
    return std::string(": its cells are separated by '") + (sep == ';' ? ";" : "\\t") +
           "', a drive log's by ',' (and a decimal point, not a comma)";
  }
  return {};
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view driveLogColumnName(DriveColumn c) { return kNames[static_cast<std::size_t>(c)]; }

std::optional<DriveColumn> driveLogColumnFromName(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<DriveColumn>(i);
  }
  return std::nullopt;
}

DriveLogReader::DriveLogReader(const std::string& path) : DriveLogReader(LineInput(path)) {}

DriveLogReader::DriveLogReader(LineInput in) : path_(in.path()), in_(std::move(in)) {
  file_size_ = in_.fileSize();
  if (!readLine(line_)) fail("the file is empty: no header row with time_s");
  if (const std::string other = notADriveLog(line_); !other.empty()) fail(other);
  if (auto err = splitCsvLine(line_, cells_)) fail(*err);
  header_cells_ = cells_.size();
  std::bitset<kDriveColumnCount> seen;
  for (const std::string& raw : cells_) {
    const std::string_view name = trim(raw);
    auto col = driveLogColumnFromName(name);
    if (col) {
      const auto i = static_cast<std::size_t>(*col);
      if (seen[i]) fail("column '" + std::string(name) + "' appears twice in the header");
      seen[i] = true;
    } else {
      unknown_columns_.emplace_back(name);
    }
    header_.push_back(col);
  }
  if (!seen[static_cast<std::size_t>(DriveColumn::kTime)]) {
    fail("the header has no time_s column" + separatorHint(line_, cells_.size()));
  }
  for (const Pair& p : kPairs) {
    if (seen[static_cast<std::size_t>(p.a)] != seen[static_cast<std::size_t>(p.b)]) {
      const DriveColumn have = seen[static_cast<std::size_t>(p.a)] ? p.a : p.b;
      const DriveColumn miss = have == p.a ? p.b : p.a;
      fail("the header has " + std::string(driveLogColumnName(have)) + " but not " +
           std::string(driveLogColumnName(miss)));
    }
  }
}

bool DriveLogReader::hasColumn(DriveColumn c) const {
  for (const auto& h : header_) {
    if (h == c) return true;
  }
  return false;
}

std::uint64_t DriveLogReader::bytesRead() { return in_.bytesRead(); }

void DriveLogReader::fail(const std::string& problem) const {
  throw InputError(path_, line_number_, problem);
}

bool DriveLogReader::readLine(std::string& line) {
  while (true) {
    if (!in_.getline(line)) return false;  // its errors name the file and the line
    line_number_ = in_.lineNumber();
    if (line_number_ == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      line.erase(0, 3);  // UTF-8 byte order mark
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    return true;
  }
}

bool DriveLogReader::next(DriveLogRow& row) {
  if (!readLine(line_)) return false;
  if (auto err = splitCsvLine(line_, cells_)) fail(*err);
  if (cells_.size() != header_cells_) {
    fail("expected " + std::to_string(header_cells_) + " cells as in the header, found " +
         std::to_string(cells_.size()));
  }
  row.clearAll();
  row.line = line_number_;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (!header_[i]) continue;
    const std::string_view cell = trim(cells_[i]);
    if (cell.empty()) continue;
    const auto v = parseFiniteDouble(cell);
    if (!v) {
      fail("column " + std::string(driveLogColumnName(*header_[i])) + ": '" + std::string(cell) +
           "' is not a finite number");
    }
    row.set(*header_[i], *v);
  }
  if (!row.has(DriveColumn::kTime)) fail("time_s is empty");
  for (const Pair& p : kPairs) {
    if (row.has(p.a) != row.has(p.b)) {
      const DriveColumn have = row.has(p.a) ? p.a : p.b;
      const DriveColumn miss = have == p.a ? p.b : p.a;
      fail(std::string(driveLogColumnName(have)) + " without " +
           std::string(driveLogColumnName(miss)));
    }
  }
  const double t = row.time_s();
  if (have_time_ && t < last_time_s_) {
    fail("time goes backwards: time_s " + cells_[0] + " after " + std::to_string(last_time_s_));
  }
  last_time_s_ = t;
  have_time_ = true;
  return true;
}

}  // namespace nav
