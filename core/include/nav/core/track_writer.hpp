#pragma once
/// @file track_writer.hpp
/// TRACK.csv (docs/INTERFACES.md, "Outputs"): one row per gyro sample.

#include <ostream>
#include <string>

#include "nav/core/samples.hpp"

namespace nav {

class TrackCsvWriter {
 public:
  /// Writes the header row.
  explicit TrackCsvWriter(std::ostream& out);
  /// Writes one estimate; NaN fields are empty cells. No allocation after the first rows.
  void write(const Estimate& e);

 private:
  std::ostream& out_;
  std::string buffer_;
};

}  // namespace nav
