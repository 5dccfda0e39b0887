#pragma once
/// @file track_writer.hpp
/// TRACK.csv (docs/INTERFACES.md, "Outputs"): one row per gyro sample, the estimate's columns
/// and, after them, the status columns: the compass calibration's state and what became of the
/// compass reading and the GPS fix of the row (empty when none came).

#include <ostream>
#include <string>

#include "nav/core/samples.hpp"

namespace nav {

class TrackCsvWriter {
 public:
  /// Writes the header row.
  explicit TrackCsvWriter(std::ostream& out);
  /// The status columns of a row (each text may be empty).
  struct Status {
    const char* compass_state = "";
    const char* compass = "";
    const char* gps = "";
  };
  /// Writes one estimate; NaN fields are empty cells. No allocation after the first rows.
  void write(const Estimate& e, const Status& status);
  /// A row with empty status columns.
  void write(const Estimate& e);

 private:
  std::ostream& out_;
  std::string buffer_;
};

}  // namespace nav
