#pragma once
/// @file track_reader.hpp
/// Reads TRACK.csv (docs/INTERFACES.md, "Outputs") back, for scoring: time, position and
/// heading of each row (empty cells are NaN). Plain or gzip. Throws InputError naming the file,
/// the line and the problem.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "nav/core/line_input.hpp"

namespace nav {

/// The optional numeric columns a TRACK.csv may carry (NaN when empty or absent).
enum class TrackColumn : std::size_t {
  kHeadingSd,
  kPosSd,
  kSpeed,
  kGyroBias,
  kMagOffX,
  kMagOffY,
  kMagAmpX,
  kMagAmpY,
  kOdoScale,
  kMatchConf,
  kCount
};

struct TrackRow {
  double time_s = 0.0;
  double lat_deg, lon_deg, heading_deg;  ///< NaN when the cell is empty
  double heading_sd_deg, pos_sd_m;       ///< NaN when empty or the column is absent
  /// Every optional column, by TrackColumn (heading_sd_deg and pos_sd_m repeated there).
  double extra[static_cast<std::size_t>(TrackColumn::kCount)] = {};
  std::string source;                      ///< `gps`, `map`, `dr` or empty
  std::string compass_status, gps_status;  ///< the status columns (empty when absent)
  std::string compass_state;  ///< `unseen`, `learning`, `calibrated` (empty when absent)
  std::int64_t way_id = 0;    ///< 0 when unmatched or the column is absent
  std::size_t line = 0;
  double get(TrackColumn c) const { return extra[static_cast<std::size_t>(c)]; }
};

class TrackCsvReader {
 public:
  /// Opens `path` and reads the header (needs time_s, lat_deg, lon_deg, heading_deg).
  explicit TrackCsvReader(const std::string& path);
  /// The next row; false at the end. Rows must not go back in time.
  bool next(TrackRow& row);

 private:
  [[noreturn]] void fail(const std::string& problem) const;
  std::string path_;
  LineInput in_;
  std::size_t line_number_ = 0;
  std::string line_;
  std::vector<std::string> cells_;
  std::size_t columns_ = 0;
  int time_col_ = -1, lat_col_ = -1, lon_col_ = -1, heading_col_ = -1;
  int heading_sd_col_ = -1, pos_sd_col_ = -1;  ///< optional
  int extra_col_[static_cast<std::size_t>(TrackColumn::kCount)];
  int source_col_ = -1, way_col_ = -1, compass_status_col_ = -1, gps_status_col_ = -1;
  int compass_state_col_ = -1;
  std::optional<double> last_time_s_;  ///< of the last row read
};

}  // namespace nav
