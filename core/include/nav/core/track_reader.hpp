#pragma once
/// @file track_reader.hpp
/// Reads TRACK.csv (docs/INTERFACES.md, "Outputs") back, for scoring: time, position and
/// heading of each row (empty cells are NaN). Plain or gzip. Throws InputError naming the file,
/// the line and the problem.

#include <optional>
#include <string>
#include <vector>

#include "nav/core/line_input.hpp"

namespace nav {

struct TrackRow {
  double time_s = 0.0;
  double lat_deg, lon_deg, heading_deg;  ///< NaN when the cell is empty
  double heading_sd_deg, pos_sd_m;       ///< NaN when empty or the column is absent
  std::size_t line = 0;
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
  std::optional<double> last_time_s_;          ///< of the last row read
};

}  // namespace nav
