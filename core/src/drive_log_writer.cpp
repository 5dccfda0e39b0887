#include <charconv>
#include <stdexcept>

#include "nav/core/drive_log.hpp"

namespace nav {

namespace {

/// Significant digits a column needs: latitudes and longitudes to a millimetre, time and the
/// odometer to a millisecond and a millimetre over a day's drive, sensor readings to well
/// below their noise. Shorter files than round-trip precision (about half the size).
int significantDigits(DriveColumn c) {
  switch (c) {
    case DriveColumn::kGpsLat:
    case DriveColumn::kGpsLon:
    case DriveColumn::kTrueLat:
    case DriveColumn::kTrueLon:
      return 11;
    case DriveColumn::kTime:
    case DriveColumn::kOdometer:
      return 10;
    default:
      return 7;
  }
}

/// `digits` 0: the shortest exact text.
void appendNumber(std::string& out, double v, int digits) {
  char buf[48];
  const auto res =
      digits == 0 ? std::to_chars(buf, buf + sizeof(buf), v)
                  : std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, digits);
  out.append(buf, res.ptr);
}

}  // namespace

DriveLogWriter::DriveLogWriter(std::ostream& out, std::vector<DriveColumn> columns,
                               Precision precision, const std::vector<std::string>& comments)
    : out_(out), columns_(std::move(columns)), precision_(precision) {
  if (columns_.empty() || columns_.front() != DriveColumn::kTime) {
    throw std::invalid_argument("DriveLogWriter: the first column must be time_s");
  }
  out_ << "# drive-log v1\n";
  for (const std::string& c : comments) out_ << "# " << c << '\n';
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) out_ << ',';
    out_ << driveLogColumnName(columns_[i]);
  }
  out_ << '\n';
}

void DriveLogWriter::write(const DriveLogRow& row) {
  buffer_.clear();
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) buffer_.push_back(',');
    if (row.has(columns_[i])) {
      appendNumber(buffer_, row.value(columns_[i]),
                   precision_ == Precision::kExact ? 0 : significantDigits(columns_[i]));
    }
  }
  buffer_.push_back('\n');
  out_ << buffer_;
}

}  // namespace nav
