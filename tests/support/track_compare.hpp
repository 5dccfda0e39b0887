#pragma once
// Comparing tracks in tests: CSV files as cells, and the C ABI's full-precision values against
// TRACK.csv's rounded ones.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace nav::test {

using Rows = std::vector<std::vector<std::string>>;

/// A CSV file's rows as cells, `#` comment lines skipped; the header row kept or dropped.
inline Rows csvRows(const std::string& path, bool keep_header = false) {
  std::istringstream in(readFile(path));
  std::string line;
  Rows rows;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header && !keep_header) {
      header = false;
      continue;
    }
    header = false;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

inline double num(const std::string& s) {
  return s.empty() ? NAN : std::strtod(s.c_str(), nullptr);
}

/// Digits after the point of a TRACK.csv cell ("12.345" -> 3).
inline int decimals(const std::string& s) {
  const auto dot = s.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
}

/// The C ABI's full-precision value equals TRACK.csv's rounded one: within half its last digit.
inline void expectSameAsTrack(const std::string& c_cell, const std::string& track_cell,
                              const char* what, std::size_t row) {
  const double c = num(c_cell), t = num(track_cell);
  if (std::isnan(t)) {
    EXPECT_TRUE(std::isnan(c)) << what << " row " << row << ": " << c_cell << " vs empty";
    return;
  }
  const double half_unit = 0.5 * std::pow(10.0, -decimals(track_cell)) + 1e-9;
  EXPECT_NEAR(c, t, half_unit) << what << " row " << row;
}

}  // namespace nav::test
