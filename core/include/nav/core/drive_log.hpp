#pragma once
/// @file drive_log.hpp
/// The drive-log CSV, version 1 (docs/INTERFACES.md): a streaming reader and a writer.

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>
#include "nav/core/line_input.hpp"

namespace nav {

/// The columns the drive log defines. Their text names are in driveLogColumnName().
enum class DriveColumn : std::size_t {
  kTime,
  kYawRate,
  kMagX,
  kMagY,
  kSpeed,
  kOdometer,
  kReverse,
  kGpsLat,
  kGpsLon,
  kGpsHdop,
  kGpsAcc,
  kGpsSpeed,
  kGpsCourse,
  kGpsAlt,
  kTrueLat,
  kTrueLon,
  kTrueHeading,
  kCount
};

inline constexpr std::size_t kDriveColumnCount = static_cast<std::size_t>(DriveColumn::kCount);

/// Header name of a column, e.g. "yaw_rate_dps".
std::string_view driveLogColumnName(DriveColumn c);
/// Column for a header name, or nullopt for an unknown name.
std::optional<DriveColumn> driveLogColumnFromName(std::string_view name);

/// One row of a drive log: the cells that hold a value. Empty cells are absent.
class DriveLogRow {
 public:
  bool has(DriveColumn c) const { return present_[index(c)]; }
  /// The value of a present cell (undefined for an absent one: check has()).
  double value(DriveColumn c) const { return values_[index(c)]; }
  std::optional<double> get(DriveColumn c) const {
    return has(c) ? std::optional<double>(value(c)) : std::nullopt;
  }
  double time_s() const { return value(DriveColumn::kTime); }
  void set(DriveColumn c, double v) {
    values_[index(c)] = v;
    present_[index(c)] = true;
  }
  void clear(DriveColumn c) { present_[index(c)] = false; }
  void clearAll() { present_.reset(); }
  /// Physical 1-based line in the file the row came from (0 when not read from a file).
  std::size_t line = 0;

 private:
  static constexpr std::size_t index(DriveColumn c) { return static_cast<std::size_t>(c); }
  std::array<double, kDriveColumnCount> values_{};
  std::bitset<kDriveColumnCount> present_;
};

/// Reads a drive log row by row; memory does not grow with the file.
///
/// Structural problems throw nav::InputError naming the file, the physical line (comment lines
/// count) and the problem: missing `time_s` column or cell, a cell that is not a finite number,
/// time going backwards, a wrong number of cells, broken quoting, half a pair (`mag_x` without
/// `mag_y`, a latitude without its longitude), a duplicated column.
class DriveLogReader {
 public:
  /// Opens `path` and reads its header. Throws InputError if it cannot be read or is invalid.
  explicit DriveLogReader(const std::string& path);
  /// Reads from an input already open (its pushed-back line included), e.g. standard input.
  explicit DriveLogReader(LineInput in);

  /// Reads the next data row into `row`. Returns false at the end of the file.
  bool next(DriveLogRow& row);

  /// Columns of the header that the format does not define, in header order (ignored).
  const std::vector<std::string>& unknownColumns() const { return unknown_columns_; }
  /// Whether the header has the column.
  bool hasColumn(DriveColumn c) const;
  const std::string& path() const { return path_; }
  /// Physical line number of the last line read.
  std::size_t lineNumber() const { return line_number_; }
  /// Byte offset reached in the file (for progress; not cheap: call now and then).
  std::uint64_t bytesRead();
  /// Size of the file in bytes.
  std::uint64_t fileSize() const { return file_size_; }

 private:
  bool readLine(std::string& line);
  [[noreturn]] void fail(const std::string& problem) const;

  std::string path_;
  LineInput in_;
  std::size_t line_number_ = 0;
  std::string line_;
  std::vector<std::string> cells_;
  std::vector<std::optional<DriveColumn>> header_;  // per cell position
  std::vector<std::string> unknown_columns_;
  std::size_t header_cells_ = 0;
  double last_time_s_ = 0.0;
  bool have_time_ = false;
  std::uint64_t file_size_ = 0;
};

/// Writes a drive log: `# drive-log v1`, the header row, then one row per call.
class DriveLogWriter {
 public:
  /// How many digits a number gets.
  enum class Precision : std::uint8_t {
    kExact,    ///< the shortest text that reads back to exactly the value
    kCompact,  ///< latitudes and longitudes to 1 mm, time to 1 ms, readings to 7 digits
  };
  /// `columns` must start with DriveColumn::kTime. `comments` (without their `#`) follow the
  /// version line.
  DriveLogWriter(std::ostream& out, std::vector<DriveColumn> columns,
                 Precision precision = Precision::kExact,
                 const std::vector<std::string>& comments = {});
  /// Writes the present cells of `row` among this writer's columns; absent ones stay empty.
  void write(const DriveLogRow& row);

 private:
  std::ostream& out_;
  std::vector<DriveColumn> columns_;
  Precision precision_;
  std::string buffer_;
};

}  // namespace nav
